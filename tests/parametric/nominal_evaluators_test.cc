// The nominal AMB checks as evaluators of a parametric design (the FE closed loop), each against
// an independent computation:
//  - peak_sensitivity: the refined peak against a brute-force search (401 frequencies across
//    every lightly damped resonance, poles from an eigen-solve here, and 2001 across the coarse
//    grid's maximum), and a grid that ends
//    below the peak is reported as such;
//  - max_amb_force_ratio: at a speed far below every closed-loop mode the AMBs of a laterally
//    free tube carry the imbalance quasi-statically: two symmetric AMBs carry half of the
//    resultant (2/π) m e_cc Ω² of the Eq. 4.5 sine eccentricity each;
//  - min_frequency_separation: the closed-loop modes from an eigen-solve done here (E⁻¹A, not
//    control::ClosedLoopModes) and |f − f_run| / f by hand.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "design/control/amb.h"
#include "design/control/closed_loop.h"
#include "design/control/frequency_response.h"
#include "design/material/ply_strain.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/driveline.h"
#include "test_designs.h"

namespace design::parametric {
namespace {

using namespace test_designs;

// The aluminium tube free laterally (axial and torsion held at x = 0) on two collocated,
// massless AMBs at L/4 and 3L/4.
Design FreeTubeOnTwoAmbs() {
  Design d = AluminiumTube(24);
  d.driveline.structure.constraints = {{{0, 0.0}, {model::Dof::kAxial, model::Dof::kTorsion}}};
  for (double x : {0.25 * kLength, 0.75 * kLength}) {
    robust::AmbSite a = Amb(x);
    a.name = x < 1.5 ? "A" : "B";
    a.amb.rotor_mass_kg = 0;
    a.amb.rotor_polar_inertia_kg_m2 = 0;
    a.amb.rotor_transverse_inertia_kg_m2 = 0;
    a.amb.sensor_offset_m = 0;
    d.driveline.ambs.push_back(a);
  }
  d.driveline.controller.pid.kp_A_m = 15000;
  d.driveline.controller.pid.kd_A_s_m = 20;
  // Config I's structural damping (loss factor 0.002 at 50 Hz): without it the axial and
  // torsion modes, which the AMBs do not touch, are undamped and the loop only marginal.
  d.driveline.materials[0].stiffness_damping_s = 0.002 / (2 * kPi * 50.0);
  return d;
}

control::ClosedLoop LoopOf(const Design& d, double speed) {
  const model::RotorModel m =
      model::BuildRotorModel(StructureAt(d.driveline, 0.0, true), d.driveline.build);
  const model::SystemMatrices s = m.MatricesAt(speed);
  return control::AssembleClosedLoop(
      control::SecondOrderPlant{s.mass, s.damping, s.stiffness},
      control::UniformFeedback(robust::PlaceAmbs(m, d.driveline.ambs), d.driveline.controller));
}

TEST(NominalEvaluators, PeakSensitivityIsTheRefinedMaximum) {
  const Design d = FreeTubeOnTwoAmbs();
  EvaluatorSettings s;
  s.sensitivity_points = 60;  // coarse: the refinement has work to do
  const EvaluatorRegistry r = BuiltinEvaluators();
  const EvaluatorValue v = r.Get("peak_sensitivity").evaluate(d, s);
  ASSERT_TRUE(v.ok) << v.message;
  // Brute force: 401 frequencies across every lightly damped resonance (±10 ζ about each
  // closed-loop pole's damped frequency, poles from an eigen-solve here) and the coarse grid.
  const control::ClosedLoop loop = LoopOf(d, 0.0);
  const Eigen::MatrixXd a = loop.E.partialPivLu().solve(loop.A);
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  std::vector<double> fine = control::LogSpace(2 * kPi * 1.0, 2 * kPi * 2000.0, 60);
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    const double w = lambda(k).imag(), zeta = -lambda(k).real() / std::abs(lambda(k));
    if (w <= 2 * kPi * 1.0 || w >= 2 * kPi * 2000.0 || zeta > 0.05) continue;
    const double half = 10 * zeta + 1e-3;
    for (double x : control::LogSpace(w * (1 - half), w * (1 + half), 401)) fine.push_back(x);
  }
  // ... and 2001 across the coarse grid's maximum (a broad peak of the loop, not of a mode).
  const std::vector<double> coarse = control::LogSpace(2 * kPi * 1.0, 2 * kPi * 2000.0, 60);
  const control::SensitivityResult cr = control::AxisSensitivities(loop, coarse);
  const double grid = cr.worst_peak_magnitude;
  const double w0 = cr.axes[static_cast<std::size_t>(cr.worst_axis)].peak_omega_rad_s;
  const double step = std::pow(2000.0, 1.0 / 59);
  for (double x : control::LogSpace(w0 / step, w0 * step, 2001)) fine.push_back(x);
  const double brute = control::AxisSensitivities(loop, fine).worst_peak_magnitude;
  std::cout << "[ achieved ] refined " << v.value << ", fine grid " << brute << ", 60-point grid "
            << grid << "; " << v.message << "\n";
  EXPECT_GE(v.value, grid);
  EXPECT_NEAR(v.value, brute, 1e-6 * brute);
  EXPECT_GE(v.value, brute - 1e-12);  // the refinement finds at least what the fine grid does
  const char zone = control::IsoZoneLetter(control::IsoSensitivityZone(v.value));
  EXPECT_NE(v.message.find(std::string("zone ") + zone), std::string::npos) << v.message;
  // A grid that stops on the rising flank reports its end.
  s.sensitivity_high_Hz = 2.0;
  const EvaluatorValue end = r.Get("peak_sensitivity").evaluate(d, s);
  EXPECT_NE(end.message.find("end of the frequency grid"), std::string::npos) << end.message;
}

TEST(NominalEvaluators, ImbalanceForceIsQuasiStaticallyHalfTheResultantPerAmb) {
  const Design d = FreeTubeOnTwoAmbs();
  EvaluatorSettings s;
  const double omega = 5.0;  // rad/s, far below the closed-loop modes (> 50 rad/s)
  s.imbalance_sweep.speeds_rad_s = {omega};
  s.imbalance_sweep.uniform_points = 0;
  s.imbalance_sweep.insert_critical_speeds = false;
  s.imbalance_sweep.refine_peaks = false;
  s.imbalance.midspan_eccentricity_m = 2e-4;
  const EvaluatorRegistry r = BuiltinEvaluators();
  const EvaluatorValue f = r.Get("max_amb_force_ratio").evaluate(d, s);
  ASSERT_TRUE(f.ok) << f.message;
  const double mass = ShaftMass(d.driveline);
  const double resultant = 2 / kPi * mass * 2e-4 * omega * omega;
  const double per_amb = f.value * d.driveline.ambs[0].amb.peak_force_N;
  std::cout << "[ achieved ] per-AMB force " << per_amb << " N vs " << resultant / 2 << " N; "
            << f.message << "\n";
  EXPECT_NEAR(per_amb / (resultant / 2), 1.0, 1e-3);
  const EvaluatorValue i = r.Get("max_amb_current_ratio").evaluate(d, s);
  ASSERT_TRUE(i.ok) << i.message;
  EXPECT_GT(i.value, 0.0);
  // Without a sweep the evaluators say so instead of guessing one.
  s.imbalance_sweep.speeds_rad_s.clear();
  EXPECT_FALSE(r.Get("max_amb_force_ratio").evaluate(d, s).ok);
}

// The misalignment_* evaluators on the pinned-pinned aluminium tube with one collocated AMB at
// mid-span and the AMB line tilted by θ about x = 0 (stator offset δ = θ L/2): Euler-Bernoulli
// closed forms F = 48 E I δ / L³, κ = F L / (4 E I) = 12 δ / L² at mid-span (the largest),
// surface strain κ r_o, the control current F / k_i over the two 45° axes (F / (√2 k_i) each),
// no coil-plane offset for a collocated sensor.
// One AMB at mid-span, its sensor collocated and its rotor massless (the closed forms' load).
robust::AmbSite MidspanCollocatedAmb() {
  robust::AmbSite amb = Amb(kLength / 2);
  amb.amb.sensor_offset_m = 0.0;
  amb.amb.rotor_mass_kg = 0.0;
  return amb;
}

TEST(NominalEvaluators, StaticMisalignmentMatchesThePinnedPinnedClosedForm) {
  Design d = AluminiumTube(16);
  const robust::AmbSite amb = MidspanCollocatedAmb();
  d.driveline.ambs = {amb};
  EvaluatorSettings s;
  s.static_misalignment_angle_rad = 1e-4;
  const double delta = 1e-4 * kLength / 2;
  const double ro = 0.1143 / 2, ri = ro - 1.651e-3;
  const double ei = 75e9 * kPi * (std::pow(ro, 4) - std::pow(ri, 4)) / 4;
  const double f = 48 * ei * delta / std::pow(kLength, 3);
  const double kappa = f * kLength / (4 * ei);
  const double ki = control::LinearizeAmb(amb.amb).current_gain_N_A;
  const EvaluatorRegistry r = BuiltinEvaluators();
  auto value = [&](const char* name) {
    const EvaluatorValue v = r.Get(name).evaluate(d, s);
    EXPECT_TRUE(v.ok) << name << ": " << v.message;
    return v.value;
  };
  EXPECT_NEAR(value("misalignment_max_static_current_A"), f / (ki * std::sqrt(2.0)), 1e-8 * f / ki);
  EXPECT_NEAR(value("misalignment_max_amb_curvature_per_m"), kappa, 1e-8 * kappa);
  EXPECT_NEAR(value("misalignment_max_surface_strain"), kappa * ro, 1e-8 * kappa * ro);
  EXPECT_NEAR(value("misalignment_max_coil_plane_offset_m"), 0.0, 1e-12);
  std::cout << "[ achieved ] 0.1 mrad: " << f << " N, strain " << kappa * ro << "\n";
  // No misalignment, no static load.
  s.static_misalignment_angle_rad = 0.0;
  EXPECT_EQ(value("misalignment_max_static_current_A"), 0.0);
}

// misalignment_max_ply_strain_ratio on the same tube made of the Table 5.1 ply: the mid-span
// curvature of the closed form, 12 δ / L², does not depend on the wall's stiffness, so the
// evaluator must equal material::WorstPlyStrain (checked against hand CLT in
// tests/material/ply_strain_test.cc) of the layup at that curvature and the tube's outer radius.
TEST(NominalEvaluators, PlyStrainRatioIsTheLayupsAtTheClosedFormCurvature) {
  Design d = FmcTube(45 * kDeg, 0.772e-3);
  d.driveline.ambs = {MidspanCollocatedAmb()};
  EvaluatorSettings s;
  s.static_misalignment_angle_rad = 1e-3;
  const double kappa = 12 * (1e-3 * kLength / 2) / (kLength * kLength);
  const material::PlyStrainResult hand =
      material::WorstPlyStrain(d.driveline.materials[0].layup, 0.1143 / 2, kappa);
  const EvaluatorRegistry r = BuiltinEvaluators();
  const EvaluatorValue v = r.Get("misalignment_max_ply_strain_ratio").evaluate(d, s);
  ASSERT_TRUE(v.ok) << v.message;
  std::cout << "[ achieved ] 1 mrad on the [45/-45/-90/90] tube: ply strain ratio " << v.value
            << " (" << v.message << ") vs " << hand.ratio << " at kappa = " << kappa << " 1/m\n";
  EXPECT_NEAR(v.value, hand.ratio, 1e-8 * hand.ratio);
  EXPECT_NE(v.message.find(hand.governing), std::string::npos) << v.message;
  // An aluminium tube has no plies: the evaluator says so.
  Design al = AluminiumTube(16);
  al.driveline.ambs = d.driveline.ambs;
  const EvaluatorValue none = r.Get("misalignment_max_ply_strain_ratio").evaluate(al, s);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.message.find("laminated"), std::string::npos) << none.message;
}

