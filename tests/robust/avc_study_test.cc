// The avc study kind on studies/avc/smoke.toml: results.json's sigma and worst levels per
// weight (the coil drive's included) equal robust::EvaluateAvcOverBox on the same built-in model
// and box (the journalled per-point sweep, its rows read back, against the library's own parallel
// loop); the same results for 1 and 2 threads; a resumed run recomputes nothing; bad input is
// refused at its key.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "design/core/units.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_box.h"
#include "design/study/configuration_one.h"
#include "design/study/kinds.h"
#include "design/study/runner.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

std::string Smoke() { return std::string(DESIGN_SOURCE_DIR) + "/studies/avc/smoke.toml"; }

using testing::ReadFile;
using testing::ScratchDir;

RunReport RunSmoke(const fs::path& out, int threads, bool resume) {
  RunOptions o;
  o.output_dir = out.string();
  o.parallelism.num_threads = threads;
  o.plots.enabled = false;
  o.resume = resume;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(), Smoke(), o, progress);
}

// The library's own loop on the smoke study's model (the built-in Configuration I, 9 modes,
// ζ_φ = 0.002, Table 4.5 PID, n_h = 2, w_eff = 0 and 1000 µm²/A²) over `box` (9 modes unless
// `num_modes` says otherwise).
robust::AvcBoxResult SmokeModelOverBox(const robust::OperatingBox& box, int num_modes = 9) {
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = num_modes;
  spec.torsion_damping_ratio = 0.002;
  const robust::NcvAmbDriveline d(spec);
  robust::AvcBoxOptions o;
  o.harmonic.num_harmonics = 2;
  o.weights = {{1.0, 0.0}, {1.0, 1000e-12}};
  return robust::EvaluateAvcOverBox(
      d, robust::ComputeBoxKinematics(d, box),
      control::UniformFeedback(d.ambs(), control::AxisControllerOptions{}),
      robust::ReferenceExcitation(d.fe_model(), {}), o, {2});
}

// The smoke study with each `from` replaced by its `to`, run on 2 threads into `dir`/out.
RunReport RunEditedSmoke(const fs::path& dir, const std::string& name,
                         const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = ReadFile(Smoke());
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".toml");
  std::ofstream(file) << text;
  RunOptions ro;
  ro.output_dir = (dir / "out").string();
  ro.parallelism.num_threads = 2;
  ro.plots.enabled = false;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(), file.string(), ro, progress);
}

