// The drivers of design/optimize/optimize.h on problems with known optima (closed forms), the
// two libraries against each other, failure reporting, thread-count invariance and resume.

#include "design/optimize/optimize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "design/core/error.h"
#include "optimize/test_problems.h"

namespace design::optimize {
namespace {

using testing::BoundedQuadratic;
using testing::Disk;
using testing::Rosenbrock;

void Achieved(const std::string& what, double value) {
  std::printf("[ achieved ] %s: %.3e\n", what.c_str(), value);
}

double Distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>();
}

OptimizeOptions Nlopt(NloptAlgorithm algorithm, int max_evaluations = 4000) {
  OptimizeOptions o;
  o.driver.driver = Driver::kNlopt;
  o.driver.nlopt.algorithm = algorithm;
  o.driver.max_evaluations = max_evaluations;
  o.driver.x_tolerance = 1e-10;
  o.driver.f_tolerance = 1e-14;
  return o;
}

OptimizeOptions Ipopt() {
  OptimizeOptions o;
  o.driver.driver = Driver::kIpopt;
  o.driver.ipopt.tolerance = 1e-10;
  return o;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("design_optimize_" + name + "_" + std::to_string(::getpid()) + ".jsonl"))
      .string();
}

const Eigen::Vector2d kDiskOptimum(-std::sqrt(0.5), -std::sqrt(0.5));

// --- Known optimum per driver ------------------------------------------------------------------

struct LocalCase {
  NloptAlgorithm algorithm;
  double tolerance;  // on the optimum's coordinates (m)
};

class RosenbrockLocal : public ::testing::TestWithParam<LocalCase> {};

TEST_P(RosenbrockLocal, ReachesOneOne) {
  const Problem p = Rosenbrock();
  const OptimizeResult r = Optimize(p, Nlopt(GetParam().algorithm));
  const double err = Distance(r.best.continuous, Eigen::Vector2d(1.0, 1.0));
  Achieved(std::string(ToString(GetParam().algorithm)) + " |x - (1,1)|_inf", err);
  EXPECT_LE(err, GetParam().tolerance) << r.FullReport(p);
  EXPECT_TRUE(r.feasible);
}

// COBYLA's linear models crawl along Rosenbrock's curved valley (4000 evaluations leave it 3e-2
// short); it is tested on the constrained problems below, its purpose.
INSTANTIATE_TEST_SUITE_P(Nlopt, RosenbrockLocal,
                         ::testing::Values(LocalCase{NloptAlgorithm::kBobyqa, 1e-5},
                                           LocalCase{NloptAlgorithm::kSbplx, 1e-4},
                                           LocalCase{NloptAlgorithm::kSlsqp, 1e-4}));

TEST(Optimize, IpoptRosenbrock) {
  const Problem p = Rosenbrock();
  const OptimizeResult r = Optimize(p, Ipopt());
  const double err = Distance(r.best.continuous, Eigen::Vector2d(1.0, 1.0));
  Achieved("Ipopt Rosenbrock |x - (1,1)|_inf", err);
  EXPECT_EQ(r.status, Status::kConverged) << r.FullReport(p);
  EXPECT_LE(err, 1e-5);
}

struct DiskCase {
  NloptAlgorithm algorithm;
  int max_evaluations;
  double tolerance;
};

class DiskNlopt : public ::testing::TestWithParam<DiskCase> {};

TEST_P(DiskNlopt, ReachesTheAnalyticOptimum) {
  const Problem p = Disk();
  OptimizeOptions o = Nlopt(GetParam().algorithm, GetParam().max_evaluations);
  if (GetParam().algorithm == NloptAlgorithm::kIsres) o.driver.constraint_tolerance = 1e-6;
  const OptimizeResult r = Optimize(p, o);
  const double err = Distance(r.best.continuous, kDiskOptimum);
  Achieved(std::string(ToString(GetParam().algorithm)) + " disk |x - x*|_inf", err);
  EXPECT_LE(err, GetParam().tolerance) << r.FullReport(p);
  EXPECT_TRUE(r.feasible) << r.FullReport(p);
  ASSERT_EQ(r.constraints.size(), 1u);
  if (GetParam().tolerance <= 1e-4) {
    EXPECT_TRUE(r.constraints[0].active) << r.FullReport(p);
  }
}