TEST(NominalEvaluators, FrequencySeparationFromAnIndependentEigenSolve) {
  const Design d = FreeTubeOnTwoAmbs();
  EvaluatorSettings s;
  s.frequency_placement.operating_speed_rad_s = 300.0;
  s.frequency_placement.band_points = 1;  // Ω_0 only
  s.frequency_placement.orders = {1};
  s.frequency_placement.max_frequency_hz = 150.0;
  s.frequency_placement.max_damping_ratio = 0.2;
  const EvaluatorValue v = BuiltinEvaluators().Get("min_frequency_separation").evaluate(d, s);
  ASSERT_TRUE(v.ok) << v.message;
  const control::ClosedLoop loop = LoopOf(d, 300.0);
  const Eigen::MatrixXd a = loop.E.partialPivLu().solve(loop.A);
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  const double f_run = 300.0 / (2 * kPi);
  double expected = HUGE_VAL;
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    if (lambda(k).imag() <= 0) continue;
    const double f = lambda(k).imag() / (2 * kPi), zeta = -lambda(k).real() / std::abs(lambda(k));
    if (f > 150.0 || zeta > 0.2) continue;
    expected = std::min(expected, std::abs(f - f_run) / f);
  }
  ASSERT_TRUE(std::isfinite(expected));
  std::cout << "[ achieved ] separation " << v.value << " vs " << expected << "; " << v.message
            << "\n";
  // The two eigen-solvers agree on the ζ = 0.002 mode's frequency to ~1e-6 relative.
  EXPECT_NEAR(v.value, expected, 1e-5);
}

}  // namespace
}  // namespace design::parametric
