// The robust (min-max) design driver: see design/parametric/robust_design.h. The loop is the one
// the `pid_optimization` study ran inline (moved here unchanged: its results are bit-identical).

#include "design/parametric/robust_design.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "design/core/error.h"

namespace design::parametric {

bool ActiveSetOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (initial_points < 1) return fail("initial_points must be >= 1");
  if (points_added < 1) return fail("points_added must be >= 1");
  if (!(agreement_tolerance >= 0) || !std::isfinite(agreement_tolerance)) {
    return fail("agreement_tolerance must be finite and >= 0");
  }
  if (max_rounds < 1) return fail("max_rounds must be >= 1");
  if (start_tag.empty() || round_tag.empty()) return fail("start_tag and round_tag must be named");
  return true;
}

void AddWorstPoints(const GridVerification& v, int count, std::vector<GridPoint>* set) {
  DESIGN_THROW_UNLESS(v.points.size() == v.values.size(),
                      "AddWorstPoints: one value per grid point expected");
  // NaN (a failed evaluation) is the worst of all; the sort key keeps a strict weak order.
  auto key = [&](std::size_t i) {
    return std::isnan(v.values[i]) ? std::numeric_limits<double>::infinity() : v.values[i];
  };
  std::vector<std::size_t> order(v.values.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key(a) > key(b); });
  int added = 0;
  for (std::size_t i : order) {
    if (added >= count) break;
    const GridPoint& p = v.points[i];
    if (std::find(set->begin(), set->end(), p) != set->end()) continue;
    set->push_back(p);
    ++added;
  }
}

RobustDesignResult SolveRobustDesign(const RobustDesignProblem& problem,
                                     const std::vector<double>& start,
                                     const RobustDesignOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.active_set.IsValid(&error), "ActiveSetOptions." + error);
  DESIGN_THROW_UNLESS(static_cast<bool>(options.optimize),
                      "RobustDesignOptions.optimize must be set");
  const ActiveSetOptions& as = options.active_set;
  auto note = [&](const std::string& m) {
    if (options.note) options.note(m);
  };
  RobustDesignResult r;
  r.x = start;
  r.start = problem.Verify(start, as.start_tag);
  if (!r.start.complete) {
    r.status = RobustDesignResult::Status::kIncomplete;
    r.incomplete_tag = as.start_tag;
    r.message = "the start design's verification (" + as.start_tag + ") was interrupted";
    return r;
  }
  r.verifications = 1;
  std::vector<GridPoint> critical;
  AddWorstPoints(r.start, as.initial_points, &critical);

  r.status = RobustDesignResult::Status::kNotAgreed;
  for (int round = 1; round <= as.max_rounds; ++round) {
    r.final_set = critical;
    const optimize::Problem p = problem.Problem(r.final_set, r.x);
    const optimize::OptimizeOptions oo = options.optimize(round);
    note("round " + std::to_string(round) + ": optimising over " +
         std::to_string(r.final_set.size()) + " critical points");
    RobustRound rr;
    rr.round = round;
    rr.critical_points = r.final_set.size();
    rr.result = optimize::Optimize(p, oo);
    if (options.optimised) options.optimised(round, rr.result);
    r.evaluations += rr.result.evaluations;
    r.replayed += rr.result.replayed;
    const bool cancelled = rr.result.status == optimize::Status::kCancelled ||
                           (options.cancelled && options.cancelled());
    if (cancelled) {
      r.status = RobustDesignResult::Status::kCancelled;
      r.interrupted_round = round;
      r.message = "interrupted in round " + std::to_string(round);
      return r;
    }
    if (rr.result.best_evaluation.objectives.empty()) {
      r.status = RobustDesignResult::Status::kFailed;
      r.message = "round " + std::to_string(round) + ": no design was evaluated successfully (" +
                  rr.result.message + ")";
      return r;
    }
    const Eigen::VectorXd& best = rr.result.best.continuous;
    r.x.assign(best.data(), best.data() + best.size());
    rr.x = r.x;
    rr.set_worst = rr.result.best_evaluation.objectives[0];
    const std::string tag = as.round_tag + std::to_string(round);
    rr.verification = problem.Verify(r.x, tag);
    if (!rr.verification.complete) {
      r.rounds.push_back(std::move(rr));
      r.status = RobustDesignResult::Status::kIncomplete;
      r.incomplete_tag = tag;
      r.message = "the verification " + tag + " was interrupted";
      return r;
    }
    ++r.verifications;
    const bool agreed = rr.verification.worst <= rr.set_worst + as.agreement_tolerance;
    r.rounds.push_back(std::move(rr));
    const GridVerification& v = r.rounds.back().verification;
    if (agreed) {
      r.status = RobustDesignResult::Status::kAgreed;
      break;
    }
    const std::size_t before = critical.size();
    AddWorstPoints(v, as.points_added, &critical);
    if (critical.size() == before) break;  // nothing new to add: cannot improve the set
  }
  // The best verified round (ties: the later one, which has seen the larger set).
  r.best_round = r.rounds.size() - 1;
  bool any_feasible = false;
  for (std::size_t k = 0; k < r.rounds.size(); ++k) {
    const RobustRound& rr = r.rounds[k];
    if (!rr.result.feasible) continue;
    if (!any_feasible || !(rr.verification.worst > r.rounds[r.best_round].verification.worst)) {
      r.best_round = k;
    }
    any_feasible = true;
  }
  r.x = r.rounds[r.best_round].x;
  const bool agreed = r.status == RobustDesignResult::Status::kAgreed;
  r.message = std::to_string(r.verifications) + " full-grid verifications, " +
              (agreed ? "agreed" : "NOT agreed");
  if (r.best_round + 1 != r.rounds.size()) {
    r.message += "; the best verified design is round " + std::to_string(r.best_round + 1) + "'s";
  }
  return r;
}

std::string ToString(RobustDesignResult::Status status) {
  switch (status) {
    case RobustDesignResult::Status::kAgreed:
      return "agreed";
    case RobustDesignResult::Status::kNotAgreed:
      return "not_agreed";
    case RobustDesignResult::Status::kIncomplete:
      return "incomplete";
    case RobustDesignResult::Status::kCancelled:
      return "cancelled";
    case RobustDesignResult::Status::kFailed:
      return "failed";
  }
  return "unknown";
}

}  // namespace design::parametric