// BOBYQA has no constraints of its own: it runs inside NLopt's augmented Lagrangian.
INSTANTIATE_TEST_SUITE_P(Nlopt, DiskNlopt,
                         ::testing::Values(DiskCase{NloptAlgorithm::kCobyla, 2000, 1e-5},
                                           DiskCase{NloptAlgorithm::kSlsqp, 500, 1e-6},
                                           DiskCase{NloptAlgorithm::kBobyqa, 4000, 1e-4},
                                           DiskCase{NloptAlgorithm::kIsres, 20000, 2e-2}));

TEST(Optimize, IpoptDiskWithFiniteDifferencesAndAnalyticGradients) {
  for (bool analytic : {false, true}) {
    std::atomic<int> calls{0};
    const Problem p = Disk(analytic, &calls);
    const OptimizeResult r = Optimize(p, Ipopt());
    const double err = Distance(r.best.continuous, kDiskOptimum);
    Achieved(std::string("Ipopt disk |x - x*|_inf, ") + (analytic ? "analytic" : "FD"), err);
    EXPECT_EQ(r.status, Status::kConverged) << r.FullReport(p);
    EXPECT_LE(err, 1e-7);
    ASSERT_EQ(r.constraints.size(), 1u);
    EXPECT_TRUE(r.constraints[0].active);
    // λ = 1/√2 in physical units; Ipopt's multiplier is in the scaled NLP (u = (x + 2)/4), where
    // ∇_u(x + y) = 4 (1, 1) and ∇_u g = 4 (2x, 2y): the same λ.
    const auto& w = r.starts[0].ipopt_multipliers;
    ASSERT_EQ(w.constraint_multipliers.size(), 1);
    EXPECT_NEAR(w.constraint_multipliers[0], std::sqrt(0.5), 1e-6);
    EXPECT_EQ(static_cast<int>(r.evaluations), calls.load());
  }
}

TEST(Optimize, GlobalDriversOnABoundedQuadraticWithALogParameter) {
  const Problem p = BoundedQuadratic();
  const Eigen::Vector3d optimum(10.0, 0.3, 1.0);
  for (NloptAlgorithm a :
       {NloptAlgorithm::kDirectL, NloptAlgorithm::kCrs2, NloptAlgorithm::kMlsl}) {
    OptimizeOptions o = Nlopt(a, 3000);
    o.driver.f_tolerance = 0.0;
    o.driver.x_tolerance = 0.0;
    const OptimizeResult r = Optimize(p, o);
    // Compare in the scaled box (a is log-scaled: one decade is 1/6 of it).
    const double err = Distance(p.space.ToScaled(r.best.continuous), p.space.ToScaled(optimum));
    Achieved(std::string(ToString(a)) + " quadratic |u - u*|_inf", err);
    EXPECT_LE(err, 1e-3) << r.FullReport(p);
    EXPECT_NEAR(r.best_objective, 1.0, 1e-5);
  }
}

// --- Two libraries, one optimum ---------------------------------------------------------------

