// The dominant subspace on the full FE model of Configuration I (164 modes, 334 states, modes to
// 99 kHz) against the dense analysis at the 4088 RPM, 2500 N m, 8 deg point under the Table 4.5
// gains. This is where a rank tolerance of 1e-9 of max(||P||, ||L||) dropped real coupling (max
// Re lambda -0.0596 against -0.0416 1/s); the default must agree. Label `long` (~1.5 CPU min).
#include <gtest/gtest.h>

#include <cstdio>

#include "design/core/units.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/study/configuration_one.h"

namespace design::robust {
namespace {

TEST(DominantSubspaceFullModelLong, AgreesWithTheDenseAnalysisOnTheFullFeModel) {
  NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.complete_repeated_groups = true;
  spec.num_modes = 1;
  spec.num_modes = NcvAmbDriveline(spec).fe_model().num_dofs();
  const NcvAmbDriveline d(spec);
  DrivelineOperatingPoint p;
  p.speed_rad_s = 4088 * units::kRpmToRadPerS;
  p.load_torque_N_m = 2500;
  p.misalignment_v_rad = 8 * units::kDegToRad;
  const control::AmbFeedback fb =
      control::UniformFeedback(d.ambs(), study::ConfigurationOneController());
  const floquet::PreparedSystem sys(ClosedLoopSystem(d.Plant(p, d.Kinematics(p)), fb));
  floquet::FloquetOptions o;
  o.multiplier_tolerance = 1e-6;
  o.associate_nominal_modes = false;
  floquet::FloquetWorkspace ws(sys);
  o.eigen_solver = floquet::EigenSolver::kDense;
  const floquet::FloquetResult dense = floquet::AnalyzeFloquet(sys, o, &ws);
  o.eigen_solver = floquet::EigenSolver::kDominantSubspace;
  const floquet::FloquetResult dominant = floquet::AnalyzeFloquet(sys, o, &ws);
  ASSERT_EQ(dense.status, floquet::FloquetStatus::kConverged);
  ASSERT_EQ(dominant.status, floquet::FloquetStatus::kConverged) << dominant.message;
  EXPECT_EQ(dense.verdict, dominant.verdict);
  // Both at 1e-6 on their own estimates.
  const double worst = floquet::MaxMultiplierDistance(dense, dominant, o.dominant_radius);
  EXPECT_LT(worst, 1e-5);
  EXPECT_NEAR(dominant.max_real_exponent_per_s, dense.max_real_exponent_per_s,
              1e-5 / (dense.spectral_radius * sys.period_s()));
  std::printf(
      "[ full model ] n %d rank %d m %d: max Re %+.7f (dominant) vs %+.7f (dense), |dmu| "
      "%.1e, steps %d vs %d\n",
      sys.num_states(), dominant.periodic_rank, dominant.subspace_dimension,
      dominant.max_real_exponent_per_s, dense.max_real_exponent_per_s, worst, dominant.steps,
      dense.steps);
}

}  // namespace
}  // namespace design::robust
