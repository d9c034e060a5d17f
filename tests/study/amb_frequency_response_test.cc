// The amb_frequency_response study kind end to end on a rigid rotor levitated by one AMB, whose
// two control axes are two decoupled single-mass loops: the sensitivity must be the closed form
// S = 1/(1 + L), L = C_PID C_lead-lag C_low-pass C_Pade C_amp P with P = k_i / (m s^2 - k_x) and
// every block written here by hand; the refined peak must match the closed form's maximum; the
// closed-loop modes must be the roots of the hand-derived characteristic polynomial; and the
// shipped AH-64 study must run, be stable and write every output.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <atomic>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "design/study/kinds.h"
#include "design/study/progress.h"
#include "design/study/run_context.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;
using testing::Csv;
using testing::ReadCsv;
using cd = std::complex<double>;

// Rotor: one element 50 mm long, 100 mm diameter, rotations, axial and torsion held at both
// nodes, so only the lateral translations move. The stiffness is made artificially large
// (E = 2e15 Pa) and the density ten times steel's, so that the rotor weighs 30.6 kg (the loop's
// crossover kd k_i / m = 2.1e3 rad/s sits where the filters' phase lag matters), while the
// element's own mode stays near 1.1e7 rad/s: rigid to within (omega / omega_flex)^2 < 2e-6
// below 2 kHz.
constexpr double kDensity = 78000, kLength = 0.05, kDiameter = 0.1;
const double kMass = kDensity * M_PI / 4 * kDiameter * kDiameter * kLength;

// Table 4.2 AMB with the sensor in the coil plane.
constexpr double kGb = 9.1e-6, kBias = 2.5, kGap = 500e-6;
const double kKx = 4 * kGb * kBias * kBias / (kGap * kGap * kGap);
const double kKi = 4 * kGb * kBias / (kGap * kGap);
constexpr double kKp = 15000, kKd = 175, kKI = 1000;

std::string RotorStudy(const std::string& controller_extra, const std::string& frequency) {
  return R"(kind = "amb_frequency_response"
speed_rpm = 0
[frequency]
)" + frequency +
         R"(
[driveline]
element = "rayleigh"
[[driveline.materials]]
name = "rigid"
density_kg_m3 = 78000
youngs_modulus_GPa = 2e6
shear_modulus_GPa = 8e5
[[driveline.segments]]
name = "rotor"
start_m = 0.0
length_m = 0.05
outer_diameter_m = 0.1
material = "rigid"
elements = 1
[[driveline.constraints]]
segment = "rotor"
x_m = 0.0
dofs = ["axial", "torsion", "rotation_y", "rotation_z"]
[[driveline.constraints]]
segment = "rotor"
x_m = 0.05
dofs = ["axial", "torsion", "rotation_y", "rotation_z"]
[[driveline.ambs]]
name = "AMB"
segment = "rotor"
x_m = 0.0
sensor_offset_mm = 0
rotor_mass_kg = 0
[driveline.controller]
kp_A_m = 15000
kd_A_s_m = 175
ki_A_m_s = 1000
)" + controller_extra;
}

struct StudyRun {
  fs::path dir;
  nlohmann::json results;
};