TEST(Optimize, IpoptAndCobylaAgreeOnASmoothConstrainedProblem) {
  // Maximise the volume xyz of a box with a surface budget 2(xy + yz + zx) ≤ 6 (m², a = 1 m):
  // the cube x = y = z = 1 m, volume 1 m³ (AM-GM). x is log-scaled.
  Problem p;
  p.space.continuous = {{"x", "m", 0.1, 3.0, Scaling::kLog, 0.5},
                        {"y", "m", 0.1, 3.0, Scaling::kLinear, 0.8},
                        {"z", "m", 0.1, 3.0, Scaling::kLinear, 1.5}};
  p.objectives = {{"volume", "m^3", Sense::kMaximize, 1.0, 1.0}};
  p.constraints = {{"surface", "m^2", Bound::kLessEqual, 6.0, 6.0}};
  p.make_evaluator = MakeEvaluatorFactory([](const DesignPoint& d, Evaluation* e) {
    const double x = d.continuous[0], y = d.continuous[1], z = d.continuous[2];
    e->objectives = {x * y * z};
    e->constraints = {2 * (x * y + y * z + z * x)};
  });
  const OptimizeResult a = Optimize(p, Ipopt());
  OptimizeOptions cob = Nlopt(NloptAlgorithm::kCobyla, 5000);
  const OptimizeResult b = Optimize(p, cob);
  const double e_ipopt = Distance(a.best.continuous, Eigen::Vector3d::Ones());
  const double e_nlopt = Distance(b.best.continuous, Eigen::Vector3d::Ones());
  const double between = Distance(a.best.continuous, b.best.continuous);
  Achieved("cube: Ipopt |x - 1|", e_ipopt);
  Achieved("cube: COBYLA |x - 1|", e_nlopt);
  Achieved("cube: |x_ipopt - x_cobyla|", between);
  EXPECT_LE(e_ipopt, 1e-6) << a.FullReport(p);
  EXPECT_LE(e_nlopt, 1e-4) << b.FullReport(p);
  EXPECT_LE(between, 1e-4);
  // Ipopt may violate the normalised surface constraint by constr_viol_tol = 1e-8, which buys a
  // volume (1 + 1e-8)^1.5 ≈ 1 + 1.5e-8.
  EXPECT_NEAR(a.best_evaluation.objectives[0], 1.0, 2e-8);
  EXPECT_NEAR(b.best_evaluation.objectives[0], 1.0, 1e-6);
}

// --- Failures are reported, not crashed ----------------------------------------------------------

TEST(Optimize, ExceptionsFromTheEvaluatorAreReportedWithTheBestPointKept) {
  for (Driver driver : {Driver::kNlopt, Driver::kIpopt}) {
    Problem p = Disk();
    auto calls = std::make_shared<std::atomic<int>>(0);
    p.make_evaluator = MakeEvaluatorFactory([calls](const DesignPoint& d, Evaluation* e) {
      if (calls->fetch_add(1) == 15) throw std::runtime_error("model build failed: singular mass");
      const double x = d.continuous[0], y = d.continuous[1];
      e->objectives = {x + y};
      e->constraints = {x * x + y * y};
    });
    OptimizeOptions o = driver == Driver::kNlopt ? Nlopt(NloptAlgorithm::kCobyla) : Ipopt();
    const OptimizeResult r = Optimize(p, o);
    EXPECT_EQ(r.status, Status::kEvaluationError) << r.FullReport(p);
    EXPECT_NE(r.message.find("singular mass"), std::string::npos) << r.message;
    EXPECT_TRUE(r.feasible);  // the start (0.5, 0.3) is feasible: something feasible was seen
    EXPECT_TRUE(std::isfinite(r.best_objective));
    EXPECT_LE(r.best_objective, 0.8);  // no worse than the start
  }
}

