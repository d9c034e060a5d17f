// Mode classification by kinetic-energy fractions (design/model/mode_energy.h) on a model whose
// modes are known in closed form: a uniform steel shaft clamped at one end and free at the
// other, every DOF free elsewhere. Its modes are Euler-Bernoulli cantilever bending pairs,
// fixed-free torsion rod modes and fixed-free axial rod modes; each must be classified as its
// kind with the whole energy in that kind, at the closed-form frequency of that kind.

#include "design/model/mode_energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "design/analysis/modes.h"
#include "model/beam_fixtures.h"

namespace design::model {
namespace {

using testing::End;
using testing::kPi;
using testing::SolidSteel;
using testing::UniformBeam;

TEST(ModeEnergy, ClassifiesCantileverBendingTorsionAndAxialRodModes) {
  const double L = 1.0;
  const int n = 40;
  const BeamSection s = SolidSteel(0.05);
  RotorSpec spec = UniformBeam(s, L, n, End::kFree, End::kFree, false);
  spec.constraints.push_back({{0, 0.0}, {kAllDofs.begin(), kAllDofs.end()}});
  BuildOptions o;
  o.element.theory = BeamTheory::kEulerBernoulli;
  const RotorModel model = BuildRotorModel(spec, o);
  const analysis::UndampedModesResult modes = analysis::UndampedModes(model);
  ASSERT_EQ(modes.status, analysis::Status::kSuccess);

  const double ct = std::sqrt(s.shear_modulus_Pa / s.density_kg_m3);
  const double ca = std::sqrt(s.youngs_modulus_Pa / s.density_kg_m3);
  const double cb =
      std::sqrt(s.youngs_modulus_Pa * s.area_moment_m4 / (s.density_kg_m3 * s.area_m2));
  const double f_axial = ca * kPi / (2 * L), f_torsion = ct * kPi / (2 * L);
  const double f_bending = 1.8751040687 * 1.8751040687 * cb / (L * L);

  int axial = 0, torsion = 0, lateral = 0;
  double first_axial = 0, first_torsion = 0, first_lateral = 0;
  for (Eigen::Index i = 0; i < modes.frequencies_rad_s.size(); ++i) {
    const double w = modes.frequencies_rad_s(i);
    if (w > 1.2 * f_axial) break;  // the first axial mode is the highest first one of the three
    const ModeEnergySplit e =
        SplitModeEnergy(model, modes.shapes.col(i).cast<std::complex<double>>());
    EXPECT_NEAR(e.lateral + e.torsional + e.axial, 1.0, 1e-12);
    const ModeKind kind = DominantKind(e);
    // Shaft elements do not couple the kinds: each mode is of one kind only.
    EXPECT_GT(std::max({e.lateral, e.torsional, e.axial}), 1.0 - 1e-9) << "mode " << i;
    if (kind == ModeKind::kAxial && axial++ == 0) first_axial = w;
    if (kind == ModeKind::kTorsional && torsion++ == 0) first_torsion = w;
    if (kind == ModeKind::kLateral && lateral++ == 0) first_lateral = w;
  }
  EXPECT_EQ(axial, 1);
  EXPECT_GE(torsion, 1);
  EXPECT_GE(lateral, 2);
  // Linear rod elements: relative error ~ (k h)^2 / 24; cubic beam elements much smaller.
  EXPECT_NEAR(first_axial / f_axial, 1.0, 1e-3);
  EXPECT_NEAR(first_torsion / f_torsion, 1.0, 1e-3);
  EXPECT_NEAR(first_lateral / f_bending, 1.0, 1e-4);
  EXPECT_STREQ(ModeKindName(ModeKind::kAxial), "axial");
}

TEST(ModeEnergy, DominantKindOfMixedAndZeroShapes) {
  EXPECT_EQ(DominantKind({0.2, 0.3, 0.5}), ModeKind::kAxial);
  EXPECT_EQ(DominantKind({0.2, 0.5, 0.3}), ModeKind::kTorsional);
  EXPECT_EQ(DominantKind({0.5, 0.2, 0.3}), ModeKind::kLateral);
  EXPECT_EQ(DominantKind({}), ModeKind::kLateral);
}

}  // namespace
}  // namespace design::model
