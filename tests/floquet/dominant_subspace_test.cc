// The dominant-subspace Floquet analysis (EigenSolver::kDominantSubspace) against the dense
// analysis of the same systems: every multiplier the dense analysis finds with |mu| >= the
// dominant radius must be found to the stated tolerance, the verdict and margin must agree, and
// the dense multipliers left out must lie below the reported bound. The rank of the periodic part
// is checked against the construction of the NCV-shaped system (16 coupling coordinates).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "design/core/error.h"
#include "design/floquet/floquet.h"
#include "floquet/driveline_like_system.h"

namespace design::floquet {
namespace {

// Both analyses meet 1e-8 on their own estimates; agreement within 10x that.
constexpr double kAgreement = 1e-7;
// Multipliers between the bound and the radius (the guard part) are located, not refined.
constexpr double kGuardAgreement = 1e-4;

FloquetResult Analyze(const PreparedSystem& sys, EigenSolver solver) {
  FloquetOptions o;
  o.eigen_solver = solver;
  FloquetWorkspace ws(sys);
  return AnalyzeFloquet(sys, o, &ws);
}

// Checks `dominant` against `dense`: the near-unit multipliers, margin, verdict and the bound.
void ExpectAgreement(const FloquetResult& dense, const FloquetResult& dominant, double radius,
                     const char* what) {
  ASSERT_EQ(dense.eigen_solver_used, EigenSolver::kDense);
  ASSERT_EQ(dominant.eigen_solver_used, EigenSolver::kDominantSubspace) << what;
  ASSERT_EQ(dominant.status, FloquetStatus::kConverged) << what << ": " << dominant.message;
  const double worst = MaxMultiplierDistance(dense, dominant, radius);
  EXPECT_LT(worst, kAgreement) << what;
  EXPECT_EQ(dense.verdict, dominant.verdict) << what;
  EXPECT_NEAR(dense.spectral_radius, dominant.spectral_radius, kAgreement) << what;
  EXPECT_LT(dominant.bounded_radius, radius) << what;
  // Every dense multiplier either has a partner among the dominant ones or lies below the bound.
  Eigen::VectorXcd mu(dominant.multipliers.size());
  for (std::size_t i = 0; i < dominant.multipliers.size(); ++i)
    mu(static_cast<Eigen::Index>(i)) = dominant.multipliers[i].multiplier;
  int unmatched_above = 0;
  for (const FloquetMultiplier& m : dense.multipliers) {
    const double distance = (mu.array() - m.multiplier).abs().minCoeff();
    if (distance > kGuardAgreement &&
        std::abs(m.multiplier) > dominant.bounded_radius + kGuardAgreement)
      ++unmatched_above;
  }
  EXPECT_EQ(unmatched_above, 0) << what;
  std::printf(
      "[ dominant ] %-28s n %3d m %3d rank %2d rho %.9f  |dmu| %.1e  bound %.3f  %d "
      "block applications, %d vs %d steps\n",
      what, static_cast<int>(dense.multipliers.size()), dominant.subspace_dimension,
      dominant.periodic_rank, dominant.spectral_radius, worst, dominant.bounded_radius,
      dominant.subspace_iterations, dominant.steps, dense.steps);
}

TEST(DominantSubspace, NcvShapedSystemMatchesTheDenseAnalysis) {
  for (int rpm : {100, 1000, 5000}) {
    const PreparedSystem sys(testing::DrivelineLikeLowRankSystem(80, rpm, 16, 0.005));
    const FloquetResult dense = Analyze(sys, EigenSolver::kDense);
    const FloquetResult dominant = Analyze(sys, EigenSolver::kDominantSubspace);
    // The periodic part acts through the 16 coupling coordinates of the construction.
    EXPECT_EQ(dominant.periodic_rank, 16);
    ExpectAgreement(dense, dominant, FloquetOptions{}.dominant_radius,
                    ("low rank, " + std::to_string(rpm) + " rpm").c_str());
  }
}

TEST(DominantSubspace, ParametricallyUnstableSystemIsUnstableWithTheSameMargin) {
  // 2% periodic stiffness: parametric resonance at 1000 RPM (rho > 1).
  const PreparedSystem sys(testing::DrivelineLikeLowRankSystem(80, 1000, 16, 0.02));
  const FloquetResult dense = Analyze(sys, EigenSolver::kDense);
  const FloquetResult dominant = Analyze(sys, EigenSolver::kDominantSubspace);
  ASSERT_EQ(dense.verdict, Verdict::kUnstable);
  ExpectAgreement(dense, dominant, FloquetOptions{}.dominant_radius, "low rank unstable");
  EXPECT_NEAR(dense.max_real_exponent_per_s, dominant.max_real_exponent_per_s,
              kAgreement / (dense.spectral_radius * sys.period_s()));
}

TEST(DominantSubspace, FullRankPeriodicPartStillMatches) {
  // A random full periodic stiffness: rank = active rows, the method is correct but not cheap.
  const PreparedSystem sys(testing::DrivelineLikeSystem(60, 1000));
  const FloquetResult dense = Analyze(sys, EigenSolver::kDense);
  const FloquetResult dominant = Analyze(sys, EigenSolver::kDominantSubspace);
  EXPECT_EQ(dominant.periodic_rank, 30);
  ExpectAgreement(dense, dominant, FloquetOptions{}.dominant_radius, "full rank, 1000 rpm");
}

TEST(DominantSubspace, AutomaticKeepsTheDenseAnalysisBitForBitOnSmallModels) {
  const PreparedSystem sys(testing::DrivelineLikeLowRankSystem(46, 1000, 16, 0.005));
  const FloquetResult automatic = Analyze(sys, EigenSolver::kAutomatic);
  const FloquetResult dense = Analyze(sys, EigenSolver::kDense);
  EXPECT_EQ(automatic.eigen_solver_given, EigenSolver::kAutomatic);
  EXPECT_EQ(automatic.eigen_solver_used, EigenSolver::kDense);
  ASSERT_EQ(automatic.multipliers.size(), dense.multipliers.size());
  for (std::size_t i = 0; i < dense.multipliers.size(); ++i)
    EXPECT_EQ(automatic.multipliers[i].multiplier, dense.multipliers[i].multiplier);
  EXPECT_EQ(automatic.max_real_exponent_per_s, dense.max_real_exponent_per_s);
}

TEST(DominantSubspace, AutomaticKeepsDenseWhereEveryMultiplierIsNearTheCircle) {
  // At 5000 RPM every chain mode of this lightly damped system is near the unit circle, so the
  // subspace would be the whole space (m = n): the cost model keeps the dense analysis even with
  // the state floor lifted. (Configuration I, whose high modes decay, is the other side:
  // tests/robust/dominant_subspace_config1_test.cc.)
  const PreparedSystem sys(testing::DrivelineLikeLowRankSystem(80, 5000, 16, 0.005));
  FloquetOptions o;
  o.dominant_min_states = 1;
  FloquetWorkspace ws(sys);
  const FloquetResult automatic = AnalyzeFloquet(sys, o, &ws);
  EXPECT_EQ(automatic.eigen_solver_used, EigenSolver::kDense) << automatic.message;
}

TEST(DominantSubspace, RefusesWhatItCannotDo) {
  const PreparedSystem sys(testing::DrivelineLikeLowRankSystem(46, 1000, 16, 0.005));
  FloquetOptions o;
  o.eigen_solver = EigenSolver::kDominantSubspace;
  o.method = Method::kMagnus4;
  FloquetWorkspace ws(sys);
  EXPECT_THROW(AnalyzeFloquet(sys, o, &ws), InputError);
  std::string error;
  o = FloquetOptions{};
  o.dominant_radius = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("dominant_radius"), std::string::npos);
  o = FloquetOptions{};
  o.dominant_guard_ratio = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("dominant_guard_ratio"), std::string::npos);
  EXPECT_STREQ(EigenSolverName(EigenSolver::kDominantSubspace), "dominant_subspace");
}

}  // namespace
}  // namespace design::floquet