TEST(Optimize, NanEvaluationsStopNloptAndAreRejectedByIpopt) {
  // NaN whenever x > 0.9 (a region the start lies next to but the optimum is far from).
  auto make = [](std::atomic<int>* nans) {
    Problem p = Disk();
    p.space.continuous[0].initial = 0.85;
    p.make_evaluator = MakeEvaluatorFactory([nans](const DesignPoint& d, Evaluation* e) {
      const double x = d.continuous[0], y = d.continuous[1];
      const double nan = std::numeric_limits<double>::quiet_NaN();
      if (x > 0.9) nans->fetch_add(1);
      e->objectives = {x > 0.9 ? nan : x + y};
      e->constraints = {x * x + y * y};
    });
    return p;
  };
  {
    std::atomic<int> nans{0};
    const Problem p = make(&nans);
    OptimizeOptions o = Nlopt(NloptAlgorithm::kCobyla);
    o.driver.nlopt.initial_step = 0.2;  // the first step in x lands at x = 1.65
    const OptimizeResult r = Optimize(p, o);
    EXPECT_GT(nans.load(), 0);
    EXPECT_EQ(r.status, Status::kNanEvaluation) << r.FullReport(p);
    EXPECT_TRUE(r.feasible);
    EXPECT_TRUE(r.best_evaluation.IsFinite());
    EXPECT_EQ(r.starts[0].nan_evaluations, nans.load());
  }
  {
    // Penalty policy: COBYLA moves away from the NaN region and still finds the optimum.
    std::atomic<int> nans{0};
    const Problem p = make(&nans);
    OptimizeOptions o = Nlopt(NloptAlgorithm::kCobyla);
    o.driver.nlopt.initial_step = 0.2;
    o.driver.nan_policy = NanPolicy::kPenalty;
    const OptimizeResult r = Optimize(p, o);
    EXPECT_GT(nans.load(), 0);
    EXPECT_LE(Distance(r.best.continuous, kDiskOptimum), 1e-4) << r.FullReport(p);
  }
  {
    // Ipopt with finite differences: the start sits 1e-6 m from the NaN region, so the first
    // gradient's + point is NaN; Ipopt cannot recover from a failed gradient: nan_evaluation.
    std::atomic<int> nans{0};
    Problem p = make(&nans);
    p.space.continuous[0].initial = 0.9 - 1e-6;
    const OptimizeResult r = Optimize(p, Ipopt());
    EXPECT_GT(nans.load(), 0);
    EXPECT_EQ(r.status, Status::kNanEvaluation) << r.FullReport(p);
    EXPECT_TRUE(r.feasible);
    EXPECT_TRUE(r.best_evaluation.IsFinite());
  }
  {
    // Ipopt (analytic gradients): every fifth evaluator call returns NaN; Ipopt rejects those
    // trial points, shortens its steps and still converges.
    Problem p = Disk(true);
    auto calls = std::make_shared<std::atomic<int>>(0);
    p.make_evaluator = MakeEvaluatorFactory(
        [calls](const DesignPoint& d, Evaluation* e) {
          const double x = d.continuous[0], y = d.continuous[1];
          const double nan = std::numeric_limits<double>::quiet_NaN();
          const bool fail = calls->fetch_add(1) % 5 == 4;
          e->objectives = {fail ? nan : x + y};
          e->constraints = {x * x + y * y};
          e->objective_gradients = {Eigen::Vector2d(1.0, 1.0)};
          e->constraint_gradients = {Eigen::Vector2d(2 * x, 2 * y)};
        },
        true);
    const OptimizeResult r = Optimize(p, Ipopt());
    EXPECT_EQ(r.status, Status::kConverged) << r.FullReport(p);
    EXPECT_GT(r.starts[0].nan_evaluations, 0);
    EXPECT_NE(r.message.find("NaN/inf evaluations rejected"), std::string::npos) << r.message;
    EXPECT_LE(Distance(r.best.continuous, kDiskOptimum), 1e-7) << r.FullReport(p);
  }
}

TEST(Optimize, IpoptReportsNonConvergenceWithTheBestFeasiblePoint) {
  // Two iterations are not enough: the status says so and the best feasible point is kept.
  const Problem p = Disk();
  OptimizeOptions o = Ipopt();
  o.driver.ipopt.max_iterations = 2;
  const OptimizeResult r = Optimize(p, o);
  EXPECT_EQ(r.status, Status::kMaxEvaluations) << r.FullReport(p);
  EXPECT_TRUE(r.feasible);
  EXPECT_LE(r.best_objective, 0.8 + 1e-12);
}

TEST(Optimize, InfeasibleProblemIsReportedWithTheLeastInfeasiblePoint) {
  // x + y ≥ 3 on the unit disk: impossible; the least violation is at (1/√2, 1/√2).
  Problem p = Disk();
  p.constraints.push_back({"sum_floor", "m", Bound::kGreaterEqual, 3.0, 1.0});
  p.make_evaluator = MakeEvaluatorFactory([](const DesignPoint& d, Evaluation* e) {
    const double x = d.continuous[0], y = d.continuous[1];
    e->objectives = {x + y};
    e->constraints = {x * x + y * y, x + y};
  });
  for (Driver driver : {Driver::kNlopt, Driver::kIpopt}) {
    OptimizeOptions o = driver == Driver::kNlopt ? Nlopt(NloptAlgorithm::kCobyla, 3000) : Ipopt();
    const OptimizeResult r = Optimize(p, o);
    EXPECT_FALSE(r.feasible) << r.FullReport(p);
    EXPECT_NE(r.message.find("no feasible point"), std::string::npos) << r.message;
    if (driver == Driver::kIpopt) {
      EXPECT_TRUE(r.status == Status::kInfeasible || r.status == Status::kRestorationFailed)
          << r.FullReport(p);
    }
  }
}

