// The `amb_ncv_robust` study kind end to end on studies/robust/smoke.toml: it runs, writes the
// Table 4.6 summary and the design-point table, gives identical tables on one and two threads,
// reports the levitation limit the library computes, and a design below it is not robust.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "design/control/levitation.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

using testing::ReadFile;
using testing::RunShippedStudy;
using testing::ScratchDir;

RunReport RunSmoke(const fs::path& out, int threads) {
  return RunShippedStudy("studies/robust/smoke.toml", out, threads);
}

TEST(AmbNcvRobustStudy, SmokeStudyRunsIsThreadInvariantAndFindsTheLevitationLimit) {
  const fs::path dir = ScratchDir("amb_ncv_test");
  const RunReport one = RunSmoke(dir / "one", 1);
  ASSERT_EQ(one.status.code, StudyStatus::Code::kComplete) << one.status.message;
  const RunReport two = RunSmoke(dir / "two", 2);
  ASSERT_EQ(two.status.code, StudyStatus::Code::kComplete) << two.status.message;
  for (const char* f : {"design_point.csv", "table_4_6.csv", "gain_map.csv", "variants.csv",
                        "robust_region.csv", "robust_region_outline.csv"}) {
    ASSERT_TRUE(fs::exists(dir / "one" / f)) << f;
    EXPECT_EQ(ReadFile(dir / "one" / f), ReadFile(dir / "two" / f))
        << f << " differs between threads";
  }
  const nlohmann::json r = nlohmann::json::parse(ReadFile(one.results_json))["results"];
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;  // the smoke file's model (the temperature law does not change K at 0)
  const robust::NcvAmbDriveline d(spec);
  const control::LevitationLimit lev =
      control::FindLevitationLimit(d.NominalPlant(0.0).stiffness, d.ambs());
  EXPECT_NEAR(r["levitation_limit_kp_A_m"].get<double>(), lev.kp_A_m, 1e-9 * lev.kp_A_m);
  EXPECT_EQ(r["design_point"]["points"].get<int>(), 24);
  // kp = 1000 A/m is below the levitation limit: not robust, stopped at its first point.
  ASSERT_LT(1000, lev.kp_A_m);
  const std::string map = ReadFile(dir / "one" / "gain_map.csv");
  EXPECT_NE(map.find("1000,175,nan,nan,0,1"), std::string::npos) << map;
  // The traced robust intervals agree with the map's verdict at every map design (two methods:
  // verdict-only evaluation of the grid designs, probes + bisection of the tracer).
  const auto& region = r["robust_region"];
  ASSERT_EQ(region.size(), 3u);
  std::istringstream csv(map);
  std::string line;
  int checked = 0, robust_designs = 0;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'k') continue;
    double kp, kd, s_index, margin, robust_flag, points;
    char c;
    std::istringstream row(line);
    row >> kp >> c >> kd >> c;
    std::string rest;
    std::getline(row, rest);
    // S and margin may be "nan": take the last two numbers.
    const std::size_t p2 = rest.rfind(','), p1 = rest.rfind(',', p2 - 1);
    robust_flag = std::stod(rest.substr(p1 + 1, p2 - p1 - 1));
    (void)s_index;
    (void)margin;
    (void)points;
    bool inside = false;
    for (const auto& rr : region) {
      if (rr["kp_A_m"].get<double>() != kp) continue;
      for (const auto& iv : rr["kd_intervals_A_s_m"]) {
        if (kd >= iv[0].get<double>() && kd <= iv[1].get<double>()) inside = true;
      }
    }
    EXPECT_EQ(inside, robust_flag == 1.0) << line;
    robust_designs += robust_flag == 1.0;
    ++checked;
  }
  EXPECT_EQ(checked, 9);
  EXPECT_GT(robust_designs, 0);
  EXPECT_LT(robust_designs, 9);
  // The plotted outline is closed and runs through the first interval's ends of every row
  // that has one: lower ends up the rows, upper ends back down.
  {
    std::vector<std::pair<double, double>> expected;  // (kd, kp)
    for (const auto& rr : region) {
      if (!rr["kd_intervals_A_s_m"].empty())
        expected.emplace_back(rr["kd_intervals_A_s_m"][0][0].get<double>(),
                              rr["kp_A_m"].get<double>());
    }
    for (auto it = region.rbegin(); it != region.rend(); ++it) {
      if (!(*it)["kd_intervals_A_s_m"].empty())
        expected.emplace_back((*it)["kd_intervals_A_s_m"][0][1].get<double>(),
                              (*it)["kp_A_m"].get<double>());
    }
    ASSERT_FALSE(expected.empty());
    expected.push_back(expected.front());
    const testing::Csv outline = testing::ReadCsv(dir / "one" / "robust_region_outline.csv");
    std::vector<std::pair<double, double>> got;
    for (const std::vector<double>& v : outline.rows) got.emplace_back(v[0], v[1]);
    EXPECT_EQ(got, expected);
  }
  // The first torsion mode on the load inertia (closed form in ncv_amb_driveline_test).
  bool torsion = false;
  for (const auto& m : r["table_4_6"]) {
    if (m["kind"] == "torsion" && std::abs(m["frequency_Hz"].get<double>() - 3.8977) < 2e-3) {
      torsion = true;
    }
  }
  EXPECT_TRUE(torsion);
  // Variants: the 7-mode model's levitation limit is the library's for 7 modes, and the
  // collocated variant keeps the 9 modes of the file.
  ASSERT_EQ(r["variants"].size(), 2u);
  spec.num_modes = 7;
  const robust::NcvAmbDriveline d7(spec);
  const double lev7 =
      control::FindLevitationLimit(d7.NominalPlant(0.0).stiffness, d7.ambs()).kp_A_m;
  EXPECT_NEAR(r["variants"][0]["levitation_limit_kp_A_m"].get<double>(), lev7, 1e-9 * lev7);
  EXPECT_EQ(r["variants"][1]["modes"].get<int>(), 9);
  EXPECT_EQ(r["variants"][1]["sensor_offset_mm"].get<double>(), 0.0);
  fs::remove_all(dir);
}

