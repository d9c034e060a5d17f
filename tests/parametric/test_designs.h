#pragma once
// Designs shared by the design-problem and gradient tests: an aluminium tube (Table 4.1 section,
// pinned-pinned laterally, torsion and axial held at x = 0), the same tube of the Table 5.1 ply,
// a Table 4.2 AMB, and Configuration I (9 modes) with a coarse uncertainty box.

#include <cmath>

#include "design/core/units.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/design_variables.h"
#include "design/parametric/driveline.h"
#include "design/parametric/evaluators.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/study/configuration_one.h"

namespace design::parametric::test_designs {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180;
inline constexpr double kLength = 3.0;

// Driver settings of the closed-form tests: tight tolerances, a generous budget.
inline optimize::OptimizeOptions TightOptions(int threads = 1, int starts = 1) {
  optimize::OptimizeOptions o;
  o.driver.max_evaluations = 300;
  o.driver.x_tolerance = 1e-10;
  o.driver.f_tolerance = 1e-14;
  o.multistart.num_starts = starts;
  o.parallelism = parallel::Parallelism{threads};
  return o;
}

// An aluminium tube (Table 4.1), pinned-pinned laterally, torsion and axial held at x = 0.
inline Design AluminiumTube(int elements = 16) {
  Design d;
  Driveline& dl = d.driveline;
  dl.build.element.theory = model::BeamTheory::kEulerBernoulli;
  material::ShaftMaterial m;
  m.name = "Al";
  m.density_kg_m3 = 2800;
  m.youngs_modulus_Pa = 75e9;
  m.shear_modulus_Pa = 27e9;
  dl.materials.push_back(m);
  model::SegmentSpec s;
  s.name = "tube";
  s.length_m = kLength;
  s.num_elements = elements;
  dl.structure.segments.push_back(s);
  dl.walls.push_back({0, 0.1143, 1.651e-3});
  using model::Dof;
  dl.structure.constraints.push_back(
      {{0, 0.0}, {Dof::kAxial, Dof::kLateralY, Dof::kLateralZ, Dof::kTorsion}});
  dl.structure.constraints.push_back({{0, kLength}, {Dof::kLateralY, Dof::kLateralZ}});
  dl.controller.pid.kp_A_m = 15000;
  dl.controller.pid.kd_A_s_m = 10;
  return d;
}

// The same tube of the Table 5.1 ply in [theta, -theta, -90, 90], each ply `ply_m` thick.
inline Design FmcTube(double theta, double ply_m) {
  Design d = AluminiumTube();
  material::ShaftMaterial fmc;
  fmc.name = "FMC";
  fmc.layup =
      material::MakeLayup(material::OrthotropicPly{1650, 115e9, 0.275e9, 0.250e9, 0.38, 0, 0, 0},
                          {theta, -theta, -90 * kDeg, 90 * kDeg}, ply_m);
  d.driveline.materials = {fmc};
  d.driveline.walls[0].material = 0;
  return d;
}

// An AMB called "AMB" at x on the tube, Table 4.2 data.
inline robust::AmbSite Amb(double x_m) {
  robust::AmbSite a;
  a.name = "AMB";
  a.at = {0, x_m};
  return a;
}

// The minimum-mass tube at f1 >= 40 Hz over its outer diameter (wall 1.651 mm), and its optimum
// in closed form: for a pinned-pinned Euler-Bernoulli tube f1 = (pi / L)^2 sqrt(E (ro^2 + ri^2)
// / (4 rho)) / (2 pi), so ro^2 + (ro - t)^2 = 4 rho / E (2 pi f* L^2 / pi^2)^2 has one root.
inline constexpr double kTubeWall = 1.651e-3;
inline constexpr double kTubeFrequencyBound = 40.0;

inline DesignProblem MinimumMassTube() {
  DesignProblem p;
  p.baseline = AluminiumTube();
  p.variables = {{"od", VariableKind::kOuterDiameter, "tube", {}, 0.05, 0.2}};
  p.objective = {"shaft_mass_kg", optimize::Sense::kMinimize, 1.0};
  p.constraints = {
      {"first_bending_frequency_Hz", optimize::Bound::kGreaterEqual, kTubeFrequencyBound, 1.0}};
  return p;
}

// The outer diameter at which the pinned-pinned tube's first bending frequency (Euler-Bernoulli,
// f = (pi / L)^2 sqrt(E I / (rho A)) / (2 pi)) equals `frequency_hz`.
inline double MinimumMassTubeDiameter(double frequency_hz = kTubeFrequencyBound) {
  const double t = kTubeWall;
  const double rhs =
      4 * 2800 / 75e9 * std::pow(2 * kPi * frequency_hz * kLength * kLength / (kPi * kPi), 2);
  // 2 ro^2 - 2 t ro + t^2 - rhs = 0
  return 2 * (2 * t + std::sqrt(4 * t * t - 8 * (t * t - rhs))) / 4;
}

// Configuration I with 9 modes (the fewest that keep the bending pairs whole; cheaper than the
// thesis's 20, and the comparison does not depend on the count).
inline robust::NcvAmbDrivelineSpec NineModes() {
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;
  return spec;
}

// Configuration I as a parametric design: the structure's sections as given (no material, so
// nothing depends on temperature), the Table 4.2 AMBs, the Table 4.5 chain, the NCV chain of
// Tables 4.1–4.3.
inline Design ConfigurationOne() {
  Design d;
  d.driveline = DrivelineFromNcvSpec(NineModes());
  return d;
}

inline EvaluatorSettings CoarseBox() {
  EvaluatorSettings s;
  s.robust.box.speeds_rad_s = {0.0, 2500 * units::kRpmToRadPerS, 4815 * units::kRpmToRadPerS};
  s.robust.box.torques_N_m = {0.0, 2500.0};
  s.robust.box.misalignments_rad = {0.0, 4 * units::kPi / 180};
  s.robust.refine_speeds = true;
  s.robust.floquet.multiplier_tolerance = 1e-6;
  return s;
}

}  // namespace design::parametric::test_designs