TEST(Optimize, InvalidOptionsThrowNamingTheField) {
  const Problem p = Disk();
  OptimizeOptions o;
  o.multistart.num_starts = 0;
  try {
    Optimize(p, o);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("multistart.num_starts"), std::string::npos) << e.what();
  }
  Problem bad = Disk();
  bad.space.continuous[1].scaling = Scaling::kLog;  // lower bound −2
  EXPECT_THROW(Optimize(bad, OptimizeOptions{}), InputError);
}

// --- Discrete outer loop, warm start
// --------------------------------------------------------------

TEST(Optimize, DiscreteParametersAreAnOuterLoop) {
  // F = (x − a)² + (a − 1.2)² with a ∈ {0, 1, 2}: best a = 1, x = 1, F = 0.04.
  Problem p;
  p.space.continuous = {{"x", "m", -3.0, 3.0}};
  p.space.discrete = {IntegerParameter("a", 0, 2)};
  p.objectives = {{"f", "m^2"}};
  p.make_evaluator = MakeEvaluatorFactory([](const DesignPoint& d, Evaluation* e) {
    const double x = d.continuous[0], a = d.discrete[0];
    e->objectives = {(x - a) * (x - a) + (a - 1.2) * (a - 1.2)};
  });
  const OptimizeResult r = Optimize(p, Nlopt(NloptAlgorithm::kBobyqa));
  ASSERT_EQ(r.starts.size(), 3u);
  EXPECT_EQ(r.best.discrete[0], 1.0);
  EXPECT_NEAR(r.best.continuous[0], 1.0, 1e-6);
  EXPECT_NEAR(r.best_objective, 0.04, 1e-10);
}

TEST(Optimize, IpoptWarmStartFromItsOwnSolution) {
  const Problem p = Disk(true);
  const OptimizeResult cold = Optimize(p, Ipopt());
  OptimizeOptions o = Ipopt();
  o.driver.ipopt.warm_start = cold.starts[0].ipopt_multipliers;
  const OptimizeResult warm = Optimize(p, o);
  EXPECT_EQ(warm.status, Status::kConverged) << warm.FullReport(p);
  EXPECT_LE(Distance(warm.best.continuous, kDiskOptimum), 1e-7);
  EXPECT_LT(warm.starts[0].iterations, cold.starts[0].iterations);
  Achieved("Ipopt iterations cold", cold.starts[0].iterations);
  Achieved("Ipopt iterations warm", warm.starts[0].iterations);
}

// --- Parallel multistart: thread-count invariance
// --------------------------------------------------

TEST(Optimize, MultistartIsBitIdenticalOnOneAndTwoThreads) {
  const Problem p = Rosenbrock();
  for (NloptAlgorithm a : {NloptAlgorithm::kBobyqa, NloptAlgorithm::kCrs2}) {
    OptimizeOptions o = Nlopt(a, 1500);
    o.multistart.num_starts = 6;
    o.multistart.seed = 42;
    o.parallelism.num_threads = 1;
    const OptimizeResult one = Optimize(p, o);
    o.parallelism.num_threads = 2;
    const OptimizeResult two = Optimize(p, o);
    ASSERT_EQ(one.starts.size(), two.starts.size());
    for (std::size_t s = 0; s < one.starts.size(); ++s) {
      // Exact equality of every start's best point: bit-identical, not merely close.
      EXPECT_TRUE(one.starts[s].best.continuous == two.starts[s].best.continuous)
          << ToString(a) << " start " << s;
      EXPECT_EQ(one.starts[s].best_objective, two.starts[s].best_objective);
    }
    EXPECT_EQ(one.best_start, two.best_start);
    EXPECT_TRUE(one.best.continuous == two.best.continuous) << ToString(a);
    EXPECT_LE(Distance(one.best.continuous, Eigen::Vector2d(1.0, 1.0)), 2e-2) << one.FullReport(p);
  }
}