StudyRun RunStudy(const std::string& text, const std::string& name, const std::string& file = "") {
  const StudyInput in =
      file.empty() ? StudyInput::Parse(text, name + ".toml") : StudyInput::Load(file);
  const auto kind = MakeAmbFrequencyResponseStudyKind();
  EXPECT_EQ(in.Root().String("kind"), kind->name());
  in.Root().String("title", "");  // read by the runner, not the kind
  const auto prepared = kind->Prepare(in.Root());
  in.CheckAllKnown();
  StudyRun r;
  r.dir = fs::temp_directory_path() / ("amb_frf_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(r.dir);
  RunOptions options;
  options.output_dir = r.dir.string();
  options.plots.enabled = false;
  SilentProgress progress;
  std::atomic<bool> cancel{false};
  RunContext context(options, in.Hash(), &progress, &cancel);
  const StudyStatus status = prepared->Run(context);
  EXPECT_EQ(status.code, StudyStatus::Code::kComplete) << status.message;
  r.results = context.results();
  return r;
}

// The loop gain written out by hand, broken at the current command (the sign of negative
// feedback taken out): PID (Eq. 4.7), lead-lag, 2nd-order low-pass, [2/2] Pade delay,
// 1st-order amplifier, rigid-mass AMB plant.
struct HandLoop {
  bool filters{false};
  double tau{1.5e-4};
  cd L(double w) const {
    const cd s(0, w);
    cd l = (kKp + kKI / s + kKd * s) * kKi / (kMass * s * s - kKx);
    if (filters) {
      const double wz = 2 * M_PI * 100, wp = 2 * M_PI * 200, wn = 2 * M_PI * 800,
                   wa = 2 * M_PI * 550, z = 0.707;
      l *= (1.0 + s / wz) / (1.0 + s / wp);
      l *= wn * wn / (s * s + 2 * z * wn * s + wn * wn);
      const cd x = s * tau;
      l *= (1.0 - x / 2.0 + x * x / 12.0) / (1.0 + x / 2.0 + x * x / 12.0);
      l *= wa / (s + wa);
    }
    return l;
  }
  cd S(double w) const { return 1.0 / (1.0 + L(w)); }
};

const std::string kFilters = R"(delay = { sample_rate_Hz = 10000, pade_order = 2 }
low_pass = { corner_Hz = 800, damping_ratio = 0.707 }
lead_lag = { zero_Hz = 100, pole_Hz = 200 }
amplifier = { bandwidth_Hz = 550 }
)";

void CheckSensitivityAgainstClosedForm(const HandLoop& hand, const StudyRun& r, double tolerance,
                                       const std::string& amb = "AMB") {
  const Csv s = ReadCsv(r.dir / "sensitivity.csv");
  ASSERT_GT(s.rows.size(), 10u);
  double worst = 0, worst_f = 0;
  for (const std::string axis : {amb + "_b2", amb + "_b3"}) {
    const std::size_t cm = s.Column(std::string(axis) + "_magnitude");
    const std::size_t cp = s.Column(std::string(axis) + "_phase_deg");
    for (const auto& row : s.rows) {
      const double w = 2 * M_PI * row[0];
      const cd got = std::polar(row[cm], row[cp] * M_PI / 180);
      const cd want = hand.S(w);
      const double e = std::abs(got - want) / std::abs(want);
      if (e > worst) worst = e, worst_f = row[0];
    }
  }
  EXPECT_LT(worst, tolerance) << "worst relative error of S at " << worst_f << " Hz";
  std::cout << "[ achieved ] worst |S - S_hand| / |S_hand| = " << worst << " at " << worst_f
            << " Hz\n";
}

// max |S| of the closed form by golden-section search on a bracket found on a fine grid.
double HandPeak(const HandLoop& hand, double f_lo, double f_hi, double* f_peak) {
  double best = 0, fb = f_lo;
  const int n = 20000;
  for (int k = 0; k <= n; ++k) {
    const double f = f_lo * std::pow(f_hi / f_lo, double(k) / n);
    const double a = std::abs(hand.S(2 * M_PI * f));
    if (a > best) best = a, fb = f;
  }
  double a = fb * std::pow(f_hi / f_lo, -1.0 / n), b = fb * std::pow(f_hi / f_lo, 1.0 / n);
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 100; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (std::abs(hand.S(2 * M_PI * c)) > std::abs(hand.S(2 * M_PI * d)))
      b = d;
    else
      a = c;
  }
  *f_peak = (a + b) / 2;
  return std::abs(hand.S(2 * M_PI * *f_peak));
}