class AvcStudy : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = ScratchDir("avc_study"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(AvcStudy, SmokeEqualsTheLibraryAndIsThreadInvariantAndResumable) {
  const RunReport a = RunSmoke(dir_ / "a", 1, false);
  ASSERT_EQ(a.status.code, StudyStatus::Code::kComplete) << a.status.message;
  const nlohmann::json ja = nlohmann::json::parse(ReadFile(a.results_json));
  const nlohmann::json& r = ja["results"];

  robust::OperatingBox box;
  for (double rpm : {1500.0, 3000.0, 4815.0})
    box.speeds_rad_s.push_back(rpm * units::kRpmToRadPerS);
  box.torques_N_m = {2500.0};
  box.misalignments_rad = {4 * units::kPi / 180};
  const robust::AvcBoxResult lib = SmokeModelOverBox(box);
  ASSERT_EQ(r["weights"].size(), 2u);
  for (std::size_t w = 0; w < 2; ++w) {
    const nlohmann::json& jw = r["weights"][w];
    EXPECT_DOUBLE_EQ(jw["sigma"].get<double>(), lib.sigma[w]) << w;
    EXPECT_DOUBLE_EQ(jw["worst_rms_vibration_m"].get<double>(), lib.worst_rms_vibration_m[w]);
    EXPECT_DOUBLE_EQ(jw["worst_peak_current_A"].get<double>(), lib.worst_peak_current_A[w]);
    EXPECT_DOUBLE_EQ(jw["worst_peak_coil_voltage_V"].get<double>(),
                     lib.worst_peak_coil_voltage_V[w]);
    EXPECT_DOUBLE_EQ(jw["worst_peak_slew_rate_A_per_s"].get<double>(),
                     lib.worst_peak_slew_rate_A_s[w]);
    EXPECT_DOUBLE_EQ(jw["worst_peak_coil_power_W"].get<double>(), lib.worst_peak_coil_power_W[w]);
    EXPECT_DOUBLE_EQ(jw["worst_amplifier_limit_ratio"].get<double>(),
                     lib.worst_amplifier_limit_ratio[w]);
    EXPECT_DOUBLE_EQ(jw["worst_peak_motional_voltage_V"].get<double>(),
                     lib.worst_peak_motional_voltage_V[w]);
  }
  EXPECT_DOUBLE_EQ(r["pid_alone"]["worst_rms_vibration_m"].get<double>(),
                   lib.pid_worst_rms_vibration_m);
  // The coil levels of PID alone: the library's, and (every AMB with the default 150 V, 4 A/ms,
  // 500 W) the ratio is the largest worst level over its limit — max over points commutes with
  // max over the three.
  const nlohmann::json& pid = r["pid_alone"];
  EXPECT_DOUBLE_EQ(pid["worst_peak_coil_voltage_V"].get<double>(),
                   lib.pid_worst_peak_coil_voltage_V);
  EXPECT_DOUBLE_EQ(pid["worst_peak_slew_rate_A_per_s"].get<double>(),
                   lib.pid_worst_peak_slew_rate_A_s);
  EXPECT_DOUBLE_EQ(pid["worst_peak_coil_power_W"].get<double>(), lib.pid_worst_peak_coil_power_W);
  EXPECT_DOUBLE_EQ(pid["worst_amplifier_limit_ratio"].get<double>(),
                   lib.pid_worst_amplifier_limit_ratio);
  EXPECT_DOUBLE_EQ(pid["worst_peak_motional_voltage_V"].get<double>(),
                   lib.pid_worst_peak_motional_voltage_V);
  for (const nlohmann::json* q : {&pid, &r["weights"][0], &r["weights"][1]}) {
    auto value = [&](const char* k) { return (*q)[k].get<double>(); };
    const double expected = std::max({value("worst_peak_coil_voltage_V") / 150.0,
                                      value("worst_peak_slew_rate_A_per_s") / 4000.0,
                                      value("worst_peak_coil_power_W") / 500.0});
    EXPECT_NEAR(value("worst_amplifier_limit_ratio"), expected, 1e-12 * expected);
    EXPECT_GT(value("worst_peak_coil_voltage_V"), 0.0);
    EXPECT_GT(value("worst_peak_motional_voltage_V"), 0.0);
  }
  std::cout << "[ achieved ] smoke: worst coil voltage " << lib.pid_worst_peak_coil_voltage_V
            << " V (PID alone), " << lib.worst_peak_coil_voltage_V[1]
            << " V (1000 um^2/A^2); limit ratio " << lib.pid_worst_amplifier_limit_ratio << ", "
            << lib.worst_amplifier_limit_ratio[1] << "\n";
  std::cout << "[ achieved ] sigma(w_eff = 0) = " << lib.sigma[0]
            << ", sigma(1000 um^2/A^2) = " << lib.sigma[1] << "\n";
  EXPECT_TRUE(ja["warnings"].is_array());

  const RunReport b = RunSmoke(dir_ / "b", 2, false);
  EXPECT_EQ(nlohmann::json::parse(ReadFile(b.results_json))["results"]["weights"], r["weights"]);
  const RunReport c = RunSmoke(dir_ / "a", 2, true);
  ASSERT_EQ(c.status.code, StudyStatus::Code::kComplete) << c.status.message;
  EXPECT_EQ(nlohmann::json::parse(ReadFile(c.results_json))["results"]["weights"], r["weights"]);
  EXPECT_TRUE(fs::exists(dir_ / "a" / "avc_points.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "a" / "avc_weights.csv"));
  // The PID-alone peaks beside the MHAVC ones (Figs. 4.7-4.8 draw both).
  const testing::Csv weights = testing::ReadCsv(dir_ / "a" / "avc_weights.csv");
  ASSERT_EQ(weights.rows.size(), 2u);
  EXPECT_EQ(weights.rows[0][weights.Column("pid_worst_peak_vibration_m")],
            lib.pid_worst_peak_vibration_m);
  EXPECT_EQ(weights.rows[1][weights.Column("pid_worst_peak_current_A")],
            lib.pid_worst_peak_current_A);
  EXPECT_EQ(weights.rows[1][weights.Column("worst_peak_coil_power_W")],
            lib.worst_peak_coil_power_W[1]);
  EXPECT_EQ(weights.rows[0][weights.Column("pid_worst_amplifier_limit_ratio")],
            lib.pid_worst_amplifier_limit_ratio);
  EXPECT_TRUE(fs::exists(dir_ / "a" / "rho_T2500_deg4.csv"));
  // The per-speed levels table holds the PID-alone levels of the points table, per speed.
  const std::string levels = ReadFile(dir_ / "a" / "levels_T2500_deg4.csv");
  EXPECT_NE(levels.find("pid_rms_vibration_m"), std::string::npos);
  EXPECT_NE(levels.find("rms_current_A_w1"), std::string::npos);
  std::size_t lines = 0;
  for (char ch : levels) lines += ch == '\n';
  EXPECT_GE(lines, 4u);  // header + 3 speeds (+ comment)
}

// Fig. 4.5's convergence regions: on a box of two misalignments and two torques, regions.csv
// holds at each (θ, Ω0) the worst ρ(Λ) over the torques of the library's own per-point results
// (robust::EvaluateAvcOverBox, not the study's journalled rows) and the region that implies.
TEST_F(AvcStudy, ConvergenceRegionsAreTheWorstOverTorqueOfTheLibrarysPoints) {
  const RunReport run =
      RunEditedSmoke(dir_, "regions",
                     {{"load_torque_Nm = [2500]", "load_torque_Nm = [0, 2500]"},
                      {"misalignment_deg = [4]", "misalignment_deg = [0, 4]"},
                      {"speed_rpm = [1500, 3000, 4815]", "speed_rpm = [1500, 4025, 4815]"}});
  ASSERT_EQ(run.status.code, StudyStatus::Code::kComplete) << run.status.message;

  robust::OperatingBox box;
  for (double rpm : {1500.0, 4025.0, 4815.0})
    box.speeds_rad_s.push_back(rpm * units::kRpmToRadPerS);
  box.torques_N_m = {0.0, 2500.0};
  box.misalignments_rad = {0.0, 4 * units::kPi / 180};
  const robust::AvcBoxResult lib = SmokeModelOverBox(box);
  const testing::Csv regions = testing::ReadCsv(dir_ / "out" / "regions.csv");
  ASSERT_EQ(regions.rows.size(), 2u * 3u);  // misalignment-major, then speed
  int diverging = 0;
  for (std::size_t im = 0; im < 2; ++im) {
    for (std::size_t is = 0; is < 3; ++is) {
      const std::vector<double>& row = regions.rows[im * 3 + is];
      EXPECT_EQ(row[regions.Column("misalignment_rad")], box.misalignments_rad[im]);
      EXPECT_EQ(row[regions.Column("speed_rad_s")], box.speeds_rad_s[is]);
      for (std::size_t w = 0; w < 2; ++w) {
        double worst = 0.0;
        bool steady = true;
        for (std::size_t it = 0; it < 2; ++it) {
          const robust::AvcPoint& p = lib.points[(im * 2 + it) * 3 + is];  // box order
          steady = steady && p.steady;
          if (p.steady) worst = std::max(worst, p.spectral_radius[w]);
        }
        const std::string ws = std::to_string(w);
        if (steady) {
          EXPECT_EQ(row[regions.Column("worst_rho_w" + ws)], worst) << im << is << w;
        }
        const double region = !steady ? 0.5 : worst < 1.0 ? 1.0 : 0.0;
        EXPECT_EQ(row[regions.Column("region_w" + ws)], region) << im << is << w;
        diverging += region == 0.0;
      }
    }
  }
  std::cout << "[ achieved ] " << diverging << " of 12 (cell, weight) pairs diverge\n";
}

// Figs. 4.11-4.14: on a one-speed box of two misalignments, the harmonic amplitudes at AMB1
// (the larger of its two axes) and the peaks vs misalignment equal the library's own per-point
// results (robust::EvaluateAvcOverBox), PID alone always, a weight's values only where its
// MHAVC converges (NaN where ρ ≥ 1: with 20 modes w_eff = 0 diverges at 4000 RPM, 4°,
// 2500 N·m, ρ = 1.007, and converges aligned, ρ = 0.856).
TEST_F(AvcStudy, HarmonicsAtAnAmbAndPeaksVsMisalignmentAreTheLibrarysPoints) {
  const RunReport run =
      RunEditedSmoke(dir_, "harmonics",
                     {{"misalignment_deg = [4]", "misalignment_deg = [0, 4]"},
                      {"speed_rpm = [1500, 3000, 4815]", "speed_rpm = [4000]"},
                      {"modes = 9", "modes = 20"},
                      {"num_harmonics = 2", "num_harmonics = 2\nharmonics_at_amb = \"AMB1\""}});
  ASSERT_EQ(run.status.code, StudyStatus::Code::kComplete) << run.status.message;

  robust::OperatingBox box;
  box.speeds_rad_s = {4000 * units::kRpmToRadPerS};
  box.torques_N_m = {2500.0};
  box.misalignments_rad = {0.0, 4 * units::kPi / 180};
  const robust::AvcBoxResult lib = SmokeModelOverBox(box, 20);
  ASSERT_EQ(lib.points.size(), 2u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto amb1 = [](const robust::SteadyStateLevels& l, int k) {
    return std::max(l.harmonic_amplitude(0, k), l.harmonic_amplitude(1, k));
  };
  auto expect_same = [](double got, double want, const std::string& what) {
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(got)) << what;
    } else {
      EXPECT_EQ(got, want) << what;
    }
  };
  int masked = 0;
  for (std::size_t im = 0; im < 2; ++im) {
    const robust::AvcPoint& p = lib.points[im];
    ASSERT_TRUE(p.steady);
    const testing::Csv h = testing::ReadCsv(
        dir_ / "out" / (im == 0 ? "harmonics_T2500_deg0.csv" : "harmonics_T2500_deg4.csv"));
    ASSERT_EQ(h.rows.size(), 1u);
    for (int k = 1; k <= 2; ++k) {
      const std::string hk = "_h" + std::to_string(k) + "_";
      expect_same(h.rows[0][h.Column("pid" + hk + "vibration_m")], amb1(p.pid_vibration, k), "pid");
      expect_same(h.rows[0][h.Column("pid" + hk + "current_A")], amb1(p.pid_current, k), "pid i");
      for (std::size_t w = 0; w < 2; ++w) {
        const bool converges = p.spectral_radius[w] < 1.0;
        masked += !converges;
        const std::string who = "w" + std::to_string(w) + hk;
        expect_same(h.rows[0][h.Column(who + "vibration_m")],
                    converges ? amb1(p.vibration[w], k) : nan, who);
        expect_same(h.rows[0][h.Column(who + "current_A")], converges ? amb1(p.current[w], k) : nan,
                    who + " i");
      }
    }
  }
  const testing::Csv peaks = testing::ReadCsv(dir_ / "out" / "peaks_vs_misalignment.csv");
  ASSERT_EQ(peaks.rows.size(), 2u);
  for (std::size_t im = 0; im < 2; ++im) {
    const robust::AvcPoint& p = lib.points[im];
    const std::vector<double>& row = peaks.rows[im];
    EXPECT_EQ(row[peaks.Column("misalignment_rad")], box.misalignments_rad[im]);
    EXPECT_EQ(row[peaks.Column("pid_T0_peak_vibration_m")], p.pid_vibration.overall_peak);
    EXPECT_EQ(row[peaks.Column("pid_T0_peak_current_A")], p.pid_current.overall_peak);
    for (std::size_t w = 0; w < 2; ++w) {
      const bool converges = p.spectral_radius[w] < 1.0;
      const std::string who = "w" + std::to_string(w) + "_T0_peak_";
      expect_same(row[peaks.Column(who + "vibration_m")],
                  converges ? p.vibration[w].overall_peak : nan, who);
      expect_same(row[peaks.Column(who + "current_A")], converges ? p.current[w].overall_peak : nan,
                  who + "i");
    }
  }
  EXPECT_EQ(masked / 2, 1);  // w_eff = 0 at 4°: the masking is exercised
  std::cout << "[ achieved ] " << masked / 2 << " of 4 (point, weight) pairs diverge (masked)\n";
  // One speed: no per-case plots against speed.
  EXPECT_FALSE(fs::exists(dir_ / "out" / "rho_T2500_deg4.csv"));
}

TEST_F(AvcStudy, BadInputIsRefusedAtItsKey) {
  const std::string text = ReadFile(Smoke());
  auto error_of = [&](const std::string& from, const std::string& to) {
    return design::testing::ValidationErrorOfEdit(text, from, to, dir_);
  };
  const auto zero = error_of("[1500, 3000, 4815]", "[0, 3000]");
  EXPECT_EQ(zero.first, "box.speed_rpm") << zero.second;
  const auto both = error_of("effort_weight_um2_A2 = [0, 1000]",
                             "effort_weight_um2_A2 = [0]\neffort_weight_m2_A2 = [0]");
  EXPECT_EQ(both.first, "avc.effort_weight_um2_A2") << both.second;
  const auto negative = error_of("[0, 1000]", "[-1]");
  EXPECT_NE(negative.second.find("effort_weight_um2_A2"), std::string::npos) << negative.second;
  const auto harmonics = error_of("num_harmonics = 2", "num_harmonics = 0");
  EXPECT_EQ(harmonics.first, "avc.num_harmonics") << harmonics.second;
  const auto amb = error_of("num_harmonics = 2", "num_harmonics = 2\nharmonics_at_amb = \"AMB9\"");
  EXPECT_EQ(amb.first, "avc.harmonics_at_amb") << amb.second;
  EXPECT_NE(amb.second.find("AMB1, AMB2, AMB3"), std::string::npos) << amb.second;
}

}  // namespace
}  // namespace design::study
