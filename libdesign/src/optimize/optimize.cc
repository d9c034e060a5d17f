#include "design/optimize/optimize.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <sstream>

#include "design/core/error.h"
#include "design/parallel/distributed_for.h"
#include "internal.h"

namespace design::optimize {
namespace {

using internal::Fail;
using internal::FormatNumber;

bool IsLocal(NloptAlgorithm a) {
  return a == NloptAlgorithm::kCobyla || a == NloptAlgorithm::kBobyqa ||
         a == NloptAlgorithm::kSbplx || a == NloptAlgorithm::kSlsqp;
}

// Sequential evaluation of finite-difference points with the start's own evaluator.
internal::PointsEvaluator Sequential(const Problem& problem, Evaluator& evaluator,
                                     EvaluationStore* store,
                                     const internal::NewEvaluation& on_new) {
  return [&problem, &evaluator, store, on_new](const std::vector<DesignPoint>& points, int* calls) {
    std::vector<Evaluation> out;
    out.reserve(points.size());
    for (const auto& p : points) {
      bool cached = false;
      double seconds = 0.0;
      out.push_back(EvaluateThroughStore(problem, evaluator, store, p, &cached, &seconds));
      if (!cached) {
        ++*calls;
        if (on_new) on_new(p, out.back(), seconds);
      }
    }
    return out;
  };
}

// Parallel evaluation of finite-difference points on the pool (for Ipopt, whose own thread is
// the only one inside the Ipopt library). Results by index: thread-count invariant.
internal::PointsEvaluator Parallel(const Problem& problem, internal::EvaluatorPool* pool,
                                   const parallel::Parallelism& parallelism, EvaluationStore* store,
                                   const internal::NewEvaluation& on_new) {
  return [&problem, pool, parallelism, store, on_new](const std::vector<DesignPoint>& points,
                                                      int* calls) {
    std::vector<Evaluation> out(points.size());
    std::vector<char> missed(points.size(), 0);
    parallel::ParallelForIndex(parallelism, points.size(), [&](std::size_t i, int thread) {
      bool cached = false;
      double seconds = 0.0;
      out[i] =
          EvaluateThroughStore(problem, pool->Get(thread), store, points[i], &cached, &seconds);
      missed[i] = cached ? 0 : 1;
      if (!cached && on_new) on_new(points[i], out[i], seconds);  // thread-safe callers only
    });                                                           // rethrows the first exception
    for (char c : missed) *calls += c;
    return out;
  };
}

constexpr const char* kIpoptNote =
    "Ipopt starts ran sequentially (Ipopt 3.11/MUMPS is not thread-safe); threads were used for "
    "finite-difference points";

bool Better(const StartResult& a, const StartResult& b, double tol) {
  // Is a better than b? NaN objectives (nothing evaluated) are never better.
  if (std::isnan(a.best_objective)) return false;
  if (std::isnan(b.best_objective)) return true;
  const bool fa = a.best_violation <= tol, fb = b.best_violation <= tol;
  if (fa != fb) return fa;
  if (fa) return a.best_objective < b.best_objective;
  return a.best_violation < b.best_violation;
}

}  // namespace

const char* ToString(Status status) {
  switch (status) {
    case Status::kConverged:
      return "converged";
    case Status::kMaxEvaluations:
      return "max_evaluations";
    case Status::kMaxTime:
      return "max_time";
    case Status::kNotConverged:
      return "not_converged";
    case Status::kRestorationFailed:
      return "restoration_failed";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kNanEvaluation:
      return "nan_evaluation";
    case Status::kEvaluationError:
      return "evaluation_error";
    case Status::kCancelled:
      return "cancelled";
    case Status::kNotRun:
      return "not_run";
    case Status::kSolverError:
      return "solver_error";
  }
  return "unknown";
}

const char* ToString(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::kCobyla:
      return "COBYLA";
    case NloptAlgorithm::kBobyqa:
      return "BOBYQA";
    case NloptAlgorithm::kSbplx:
      return "SBPLX";
    case NloptAlgorithm::kDirectL:
      return "DIRECT-L";
    case NloptAlgorithm::kCrs2:
      return "CRS2";
    case NloptAlgorithm::kIsres:
      return "ISRES";
    case NloptAlgorithm::kMlsl:
      return "MLSL";
    case NloptAlgorithm::kSlsqp:
      return "SLSQP";
  }
  return "unknown";
}