// Eight modes cut through Configuration I's repeated 1086.8 rad/s pair (the two bending planes):
// refused when the file is read, at the key, with the whole counts either side.
TEST(AmbNcvRobustStudy, ModesThroughARepeatedFrequencyAreRefusedAtTheKey) {
  const fs::path dir = ScratchDir("amb_ncv_modes");
  std::string text = ReadFile(fs::path(DESIGN_SOURCE_DIR) / "studies/robust/smoke.toml");
  const std::size_t at = text.find("modes = 9\n");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 9, "modes = 8");
  fs::create_directories(dir);
  const fs::path file = dir / "study.toml";
  std::ofstream(file) << text;
  try {
    ValidateStudyFile(BuiltinStudies(), file.string());
    ADD_FAILURE() << "8 modes must be refused";
  } catch (const StudyFileError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.key_path(), "driveline.modes") << m;
    EXPECT_NE(m.find("study.toml:"), std::string::npos) << m;
    EXPECT_NE(m.find("Use 7 or 9 modes"), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

// The driveline described in study files (structure and AMBs from the shipped
// ah64_config1.toml, the U-joint chain of ah64_config1_ncv.toml) is the library's built-in
// Configuration I: same levitation limit, Table 4.6 rows and Floquet exponents over the box.
TEST(AmbNcvRobustStudy, DrivelineFromFilesReproducesTheBuiltInConfigurationOne) {
  const fs::path dir = ScratchDir("amb_ncv_file");
  const RunReport rep = RunShippedStudy("studies/robust/config1_from_file.toml", dir, 2);
  ASSERT_EQ(rep.status.code, StudyStatus::Code::kComplete) << rep.status.message;
  const nlohmann::json r = nlohmann::json::parse(ReadFile(rep.results_json))["results"];

  const robust::NcvAmbDriveline d(study::ConfigurationOneSpec());
  const double lev = control::FindLevitationLimit(d.NominalPlant(0.0).stiffness, d.ambs()).kp_A_m;
  EXPECT_NEAR(r["levitation_limit_kp_A_m"].get<double>(), lev, 1e-8 * lev);
  const std::vector<robust::NominalMode> modes = robust::NominalModalSummary(
      d, control::UniformFeedback(d.ambs(), control::AxisControllerOptions{}));
  ASSERT_EQ(r["table_4_6"].size(), modes.size());
  for (std::size_t i = 0; i < modes.size(); ++i) {
    EXPECT_EQ(r["table_4_6"][i]["kind"].get<std::string>(), modes[i].kind);
    EXPECT_NEAR(r["table_4_6"][i]["frequency_Hz"].get<double>(), modes[i].frequency_hz,
                1e-8 * modes[i].frequency_hz);
  }
  // Exponents per box point against the library on the same box.
  robust::OperatingBox box;
  box.speeds_rad_s = {0.0, 2500 * 2 * M_PI / 60, 4815 * 2 * M_PI / 60};
  box.torques_N_m = {0.0, 2500.0};
  box.misalignments_rad = {0.0, 4 * M_PI / 180};
  const robust::OperatingBoxKinematics kin = robust::ComputeBoxKinematics(d, box);
  floquet::FloquetOptions fo;
  fo.multiplier_tolerance = 1e-6;
  const robust::RobustStabilityResult lib = robust::EvaluateRobustStabilityParallel(
      d, kin, control::UniformFeedback(d.ambs(), control::AxisControllerOptions{}), fo, {2});
  EXPECT_NEAR(r["design_point"]["worst_exponent_per_s"].get<double>(), lib.worst_exponent_per_s,
              1e-6 * std::abs(lib.worst_exponent_per_s));
  EXPECT_EQ(r["design_point"]["unstable_points"].get<int>(), static_cast<int>(lib.unstable_count));
  fs::remove_all(dir);
}

// A kp below the levitation limit is warned about (S = 0 alone does not say why); the Table 4.5
// kp is not.
TEST(AmbNcvRobustStudy, AKpBelowTheLevitationLimitIsWarnedAbout) {
  const fs::path dir = ScratchDir("amb_ncv_levitation");
  fs::create_directories(dir);
  auto warned = [&](double kp) {
    const fs::path file = dir / ("kp" + std::to_string(static_cast<int>(kp)) + ".toml");
    std::ofstream(file) << "kind = \"amb_ncv_robust\"\n[driveline]\nmodes = 9\n"
                        << "[controller]\nkp_A_m = " << kp << "\nkd_A_s_m = 175\nki_A_m_s = 1000\n"
                        << "[box]\nspeed_rpm = [2500]\nload_torque_Nm = [0]\n"
                        << "misalignment_deg = [0]\nrefine_speeds = false\n";
    study::RunOptions o;
    o.output_dir = (dir / ("out" + std::to_string(static_cast<int>(kp)))).string();
    o.plots.enabled = false;
    study::SilentProgress progress;
    const RunReport r = study::RunStudyFile(BuiltinStudies(), file.string(), o, progress);
    EXPECT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
    const nlohmann::json all = nlohmann::json::parse(ReadFile(r.results_json));
    for (const nlohmann::json& w : all["warnings"]) {
      if (w["code"] == "below_levitation_limit") return true;
    }
    return false;
  };
  EXPECT_TRUE(warned(1000));    // the 9-mode levitation limit is 1843 A/m (20 modes: 4587)
  EXPECT_FALSE(warned(15000));  // Table 4.5
  fs::remove_all(dir);
}

}  // namespace
}  // namespace design::study