TEST(AmbFrequencyResponse, PidSensitivityIsTheClosedForm) {
  const StudyRun r = RunStudy(RotorStudy("", "range_Hz = [1, 2000]\npoints = 300"), "pid");
  CheckSensitivityAgainstClosedForm(HandLoop{}, r, 1e-5);
  // Closed-loop modes: m s^3 + k_i kd s^2 + (k_i kp - k_x) s + k_i kI = 0 (per axis).
  Eigen::Matrix3d companion = Eigen::Matrix3d::Zero();
  companion(0, 0) = -kKi * kKd / kMass;
  companion(0, 1) = -(kKi * kKp - kKx) / kMass;
  companion(0, 2) = -kKi * kKI / kMass;
  companion(1, 0) = companion(2, 1) = 1;
  const Eigen::Vector3cd roots = companion.eigenvalues();
  const Csv modes = ReadCsv(r.dir / "closed_loop_modes.csv");
  const std::size_t cf = modes.Column("natural_frequency_Hz"), cz = modes.Column("damping_ratio");
  for (int i = 0; i < 3; ++i) {
    const double fn = std::abs(roots[i]) / (2 * M_PI);
    const double zeta = -roots[i].real() / std::abs(roots[i]);
    double best = 1e300, zbest = 0;
    for (const auto& row : modes.rows) {
      if (std::abs(row[cf] - fn) < std::abs(best - fn)) best = row[cf], zbest = row[cz];
    }
    EXPECT_NEAR(best, fn, 1e-6 * fn) << "root " << roots[i];
    EXPECT_NEAR(zbest, zeta, 1e-6) << "root " << roots[i];
  }
  EXPECT_TRUE(r.results["stability"]["stable"].get<bool>());
}

TEST(AmbFrequencyResponse, FilteredLoopSensitivityAndRefinedPeak) {
  // A deliberately coarse grid (25 points over 10 Hz - 2 kHz, 25 % steps): the grid peak misses
  // the true maximum; the refined peak must not.
  const StudyRun r =
      RunStudy(RotorStudy(kFilters, "range_Hz = [10, 2000]\npoints = 25"), "filtered");
  const HandLoop hand{true, 1.5e-4};
  CheckSensitivityAgainstClosedForm(hand, r, 1e-5);
  double f_peak = 0;
  const double peak = HandPeak(hand, 10, 2000, &f_peak);
  const auto& axes = r.results["sensitivity"]["axes"];
  ASSERT_EQ(axes.size(), 2u);
  for (const auto& a : axes) {
    const double got = a["peak_magnitude"].get<double>();
    const double coarse = a["coarse_grid_peak_magnitude"].get<double>();
    const double fgot = a["peak_frequency_Hz"].get<double>();
    std::cout << "[ achieved ] peak |S| " << got << " at " << fgot << " Hz; closed form " << peak
              << " at " << f_peak << " Hz; coarse grid " << coarse << "\n";
    EXPECT_NEAR(got, peak, 1e-6 * peak);
    EXPECT_NEAR(fgot, f_peak, 2e-3 * f_peak);  // |S| is flat at its maximum: f is less sharp
    EXPECT_LT(coarse, peak * (1 - 1e-4)) << "the coarse grid should miss the peak";
    const char zone = peak <= 3 ? 'A' : peak <= 4 ? 'B' : peak <= 5 ? 'C' : 'D';
    EXPECT_EQ(a["iso_14839_zone"].get<std::string>(), std::string(1, zone));
  }
}

