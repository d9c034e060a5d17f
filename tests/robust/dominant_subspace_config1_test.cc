// Configuration I closed loops of a larger modal model (60 modes) analysed twice: the dense
// Floquet analysis and the dominant subspace (floquet::EigenSolver::kDominantSubspace), on both
// sides of a stability boundary (the levitation limit in k_p) and at the 20-mode model's ~4090
// RPM, 8 deg zone point under the Table 4.5 gains. Every multiplier the
// dense analysis finds with |mu| >= the dominant radius must be matched, the margin and verdict
// must agree, and nothing above the reported bound may be missing.
#include <gtest/gtest.h>

#include <cstdio>

#include "design/core/units.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/study/configuration_one.h"

namespace design::robust {
namespace {

constexpr double kAgreement = 1e-7;       // both analyses meet 1e-8 on their own estimates
constexpr double kGuardAgreement = 1e-4;  // multipliers below the radius: located, not refined

struct Point {
  double rpm, torque_N_m, deg, kp_A_m, kd_A_s_m;
  floquet::Verdict expected;
};

TEST(DominantSubspaceConfigOne, MatchesTheDenseAnalysisOnBothSidesOfTheBoundary) {
  NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 60;
  spec.complete_repeated_groups = true;
  const NcvAmbDriveline driveline(spec);
  // The levitation boundary (k_p near 5000 A/m with a converged basis): k_p = 4000 A/m is
  // unstable at speed (a real multiplier above 1), 15000 A/m stable. The 4088 RPM, 8 deg point of
  // the 20-mode zone is stable with 60 modes (docs/validation/config1.md, verdict vs order).
  for (const Point& p : {Point{1000, 2500, 2, 4000, 175, floquet::Verdict::kUnstable},
                         Point{1000, 2500, 2, 15000, 175, floquet::Verdict::kStable},
                         Point{4088, 2500, 8, 15000, 175, floquet::Verdict::kStable}}) {
    DrivelineOperatingPoint op;
    op.speed_rad_s = p.rpm * units::kRpmToRadPerS;
    op.load_torque_N_m = p.torque_N_m;
    op.misalignment_v_rad = p.deg * units::kDegToRad;
    control::AxisControllerOptions k = study::ConfigurationOneController();
    k.pid.kp_A_m = p.kp_A_m;
    k.pid.kd_A_s_m = p.kd_A_s_m;
    const control::AmbFeedback fb = control::UniformFeedback(driveline.ambs(), k);
    const floquet::PreparedSystem sys(
        ClosedLoopSystem(driveline.Plant(op, driveline.Kinematics(op)), fb));
    floquet::FloquetWorkspace ws(sys);
    floquet::FloquetOptions o;
    o.associate_nominal_modes = false;
    o.eigen_solver = floquet::EigenSolver::kDense;
    const floquet::FloquetResult dense = floquet::AnalyzeFloquet(sys, o, &ws);
    o.eigen_solver = floquet::EigenSolver::kDominantSubspace;
    const floquet::FloquetResult dominant = floquet::AnalyzeFloquet(sys, o, &ws);
    o.eigen_solver = floquet::EigenSolver::kAutomatic;
    const floquet::FloquetResult automatic = floquet::AnalyzeFloquet(sys, o, &ws);
    ASSERT_EQ(dense.status, floquet::FloquetStatus::kConverged) << dense.message;
    ASSERT_EQ(dominant.status, floquet::FloquetStatus::kConverged) << dominant.message;
    EXPECT_EQ(dense.verdict, p.expected)
        << p.rpm << " rpm, kp " << p.kp_A_m << ", kd " << p.kd_A_s_m;
    EXPECT_EQ(dominant.verdict, dense.verdict);
    const double worst = floquet::MaxMultiplierDistance(dense, dominant, o.dominant_radius);
    EXPECT_LT(worst, kAgreement);
    EXPECT_NEAR(dominant.max_real_exponent_per_s, dense.max_real_exponent_per_s,
                kAgreement / (dense.spectral_radius * sys.period_s()));
    EXPECT_LT(dominant.bounded_radius, o.dominant_radius);
    // Dense multipliers between the bound and the radius (the guard part, not error-controlled)
    // all have a partner to a looser tolerance: nothing above the bound is missing.
    for (const floquet::FloquetMultiplier& m : dense.multipliers) {
      if (std::abs(m.multiplier) <= dominant.bounded_radius + kGuardAgreement) continue;
      double nearest = 1e300;
      for (const floquet::FloquetMultiplier& d : dominant.multipliers)
        nearest = std::min(nearest, std::abs(d.multiplier - m.multiplier));
      EXPECT_LT(nearest, kGuardAgreement) << "dense multiplier " << m.multiplier << " missed";
    }
    std::printf("[ config1 ] automatic: %s\n",
                floquet::EigenSolverName(automatic.eigen_solver_used));
    std::printf(
        "[ config1 ] %4.0f rpm %4.0f N m %g deg kp %5.0f kd %3.0f: n %d r %d rank %d m %d  max Re "
        "%+.6f vs "
        "%+.6f 1/s, |dmu| %.1e, bound %.3f, steps %d/%d, %d block applications\n",
        p.rpm, p.torque_N_m, p.deg, p.kp_A_m, p.kd_A_s_m, sys.num_states(), sys.num_active_rows(),
        dominant.periodic_rank, dominant.subspace_dimension, dense.max_real_exponent_per_s,
        dominant.max_real_exponent_per_s, worst, dominant.bounded_radius, dense.steps,
        dominant.steps, dominant.subspace_iterations);
  }
}

}  // namespace
}  // namespace design::robust
