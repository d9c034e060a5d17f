// The static alignment of a rigidly coupled shaft held by AMBs (design/robust/static_alignment.h)
// against Euler-Bernoulli closed forms of a clamped-clamped uniform tube with one AMB near
// midspan holding its sensor plane at a stator offset δ:
//  - collocated (sensor at the coil plane, mid-span): F = 192 E I δ / L³, the curvature
//    |M| / EI = F L / (8 E I) = 24 δ / L² at the middle and at both ends, the control current
//    F / k_i shared by the two 45° control axes (F / (√2 k_i) each), no coil-plane offset;
//  - non-collocated (sensor 50 mm beyond the coil plane): the point load at mid-span whose
//    deflection at the sensor plane is δ, v(x) = F x² (3L − 4x) / (48 E I) for x ≤ L/2, and the
//    coil-plane offset v(L/2) − δ that the sensor does not see (thesis Fig. 8.1).
// Invariants: the sensor plane sits at δ; the response is linear in δ; a mechanism is refused.

#include "design/robust/static_alignment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/control/amb.h"
#include "design/core/error.h"
#include "design/core/units.h"

namespace design::robust {
namespace {

using units::kPi;

constexpr double kL = 2.0, kRo = 0.05, kRi = 0.045, kE = 2.1e11;

model::BeamSection Tube() {
  model::BeamSection s;
  s.youngs_modulus_Pa = kE;
  s.shear_modulus_Pa = kE / 2.6;
  s.density_kg_m3 = 7800;
  s.area_m2 = kPi * (kRo * kRo - kRi * kRi);
  s.area_moment_m4 = kPi * (std::pow(kRo, 4) - std::pow(kRi, 4)) / 4;
  s.polar_moment_m4 = 2 * s.area_moment_m4;
  s.shear_coefficient = 0.5;
  return s;
}

struct Rig {
  model::RotorModel model;
  std::vector<AmbSite> sites;
  std::vector<control::AmbPlacement> placements;
};

// The uniform tube as one segment of `elements` elements.
model::RotorSpec TubeSpec(int elements) {
  model::RotorSpec spec;
  model::SegmentSpec seg;
  seg.name = "tube";
  seg.length_m = kL;
  seg.section = Tube();
  seg.num_elements = elements;
  spec.segments.push_back(seg);
  return spec;
}

// Clamped at both ends (every DOF but the axial at the far end, so the tube is not axially
// over-constrained), one AMB at mid-span with the sensor `sensor_offset_m` beyond it.
Rig Build(double sensor_offset_m) {
  model::RotorSpec spec = TubeSpec(20);
  using model::Dof;
  spec.constraints.push_back({{0, 0.0}, {model::kAllDofs.begin(), model::kAllDofs.end()}});
  spec.constraints.push_back(
      {{0, kL}, {Dof::kLateralY, Dof::kLateralZ, Dof::kTorsion, Dof::kRotationY, Dof::kRotationZ}});
  AmbSite site;
  site.name = "AMB";
  site.at = {0, kL / 2};
  site.amb.sensor_offset_m = sensor_offset_m;
  site.amb.rotor_mass_kg = 0.0;
  std::vector<AmbSite> sites = {site};
  AddAmbsToSpec(sites, &spec);
  model::BuildOptions o;
  o.element.theory = model::BeamTheory::kEulerBernoulli;
  model::RotorModel m = model::BuildRotorModel(spec, o);
  std::vector<control::AmbPlacement> p = PlaceAmbs(m, sites);
  return {std::move(m), sites, p};
}

double EI() { return kE * Tube().area_moment_m4; }

TEST(StaticAlignment, CollocatedAmbMatchesTheClampedClampedClosedForm) {
  const Rig r = Build(0.0);
  const double delta = 100e-6;
  const StaticAlignment a =
      SolveStaticAlignment(r.model, r.sites, r.placements,
                           {StatorPosition{Eigen::Vector2d(delta, 0.0), Eigen::Vector2d::Zero()}});
  const double f = 192 * EI() * delta / std::pow(kL, 3);
  const control::AmbLinearization g = control::LinearizeAmb(r.sites[0].amb);
  ASSERT_EQ(a.ambs.size(), 1u);
  const AmbStaticState& s = a.ambs[0];
  std::cout << "[ achieved ] F = " << s.force_N(0) << " N vs " << f << " N\n";
  EXPECT_NEAR(s.force_N(0), f, 1e-8 * f);
  EXPECT_NEAR(s.force_N(1), 0.0, 1e-8 * f);
  EXPECT_NEAR(s.coil_plane_offset_m.norm(), 0.0, 1e-12 * delta);
  // The model-frame current F / k_i, split over the 45° control axes.
  EXPECT_NEAR(s.control_current_A.norm(), f / g.current_gain_N_A, 1e-8 * f / g.current_gain_N_A);
  EXPECT_NEAR(std::abs(s.control_current_A(0)), f / g.current_gain_N_A / std::sqrt(2.0),
              1e-8 * f / g.current_gain_N_A);
  const double kappa = 24 * delta / (kL * kL);
  EXPECT_NEAR(s.curvature_per_m, kappa, 1e-8 * kappa);
  EXPECT_NEAR(a.max_curvature_per_m, kappa, 1e-8 * kappa);
  EXPECT_NEAR(a.max_surface_strain, kappa * kRo, 1e-8 * kappa * kRo);
  // Linear in δ.
  const StaticAlignment b = SolveStaticAlignment(
      r.model, r.sites, r.placements,
      {StatorPosition{Eigen::Vector2d(2 * delta, 0.0), Eigen::Vector2d::Zero()}});
  EXPECT_NEAR(b.ambs[0].force_N(0), 2 * s.force_N(0), 1e-10 * f);
}

TEST(StaticAlignment, NonCollocatedSensorLeavesACoilPlaneOffsetItDoesNotSee) {
  const double d_sens = 0.05, delta = 100e-6;
  const Rig r = Build(d_sens);
  const StaticAlignment a =
      SolveStaticAlignment(r.model, r.sites, r.placements,
                           {StatorPosition{Eigen::Vector2d(delta, 0.0), Eigen::Vector2d::Zero()}});
  // The sensor at L/2 + d sits where the symmetric shape has v(L/2 − d).
  const double x = kL / 2 - d_sens;
  const double f = 48 * EI() * delta / (x * x * (3 * kL - 4 * x));
  const double v_mid = f * std::pow(kL, 3) / (192 * EI());
  const AmbStaticState& s = a.ambs[0];
  EXPECT_NEAR(s.force_N(0), f, 1e-8 * f);
  EXPECT_NEAR(s.coil_plane_offset_m(0), v_mid - delta, 1e-8 * delta);
  EXPECT_GT(s.coil_plane_offset_m(0), 0.0);  // the coil plane bows past the sensor's δ
  // The sensor plane sits at δ.
  EXPECT_NEAR((r.placements[0].sensor_rows * a.displacement)(0), delta, 1e-12 * delta);
  std::cout << "[ achieved ] coil-plane offset " << s.coil_plane_offset_m(0) * 1e6
            << " um for a 100 um stator offset\n";
}

// A tilted stator: the sensor plane's target moves with the tilt (δ + β d), so a pure tilt β
// with δ = 0 at the coil plane holds the same shaft as a stator offset β d with no tilt; only
// the coil-plane offset, measured from the stator, differs (by β d).
TEST(StaticAlignment, ATiltedStatorMovesTheSensorTarget) {
  const double d_sens = 0.05, beta = 1e-3;
  const Rig r = Build(d_sens);
  const StaticAlignment a =
      SolveStaticAlignment(r.model, r.sites, r.placements,
                           {StatorPosition{Eigen::Vector2d::Zero(), Eigen::Vector2d(beta, 0.0)}});
  EXPECT_NEAR((r.placements[0].sensor_rows * a.displacement)(0), beta * d_sens, 1e-15);
  const StaticAlignment b = SolveStaticAlignment(
      r.model, r.sites, r.placements,
      {StatorPosition{Eigen::Vector2d(beta * d_sens, 0.0), Eigen::Vector2d::Zero()}});
  EXPECT_NEAR((a.displacement - b.displacement).norm(), 0.0, 1e-12 * b.displacement.norm());
  EXPECT_NEAR(b.ambs[0].coil_plane_offset_m(0) - a.ambs[0].coil_plane_offset_m(0), -beta * d_sens,
              1e-15);
}

TEST(StaticAlignment, OffsetsOfAMisalignedLineAndBadInput) {
  const Rig r = Build(0.0);
  const std::vector<StatorPosition> o = MisalignedStators(r.sites, 1e-3, 2e-5);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_NEAR(o[0].offset_m(0), 2e-5 + 1e-3 * kL / 2, 1e-15);
  EXPECT_EQ(o[0].offset_m(1), 0.0);
  EXPECT_EQ(o[0].slope(0), 1e-3);
  EXPECT_THROW(SolveStaticAlignment(r.model, r.sites, r.placements, {}), InputError);
  // Free-free in bending with one AMB: a mechanism.
  model::RotorSpec spec = TubeSpec(4);
  spec.constraints.push_back({{0, 0.0}, {model::Dof::kAxial, model::Dof::kTorsion}});
  std::vector<AmbSite> sites = r.sites;
  AddAmbsToSpec(sites, &spec);
  const model::RotorModel free = model::BuildRotorModel(spec);
  EXPECT_THROW(
      SolveStaticAlignment(free, sites, PlaceAmbs(free, sites),
                           {StatorPosition{Eigen::Vector2d(1e-4, 0), Eigen::Vector2d::Zero()}}),
      InputError);
}

}  // namespace
}  // namespace design::robust