TEST(AmbFrequencyResponse, CurrentToSensorFrfIsPlantTimesSensitivity) {
  // u -> y with the loop closed: y = P C_amp S u (the injected command passes the amplifier).
  const StudyRun r = RunStudy(RotorStudy(kFilters, "range_Hz = [1, 2000]\npoints = 60") + R"(
[[inputs]]
name = "u_b2"
type = "current"
amb = "AMB"
axis = "b2"
[[outputs]]
name = "y_b2"
type = "sensor"
amb = "AMB"
axis = "b2"
)",
                              "frf");
  const Csv f = ReadCsv(r.dir / "frf.csv");
  const std::size_t cm = f.Column("y_b2_per_u_b2_magnitude_m_per_A");
  const std::size_t cp = f.Column("y_b2_per_u_b2_phase_deg");
  const HandLoop hand{true, 1.5e-4};
  double worst = 0;
  for (const auto& row : f.rows) {
    const double w = 2 * M_PI * row[0];
    const cd s(0, w);
    const double wa = 2 * M_PI * 550;
    const cd want = kKi / (kMass * s * s - kKx) * (wa / (s + wa)) * hand.S(w);
    const cd got = std::polar(row[cm], row[cp] * M_PI / 180);
    worst = std::max(worst, std::abs(got - want) / std::abs(want));
  }
  EXPECT_LT(worst, 1e-5);
  std::cout << "[ achieved ] worst FRF relative error " << worst << "\n";
}

TEST(AmbFrequencyResponse, ShippedAh64StudyRunsStableWithModalConvergence) {
  const std::string file =
      std::string(DESIGN_SOURCE_DIR) + "/studies/frequency_response/ah64_config1_sensitivity.toml";
  const StudyRun r = RunStudy("", "ah64", file);
  EXPECT_TRUE(r.results["stability"]["stable"].get<bool>()) << r.results.dump(2);
  for (const char* f : {"sensitivity.csv", "closed_loop_modes.csv", "frf.csv"}) {
    EXPECT_TRUE(fs::exists(r.dir / f)) << f;
  }
  EXPECT_EQ(r.results["sensitivity"]["axes"].size(), 6u);
  if (r.results.contains("modal_convergence")) {
    const auto& rows = r.results["modal_convergence"]["rows"];
    ASSERT_GE(rows.size(), 2u);
    // The largest reduction must reproduce the FE closed loop's tracked modes closely.
    const double last = rows[rows.size() - 2]["worst_relative_eigenvalue_error"].get<double>();
    EXPECT_LT(last, 0.02) << rows.dump(2);
  }
}

// A chain per AMB end to end: two separate rigid rotors, each on one AMB; AMB "plain" takes the
// shared PID chain, AMB "filtered" its own table, which adds the four filter blocks. Each AMB's
// sensitivity must be its own chain's closed form (the loops do not couple).
TEST(AmbFrequencyResponse, EachAmbsOwnChainGivesItsOwnClosedFormSensitivity) {
  std::string text = RotorStudy("", "range_Hz = [1, 2000]\npoints = 120");
  const std::string amb = "[[driveline.ambs]]\nname = \"AMB\"";
  ASSERT_NE(text.find(amb), std::string::npos);
  text.replace(text.find(amb), amb.size(), "[[driveline.ambs]]\nname = \"plain\"");
  text += R"(
[[driveline.segments]]
name = "second rotor"
start_m = 1.0
length_m = 0.05
outer_diameter_m = 0.1
material = "rigid"
elements = 1
[[driveline.constraints]]
segment = "second rotor"
x_m = 1.0
dofs = ["axial", "torsion", "rotation_y", "rotation_z"]
[[driveline.constraints]]
segment = "second rotor"
x_m = 1.05
dofs = ["axial", "torsion", "rotation_y", "rotation_z"]
[[driveline.ambs]]
name = "filtered"
segment = "second rotor"
x_m = 1.0
sensor_offset_mm = 0
rotor_mass_kg = 0
[driveline.ambs.controller]
)" + kFilters;
  const StudyRun r = RunStudy(text, "per_amb");
  CheckSensitivityAgainstClosedForm(HandLoop{}, r, 1e-5, "plain");
  CheckSensitivityAgainstClosedForm(HandLoop{true, 1.5e-4}, r, 1e-5, "filtered");
}

}  // namespace
}  // namespace design::study