bool NloptOptions::IsValid(std::string* error) const {
  if (!IsLocal(local_algorithm)) {
    return Fail(error, std::string("local_algorithm = ") + ToString(local_algorithm) +
                           ": must be COBYLA, BOBYQA, SBPLX or SLSQP");
  }
  if (!(initial_step > 0.0 && initial_step <= 1.0)) {
    return Fail(error, "initial_step = " + FormatNumber(initial_step, 10) + ": must be in (0, 1]");
  }
  if (population < 0) return Fail(error, "population: must be >= 0");
  return true;
}

bool IpoptOptions::IsValid(std::string* error) const {
  if (!(tolerance > 0.0))
    return Fail(error, "tolerance = " + FormatNumber(tolerance, 10) + ": must be > 0");
  if (!(constraint_violation_tolerance > 0.0)) {
    return Fail(error, "constraint_violation_tolerance: must be > 0");
  }
  if (max_iterations < 1) return Fail(error, "max_iterations: must be >= 1");
  if (nlp_scaling_method != "gradient-based" && nlp_scaling_method != "none") {
    return Fail(error, "nlp_scaling_method = '" + nlp_scaling_method +
                           "': must be 'gradient-based' or 'none'");
  }
  if (mu_strategy != "monotone" && mu_strategy != "adaptive") {
    return Fail(error, "mu_strategy = '" + mu_strategy + "': must be 'monotone' or 'adaptive'");
  }
  if (print_level < 0 || print_level > 12) return Fail(error, "print_level: must be in [0, 12]");
  return true;
}

bool DriverOptions::IsValid(std::string* error) const {
  std::string why;
  if (driver == Driver::kNlopt && !nlopt.IsValid(&why)) return Fail(error, "nlopt." + why);
  if (driver == Driver::kIpopt && !ipopt.IsValid(&why)) return Fail(error, "ipopt." + why);
  if (max_evaluations < 1) return Fail(error, "max_evaluations: must be >= 1");
  if (!(max_seconds >= 0.0)) return Fail(error, "max_seconds: must be >= 0");
  if (!(x_tolerance >= 0.0)) return Fail(error, "x_tolerance: must be >= 0");
  if (!(f_tolerance >= 0.0)) return Fail(error, "f_tolerance: must be >= 0");
  if (!(constraint_tolerance > 0.0)) return Fail(error, "constraint_tolerance: must be > 0");
  if (!differences.IsValid(&why)) return Fail(error, "differences." + why);
  if (!std::isfinite(nan_penalty)) return Fail(error, "nan_penalty: must be finite");
  return true;
}

bool MultistartOptions::IsValid(std::string* error) const {
  if (num_starts < 1)
    return Fail(error, "num_starts = " + std::to_string(num_starts) + ": must be >= 1");
  if (first_start < 0 || first_start >= num_starts) {
    return Fail(error,
                "first_start = " + std::to_string(first_start) + ": must be in [0, num_starts)");
  }
  if (count < 0) return Fail(error, "count: must be >= 0");
  return true;
}

bool OptimizeOptions::IsValid(std::string* error) const {
  std::string why;
  if (!driver.IsValid(&why)) return Fail(error, "driver." + why);
  if (!multistart.IsValid(&why)) return Fail(error, "multistart." + why);
  if (!parallelism.IsValid(&why)) return Fail(error, "parallelism." + why);
  if (!history.IsValid(&why)) return Fail(error, "history." + why);
  if (!(active_tolerance > 0.0)) return Fail(error, "active_tolerance: must be > 0");
  return true;
}

std::string OptimizeResult::BriefReport() const {
  std::ostringstream s;
  s << "status: " << ToString(status) << " — " << message << "\n";
  s << "best F = " << FormatNumber(best_objective, 10)
    << (feasible ? " (feasible)" : " (INFEASIBLE)") << " from start " << best_start << "\n";
  s << "evaluations: " << evaluations << " new, " << replayed << " replayed from history; "
    << FormatNumber(wall_seconds, 10) << " s\n";
  return s.str();
}

