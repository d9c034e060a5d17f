// Strain-energy loss factors: single-ply limits, load-magnitude independence, energy
// partition, and the equivalent viscous coefficient.

#include "design/material/damping.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::material {
namespace {

constexpr double kDeg = units::kDegToRad;
constexpr double kRoundOff = 1e-12;

OrthotropicPly DampedPly() {
  OrthotropicPly p;
  p.density_kg_m3 = 1650.0;
  p.longitudinal_modulus_Pa = 115e9;
  p.transverse_modulus_Pa = 0.275e9;
  p.in_plane_shear_modulus_Pa = 0.25e9;
  p.major_poisson_ratio = 0.38;
  p.longitudinal_loss_factor = 0.0011;
  p.transverse_loss_factor = 0.080;
  p.shear_loss_factor = 0.085;
  return p;
}

// Under σ1 alone the only energy is ½σ1ε1 (σ2 = τ12 = 0 make U2 = U12 = 0 even though
// ε2 = −ν12 ε1 ≠ 0), so η = ηl exactly; likewise σ2 alone gives ηt and τ12 alone ηlt.
TEST(LaminateLossFactor, UnidirectionalPlyReturnsPlyLossFactors) {
  const OrthotropicPly p = DampedPly();
  const Layup zero = MakeLayup(p, {0.0}, 1e-3);
  const Layup ninety = MakeLayup(p, {90 * kDeg}, 1e-3);
  for (WallDeformation def : {WallDeformation::kMembrane, WallDeformation::kFreeCurvature}) {
    EXPECT_NEAR(LaminateLossFactor(zero, TubeBendingLoadCase(def)).loss_factor,
                p.longitudinal_loss_factor, kRoundOff);
    EXPECT_NEAR(LaminateLossFactor(ninety, TubeBendingLoadCase(def)).loss_factor,
                p.transverse_loss_factor, kRoundOff);
    EXPECT_NEAR(LaminateLossFactor(zero, TubeTorsionLoadCase(def)).loss_factor, p.shear_loss_factor,
                kRoundOff);
    EXPECT_NEAR(LaminateLossFactor(ninety, TubeTorsionLoadCase(def)).loss_factor,
                p.shear_loss_factor, kRoundOff);
  }
  const LossFactorResult r = LaminateLossFactor(zero, TubeBendingLoadCase());
  EXPECT_NEAR(r.longitudinal_energy_fraction, 1.0, kRoundOff);
  EXPECT_NEAR(r.transverse_energy_fraction, 0.0, kRoundOff);
  EXPECT_NEAR(r.shear_energy_fraction, 0.0, kRoundOff);
}

TEST(LaminateLossFactor, IndependentOfLoadMagnitudeAndFractionsSumToOne) {
  const Layup layup = MakeLayup(DampedPly(), {30 * kDeg, -60 * kDeg, 10 * kDeg}, 0.5e-3);
  WallLoadCase unit;
  unit.force_resultants_N_m = Eigen::Vector3d(1.0, -0.3, 0.4);
  unit.moment_resultants_N = Eigen::Vector3d(0.0, 1e-4, -2e-4);
  unit.deformation = WallDeformation::kFreeCurvature;
  WallLoadCase big = unit;
  big.force_resultants_N_m *= 3.7e5;
  big.moment_resultants_N *= 3.7e5;
  const LossFactorResult a = LaminateLossFactor(layup, unit);
  const LossFactorResult b = LaminateLossFactor(layup, big);
  EXPECT_NEAR(a.loss_factor, b.loss_factor, kRoundOff);
  EXPECT_NEAR(
      a.longitudinal_energy_fraction + a.transverse_energy_fraction + a.shear_energy_fraction, 1.0,
      kRoundOff);
  // A loss factor is an energy-weighted mean of the ply loss factors.
  EXPECT_GE(a.loss_factor, 0.0011);
  EXPECT_LE(a.loss_factor, 0.085);
}

// Energy check of the free-curvature integration: the strain energy ½(N·ε⁰ + M·κ) must equal
// the ply-by-ply energy; equivalently, with all loss factors equal to η the laminate returns η.
TEST(LaminateLossFactor, EqualPlyLossFactorsGiveTheSameLaminateLossFactor) {
  OrthotropicPly p = DampedPly();
  p.longitudinal_loss_factor = p.transverse_loss_factor = p.shear_loss_factor = 0.05;
  const Layup layup = MakeLayup(p, {45 * kDeg, -45 * kDeg, -90 * kDeg, 90 * kDeg}, 0.772e-3);
  WallLoadCase load;
  load.force_resultants_N_m = Eigen::Vector3d(1.0, 0.2, -0.5);
  load.moment_resultants_N = Eigen::Vector3d(3e-4, 0.0, 1e-4);
  load.deformation = WallDeformation::kFreeCurvature;
  EXPECT_NEAR(LaminateLossFactor(layup, load).loss_factor, 0.05, kRoundOff);
}

TEST(LaminateLossFactor, RejectsZeroLoad) {
  const Layup layup = MakeLayup(DampedPly(), {0.0}, 1e-3);
  EXPECT_THROW(LaminateLossFactor(layup, WallLoadCase{}), InputError);
}

TEST(StiffnessProportionalDamping, IsLossFactorOverCircularFrequency) {
  // One cycle at ω of C = ξK dissipates π ξ ω x0ᵀK x0; hysteretic damping η dissipates
  // π η x0ᵀK x0: equal for ξ = η/ω.
  const double omega = 2 * units::kPi * 10.0;
  EXPECT_DOUBLE_EQ(StiffnessProportionalDamping(0.02, omega), 0.02 / omega);
  EXPECT_THROW(StiffnessProportionalDamping(0.02, 0.0), InputError);
  EXPECT_THROW(StiffnessProportionalDamping(-0.1, omega), InputError);
}

}  // namespace
}  // namespace design::material