// Per start: its wall time and its constraints at its own best point. On the disk (x + y
// minimised on x^2 + y^2 <= 1) every converged start ends on the circle: the constraint is
// active there, its value is x^2 + y^2 at that start's point, and the run's report is its best
// start's. A budget too small to reach the circle from an interior start leaves it inactive.
TEST(Optimize, EveryStartReportsItsTimeAndItsActiveConstraints) {
  const Problem p = Disk();
  OptimizeOptions o = Nlopt(NloptAlgorithm::kCobyla, 2000);
  o.multistart.num_starts = 3;
  o.parallelism.num_threads = 2;
  const OptimizeResult r = Optimize(p, o);
  ASSERT_EQ(r.starts.size(), 3u);
  double sum = 0.0;
  for (const StartResult& s : r.starts) {
    ASSERT_EQ(s.constraints.size(), 1u) << r.FullReport(p);
    const double x = s.best.continuous[0], y = s.best.continuous[1];
    EXPECT_EQ(s.constraints[0].value, x * x + y * y);
    EXPECT_EQ(s.constraints[0].name, "disk");
    EXPECT_TRUE(s.constraints[0].active) << r.FullReport(p);
    EXPECT_FALSE(s.constraints[0].violated) << r.FullReport(p);
    EXPECT_GT(s.wall_seconds, 0.0);
    sum += s.wall_seconds;
  }
  EXPECT_LE(sum, 2 * r.wall_seconds + 1e-3);  // two threads at most
  const StartResult& best = r.starts[static_cast<std::size_t>(r.best_start)];
  ASSERT_EQ(r.constraints.size(), 1u);
  EXPECT_EQ(r.constraints[0].value, best.constraints[0].value);
  EXPECT_NE(r.FullReport(p).find("active: disk"), std::string::npos) << r.FullReport(p);

  OptimizeOptions few = Nlopt(NloptAlgorithm::kCobyla, 2);  // the start (0.5, 0.3) and one step
  const OptimizeResult short_run = Optimize(p, few);
  ASSERT_EQ(short_run.starts.size(), 1u);
  ASSERT_EQ(short_run.starts[0].constraints.size(), 1u);
  EXPECT_FALSE(short_run.starts[0].constraints[0].active) << short_run.FullReport(p);
}

TEST(Optimize, IpoptMultistartRunsSequentiallyAndParallelisesItsDifferences) {
  const Problem p = Rosenbrock();
  OptimizeOptions o = Ipopt();
  o.multistart.num_starts = 3;
  o.parallelism.num_threads = 1;
  const OptimizeResult one = Optimize(p, o);
  o.parallelism.num_threads = 2;
  const OptimizeResult two = Optimize(p, o);
  EXPECT_NE(two.message.find("sequentially"), std::string::npos) << two.message;
  for (std::size_t s = 0; s < one.starts.size(); ++s) {
    EXPECT_TRUE(one.starts[s].best.continuous == two.starts[s].best.continuous) << s;
  }
}

// Progress: one call per new evaluation, counting up by one, on 2 threads and 3 starts; a
// resumed run that replays everything reports nothing.
TEST(Optimize, ProgressCountsEveryNewEvaluationOnce) {
  const std::string path = TempPath("progress");
  std::filesystem::remove(path);
  std::atomic<int> calls{0};
  const Problem p = Rosenbrock(&calls);
  OptimizeOptions o = Nlopt(NloptAlgorithm::kCobyla, 200);
  o.multistart.num_starts = 3;
  o.parallelism.num_threads = 2;
  o.history.path = path;
  std::vector<std::size_t> seen;  // serialised by the store's lock
  o.on_evaluation = [&seen](std::size_t n) { seen.push_back(n); };
  const OptimizeResult r = Optimize(p, o);
  ASSERT_EQ(seen.size(), r.evaluations);
  EXPECT_EQ(static_cast<int>(seen.size()), calls.load());
  for (std::size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], i + 1);
  seen.clear();
  o.history.resume = true;
  const OptimizeResult again = Optimize(p, o);
  EXPECT_EQ(again.evaluations, 0u);
  EXPECT_TRUE(seen.empty());
  std::filesystem::remove(path);
}