namespace {
// ", active: a, b" (and the violated ones) of a start's constraint reports; empty if none.
std::string ActiveList(const std::vector<ConstraintReport>& constraints) {
  std::string active, violated;
  for (const ConstraintReport& c : constraints) {
    if (c.active) active += (active.empty() ? "" : ", ") + c.name;
    if (c.violated) violated += (violated.empty() ? "" : ", ") + c.name;
  }
  return (active.empty() ? "" : ", active: " + active) +
         (violated.empty() ? "" : ", violated: " + violated);
}
}  // namespace

std::string OptimizeResult::FullReport(const Problem& problem) const {
  std::ostringstream s;
  s << BriefReport();
  s << "best design:\n";
  for (int k = 0; k < problem.space.num_continuous() && k < best.continuous.size(); ++k) {
    const auto& p = problem.space.continuous[static_cast<std::size_t>(k)];
    s << "  " << p.name << " = " << FormatNumber(best.continuous[k], 10) << " " << p.unit
      << "  (bounds [" << FormatNumber(p.lower, 10) << ", " << FormatNumber(p.upper, 10) << "])\n";
  }
  for (std::size_t k = 0; k < problem.space.discrete.size() && k < best.discrete.size(); ++k) {
    s << "  " << problem.space.discrete[k].name << " = " << FormatNumber(best.discrete[k], 10)
      << " " << problem.space.discrete[k].unit << "\n";
  }
  s << "objectives:\n";
  for (std::size_t i = 0; i < problem.objectives.size() && i < best_evaluation.objectives.size();
       ++i) {
    const auto& o = problem.objectives[i];
    s << "  " << o.name << " = " << FormatNumber(best_evaluation.objectives[i], 10) << " " << o.unit
      << " (" << (o.sense == Sense::kMinimize ? "minimise" : "maximise") << ")\n";
  }
  if (!constraints.empty()) s << "constraints:\n";
  for (const auto& c : constraints) {
    s << "  " << c.name << " = " << FormatNumber(c.value, 10)
      << " (c = " << FormatNumber(c.normalised, 10) << ")" << (c.active ? " ACTIVE" : "")
      << (c.violated ? " VIOLATED" : "") << "\n";
  }
  s << "starts:\n";
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto& r = starts[i];
    s << "  [" << i << "] combination " << r.combination << " start " << r.start << ": "
      << ToString(r.status) << ", F = " << FormatNumber(r.best_objective, 10)
      << (r.feasible ? "" : " infeasible") << ", " << r.evaluations << " evaluations, "
      << FormatNumber(r.wall_seconds, 4) << " s" << ActiveList(r.constraints) << " — " << r.message
      << "\n";
  }
  return s.str();
}

