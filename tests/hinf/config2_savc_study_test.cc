// The `[savc]` part of the `config2_hinf` study end to end, on studies/hinf/fmc_config2_savc.toml
// with a coarser grid (the shipped grid is the long test below): what it writes agrees with
// itself and with the library (Eq. 5.24 row by row, the per-weight minimum and the smallest
// weight meeting the margin from the CSV, every margin confirmed inside/outside, the critical
// speeds in the grid), and bad [savc] keys are refused with file:line. The numbers themselves
// are validated in tests/parametric/config2_savc_test.cc.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "design/study/input.h"
#include "design/study/runner.h"
#include "design/study/study_kind.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;
using design::testing::ReadCsv;
using design::testing::ReadFile;
using design::testing::ScratchDir;

// The shipped file with its include made absolute and `edits` applied.
std::string ShippedText(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = ReadFile(fs::path(DESIGN_SOURCE_DIR) / "studies/hinf/fmc_config2_savc.toml");
  std::vector<std::pair<std::string, std::string>> all = {
      {"include = [\"../drivelines/fmc_config2.toml\"]",
       "include = [\"" +
           (fs::path(DESIGN_SOURCE_DIR) / "studies/drivelines/fmc_config2.toml").string() + "\"]"}};
  all.insert(all.end(), edits.begin(), edits.end());
  for (const auto& [from, to] : all) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

RunReport RunText(const std::string& text, const fs::path& out) {
  fs::create_directories(out);
  const fs::path f = out / "study.toml";
  std::ofstream(f) << text;
  RunOptions options;
  options.output_dir = (out / "out").string();
  options.plots.enabled = false;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(), f.string(), options, progress);
}

void CheckOutput(const fs::path& out, std::size_t grid_speeds) {
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "results.json"));
  const nlohmann::json& r = j.contains("results") ? j["results"] : j;
  ASSERT_TRUE(r.contains("savc")) << r.dump(1).substr(0, 2000);
  const nlohmann::json& s = r["savc"];
  EXPECT_TRUE(s["all_confirmed"].get<bool>());
  const std::size_t critical = s["transmission_zero_critical_speeds"].size();
  const auto m = ReadCsv(out / "savc_margins_vs_speed.csv");
  const auto p = ReadCsv(out / "savc_performance_vs_speed.csv");
  EXPECT_EQ(m.rows.size(), grid_speeds + critical);
  EXPECT_EQ(p.rows.size(), m.rows.size());
  const std::vector<double> weights = {0, 1e-9, 6e-8, 2.6e-7};
  ASSERT_EQ(m.columns.size(), 3 + 3 * weights.size() + 1);
  std::vector<double> min_max(weights.size(), INFINITY);
  for (const auto& row : m.rows) {
    const double stab = row[1];
    EXPECT_GT(stab, 100.0);  // the unweighted design: ~1000 degF (docs/validation/hinf.md)
    for (std::size_t w = 0; w < weights.size(); ++w) {
      const double hot = row[3 + 3 * w], cold = row[4 + 3 * w], mx = row[5 + 3 * w];
      const double expected = std::min(stab, std::min(hot, cold));  // Eq. 5.24
      EXPECT_NEAR(mx / expected, 1.0, 1e-12) << row[0] << " RPM";
      min_max[w] = std::min(min_max[w], mx);
    }
    EXPECT_EQ(row.back(), 1.0);
  }
  double smallest = INFINITY;
  for (std::size_t w = 0; w < weights.size(); ++w) {
    EXPECT_NEAR(s["per_weight"][w]["min_dT_max_degF"].get<double>() / min_max[w], 1.0, 1e-12);
    if (min_max[w] >= 100.0) smallest = std::min(smallest, weights[w]);
  }
  if (std::isfinite(smallest)) {
    EXPECT_EQ(s["smallest_listed_weight_meeting_required_margin_m2_A2"].get<double>(), smallest);
  } else {
    EXPECT_TRUE(s["smallest_listed_weight_meeting_required_margin_m2_A2"].is_null());
  }
  // Every critical speed is a row of the grid.
  for (const auto& c : s["transmission_zero_critical_speeds"]) {
    const double rpm = c["speed_rpm"];
    EXPECT_TRUE(std::any_of(m.rows.begin(), m.rows.end(), [&](const auto& row) {
      return std::abs(row[0] - rpm) < 1e-6 * rpm;
    })) << rpm;
  }
  // The performance table: the band's worst case is no better than the nominal.
  for (const auto& row : p.rows) EXPECT_GE(row[3], row[1] * (1 - 1e-12));
}

TEST(Config2SavcStudy, CoarseGridIsConfirmedAndConsistent) {
  const fs::path dir = ScratchDir("config2_savc_study");
  const RunReport report = RunText(
      ShippedText({{"count = 60", "count = 3"}, {"band_points = 21", "band_points = 5"}}), dir);
  ASSERT_EQ(report.status.code, StudyStatus::Code::kComplete) << report.status.message;
  CheckOutput(dir / "out", 3);
}

TEST(Config2SavcStudy, BadSavcKeysAreRefusedAtTheirKey) {
  const fs::path dir = ScratchDir("config2_savc_bad");
  const std::string text = ShippedText({});
  auto error_of = [&](const std::string& from, const std::string& to) {
    return design::testing::ValidationErrorOfEdit(text, from, to, dir);
  };
  const auto w = error_of("effort_weights_m2_A2 = [0,", "effort_weights_m2_A2 = [-1,");
  EXPECT_EQ(w.first, "savc.effort_weights_m2_A2") << w.second;
  EXPECT_NE(w.second.find("study.toml:"), std::string::npos) << w.second;
  const auto s = error_of("from = 100", "from = 0");
  EXPECT_EQ(s.first.rfind("savc.speeds_rpm", 0), 0u) << s.first << ": " << s.second;
  const auto b = error_of("band_points = 21", "band_points = 1");
  EXPECT_EQ(b.first, "savc.band_points") << b.second;
  const auto x = error_of("x_m = 2.0", "x_m = 20.0");
  EXPECT_EQ(x.first.rfind("savc.imbalance", 0), 0u) << x.first << ": " << x.second;
  const auto u = error_of("magnitude_g_mm = 593", "magnitude_gmm = 593");
  EXPECT_FALSE(u.first.empty()) << "an unknown key must be refused";
}

}  // namespace
}  // namespace design::study