// --- History: resume after an interruption -----------------------------------------------------

TEST(Optimize, ResumedRunReachesTheSameResultWithoutReEvaluating) {
  const std::string path = TempPath("resume");
  std::filesystem::remove(path);
  OptimizeOptions o = Nlopt(NloptAlgorithm::kCobyla, 400);
  o.multistart.num_starts = 3;

  // Reference: the uninterrupted run (no history).
  std::atomic<int> full_calls{0};
  const Problem full_problem = Rosenbrock(&full_calls);
  const OptimizeResult full = Optimize(full_problem, o);

  // Interrupted after k evaluations by a Cancelled from the evaluator.
  const int k = 57;
  Problem interrupted = Rosenbrock();
  auto calls = std::make_shared<std::atomic<int>>(0);
  interrupted.make_evaluator = MakeEvaluatorFactory([calls](const DesignPoint& d, Evaluation* e) {
    if (calls->fetch_add(1) == k) throw Cancelled("user interrupt");
    const double x = d.continuous[0], y = d.continuous[1];
    e->objectives = {(1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x)};
  });
  o.history.path = path;
  const OptimizeResult cut = Optimize(interrupted, o);
  EXPECT_EQ(cut.status, Status::kCancelled) << cut.FullReport(interrupted);
  EXPECT_EQ(cut.evaluations, static_cast<std::size_t>(k));

  // Resumed: replays the k recorded evaluations, evaluates only the rest.
  std::atomic<int> resumed_calls{0};
  const Problem resumed_problem = Rosenbrock(&resumed_calls);
  const OptimizeResult resumed = Optimize(resumed_problem, o);
  EXPECT_EQ(resumed.replayed, static_cast<std::size_t>(k));
  EXPECT_EQ(resumed_calls.load(), full_calls.load() - k);
  EXPECT_TRUE(resumed.best.continuous == full.best.continuous);
  EXPECT_EQ(resumed.best_objective, full.best_objective);
  EXPECT_EQ(resumed.status, full.status);

  // A second resume of a finished run evaluates nothing.
  std::atomic<int> again_calls{0};
  const OptimizeResult again = Optimize(Rosenbrock(&again_calls), o);
  EXPECT_EQ(again_calls.load(), 0);
  EXPECT_TRUE(again.best.continuous == full.best.continuous);
  std::filesystem::remove(path);
}

TEST(Optimize, StartRangesSplitARunAcrossProcessesWithoutChangingIt) {
  // Starts [0, 2) and [2, 4) run separately (as two processes would, each with its own history)
  // give exactly the starts of the whole run; the history has one line per evaluation.
  const std::string path = TempPath("split");
  std::filesystem::remove(path);
  const Problem p = Disk();
  OptimizeOptions o = Ipopt();
  o.multistart.num_starts = 4;
  const OptimizeResult whole = Optimize(p, o);
  o.multistart.count = 2;
  o.history.path = path;
  const OptimizeResult first = Optimize(p, o);
  std::filesystem::remove(path);
  o.multistart.first_start = 2;
  const OptimizeResult second = Optimize(p, o);
  ASSERT_EQ(first.starts.size() + second.starts.size(), whole.starts.size());
  for (int s = 0; s < 4; ++s) {
    const StartResult& part = s < 2 ? first.starts[s] : second.starts[s - 2];
    EXPECT_EQ(part.start, s);
    EXPECT_TRUE(part.best.continuous == whole.starts[s].best.continuous) << s;
  }
  std::ifstream in(path);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(in, line)) lines += line.find("\"seconds\"") != std::string::npos ? 1 : 0;
  EXPECT_EQ(lines, second.evaluations);
  std::filesystem::remove(path);
}

TEST(Optimize, CancelFlagStopsTheRun) {
  std::atomic<bool> cancel{true};
  const Problem p = Rosenbrock();
  OptimizeOptions o = Nlopt(NloptAlgorithm::kCobyla);
  o.cancel = &cancel;
  const OptimizeResult r = Optimize(p, o);
  EXPECT_EQ(r.status, Status::kCancelled) << r.FullReport(p);
  EXPECT_EQ(r.evaluations, 0u);
}

}  // namespace
}  // namespace design::optimize