OptimizeResult Optimize(const Problem& problem, const OptimizeOptions& options) {
  std::string why;
  DESIGN_THROW_UNLESS(problem.IsValid(&why), "Problem." + why);
  DESIGN_THROW_UNLESS(options.IsValid(&why), "OptimizeOptions." + why);
  const int n = problem.space.num_continuous();
  const auto t0 = std::chrono::steady_clock::now();
  const DriverOptions& d = options.driver;
  const bool warm = d.driver == Driver::kIpopt && d.ipopt.warm_start.scaled_point.size() > 0;
  if (warm) {
    const auto& w = d.ipopt.warm_start;
    const Eigen::Index m = static_cast<Eigen::Index>(problem.constraints.size());
    DESIGN_THROW_UNLESS(w.scaled_point.size() == n && w.lower_bound_multipliers.size() == n &&
                            w.upper_bound_multipliers.size() == n &&
                            w.constraint_multipliers.size() == m,
                        "OptimizeOptions.driver.ipopt.warm_start: sizes must be n, n, n, m");
  }

  EvaluationStore store(problem, options.history);
  if (options.on_evaluation) store.SetInsertHook(options.on_evaluation);
  const MultistartOptions& ms = options.multistart;
  const std::size_t combos = problem.space.NumDiscreteCombinations();
  const int begin = ms.first_start;
  const int end = ms.count > 0 ? std::min(ms.num_starts, begin + ms.count) : ms.num_starts;
  const int per_combo = end - begin;

  // Start points do not depend on the start range or the thread count.
  const int sampled = ms.num_starts - (ms.include_initial ? 1 : 0);
  const Eigen::MatrixXd samples = SampleUnitBox(ms.sampling, std::max(sampled, 0), n, ms.seed);
  auto scaled_start = [&](int s) -> Eigen::VectorXd {
    if (s == 0 && warm) return d.ipopt.warm_start.scaled_point;
    if (ms.include_initial && s == 0) return problem.space.InitialScaled();
    return samples.col(ms.include_initial ? s - 1 : s);
  };

  const std::size_t tasks = combos * static_cast<std::size_t>(per_combo);
  std::vector<StartResult> starts(tasks);
  for (std::size_t t = 0; t < tasks; ++t) {
    StartResult& r = starts[t];
    r.combination = t / static_cast<std::size_t>(per_combo);
    r.start = begin + static_cast<int>(t % static_cast<std::size_t>(per_combo));
    r.start_point = problem.space.ToPhysical(scaled_start(r.start));
    r.best.continuous = r.start_point;
    r.best.discrete = problem.space.DiscreteCombination(r.combination);
    r.best_objective = std::nan("");
    r.best_violation = std::nan("");
    r.message = "not run";
  }

  std::atomic<bool> stop_run{false};
  internal::EvaluatorPool pool(problem, options.parallelism.num_threads);
  std::string run_note;

  auto run_task = [&](std::size_t t, int thread, bool ipopt,
                      const internal::NewEvaluation& on_new) {
    StartResult& r = starts[t];
    const auto started = std::chrono::steady_clock::now();
    struct StopWatch {  // the start's wall time, on every way out
      StartResult& r;
      std::chrono::steady_clock::time_point started;
      ~StopWatch() {
        r.wall_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      }
    } watch{r, started};
    Evaluator* evaluator = nullptr;
    try {
      evaluator = &pool.Get(thread);
    } catch (const std::exception& e) {
      r.status = Status::kEvaluationError;
      r.message = std::string("make_evaluator threw: ") + e.what();
      return;
    }
    internal::PointsEvaluator points =
        ipopt ? Parallel(problem, &pool, options.parallelism, &store, on_new)
              : Sequential(problem, *evaluator, &store, on_new);
    internal::StartEvaluator se(problem, options, r.best.discrete, *evaluator, &store, points,
                                &stop_run, on_new);
    const Eigen::VectorXd u0 = problem.space.ToScaled(r.start_point);
    // Per-start seed: a deterministic function of the run seed and the task, not of the thread.
    std::uint64_t state = ms.seed ^ (0x5851f42d4c957f2dULL * (static_cast<std::uint64_t>(r.start) +
                                                              1000003ULL * r.combination + 1));
    const std::uint64_t seed = SplitMix64(&state);
    if (ipopt) {
      internal::RunIpoptStart(problem, options, &se,
                              warm && r.start == 0 ? d.ipopt.warm_start.scaled_point : u0,
                              warm && r.start == 0, &r);
    } else {
      internal::RunNloptStart(problem, options, &se, u0, seed, &r);
    }
    se.Report(&r);
  };

  parallel::ProcessGroup* group =
      options.processes != nullptr && options.processes->size() > 1 ? options.processes : nullptr;
  std::size_t replayed = store.replayed();
  std::vector<std::size_t> starts_per_rank;
  if (group) {
    // Every rank starts from rank 0's store (a resumed history); each start runs on one rank and
    // sends every evaluation it makes to rank 0's store and history as it is made (a part of
    // the start, design/parallel/distributed_for.h), then its result; rank 0 shares them all.
    internal::ShareStore(*group, &store);
    const bool ipopt = d.driver == Driver::kIpopt;
    std::vector<std::size_t> order(tasks);
    for (std::size_t t = 0; t < tasks; ++t) order[t] = t;
    const parallel::DistributedForSummary where = parallel::DistributedFor(
        *group, ipopt ? parallel::Parallelism::None() : options.parallelism, order,
        [&](std::size_t t, int thread, const parallel::PartEmitter& emit) {
          run_task(t, thread, ipopt, [&emit](const DesignPoint& p, const Evaluation& e, double s) {
            std::vector<double> v;
            internal::AppendEvaluation(p, e, s, &v);
            emit(0, std::move(v));
          });
          return internal::EncodeStart(starts[t]);
        },
        [&](std::size_t t, std::vector<double>&& v) { starts[t] = internal::DecodeStart(v); },
        [&](std::size_t, std::uint64_t, std::vector<double>&& v) {
          DesignPoint p;
          Evaluation e;
          double seconds = 0.0;
          std::size_t pos = 0;
          internal::ReadEvaluation(v, &pos, &p, &e, &seconds);
          store.Insert(p, e, seconds);  // false for rank 0's own: already there
        },
        &stop_run);
    starts_per_rank = where.points;
    internal::ShareStarts(*group, &starts, &replayed, &starts_per_rank);
    if (ipopt && options.parallelism.num_threads > 1 && tasks > 1) {
      run_note = kIpoptNote;  // on each rank, as in one process
    }
  } else if (d.driver == Driver::kNlopt) {
    parallel::ParallelForIndex(
        options.parallelism, tasks,
        [&](std::size_t t, int thread) { run_task(t, thread, false, {}); }, &stop_run);
  } else {
    // Ipopt 3.11 + MUMPS is not thread-safe: starts one after another on this thread (pool slot
    // 0); the threads evaluate each gradient's finite-difference points instead.
    if (options.parallelism.num_threads > 1 && tasks > 1) {
      run_note = kIpoptNote;
    }
    for (std::size_t t = 0; t < tasks && !stop_run.load(); ++t) run_task(t, 0, true, {});
  }

  OptimizeResult result;
  result.starts = std::move(starts);
  const double tol = d.constraint_tolerance;
  // Every start's constraints at its best point (the run's are the best start's).
  for (StartResult& r : result.starts) {
    r.constraints.clear();
    if (r.best_evaluation.constraints.size() != problem.constraints.size() ||
        problem.constraints.empty()) {
      continue;
    }
    const Eigen::VectorXd c = problem.NormalisedConstraints(r.best_evaluation);
    for (std::size_t j = 0; j < problem.constraints.size(); ++j) {
      ConstraintReport cr;
      cr.name = problem.constraints[j].name;
      cr.value = r.best_evaluation.constraints[j];
      cr.normalised = c[static_cast<Eigen::Index>(j)];
      cr.active = std::abs(cr.normalised) <= options.active_tolerance;
      cr.violated = cr.normalised > tol;
      r.constraints.push_back(cr);
    }
  }
  for (std::size_t t = 0; t < result.starts.size(); ++t) {
    const StartResult& r = result.starts[t];
    result.evaluations += static_cast<std::size_t>(r.evaluations);
    if (result.best_start < 0 ||
        Better(r, result.starts[static_cast<std::size_t>(result.best_start)], tol)) {
      if (!std::isnan(r.best_objective) || result.best_start < 0) {
        result.best_start = static_cast<int>(t);
      }
    }
  }
  result.replayed = replayed;
  result.starts_per_rank = std::move(starts_per_rank);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  bool cancelled = false;
  std::size_t converged = 0;
  for (const auto& r : result.starts) {
    cancelled = cancelled || r.status == Status::kCancelled;
    converged += r.status == Status::kConverged ? 1 : 0;
  }
  if (result.best_start >= 0) {
    const StartResult& b = result.starts[static_cast<std::size_t>(result.best_start)];
    result.best = b.best;
    result.best_evaluation = b.best_evaluation;
    result.best_objective = b.best_objective;
    result.feasible = b.feasible;
    result.status = cancelled ? Status::kCancelled : b.status;
    result.constraints = b.constraints;
  }
  std::ostringstream msg;
  msg << converged << " of " << result.starts.size() << " starts converged";
  if (result.best_start >= 0) {
    msg << "; best from start " << result.best_start << ": "
        << result.starts[static_cast<std::size_t>(result.best_start)].message;
  }
  if (std::isnan(result.best_objective) || result.best_start < 0) {
    msg << "; no finite evaluation";
  } else if (!result.feasible) {
    msg << "; no feasible point found (least infeasible kept)";
  }
  if (cancelled) msg << "; run cancelled (resume from the history)";
  if (!run_note.empty()) msg << "; " << run_note;
  result.message = msg.str();
  return result;
}

}  // namespace design::optimize
