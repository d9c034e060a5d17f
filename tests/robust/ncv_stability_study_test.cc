// The `ncv_stability` study kind end to end on the shipped coarse study file: it validates,
// runs, writes the tables the figures are drawn from, reproduces the whirl onsets of Eq. 3.27,
// finds the first torsion-bending zone only when misaligned, and gives identical tables on one
// and two threads.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "design/study/runner.h"
#include "design/study/study_kind.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream is(p);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

RunReport RunSmoke(const fs::path& out, int threads) {
  RunOptions options;
  options.output_dir = out.string();
  options.parallelism.num_threads = threads;
  options.plots.enabled = false;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(), std::string(DESIGN_SOURCE_DIR) + "/studies/ncv/smoke.toml",
                      options, progress);
}

TEST(Chapter3Study, SmokeStudyRunsAndReproducesTheOnsetsAndTheFirstTorsionBendingZone) {
  const fs::path dir = fs::temp_directory_path() / ("ncv_study_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const RunReport one = RunSmoke(dir / "one", 1);
  ASSERT_EQ(one.status.code, StudyStatus::Code::kComplete) << one.status.message;
  const RunReport two = RunSmoke(dir / "two", 2);
  ASSERT_EQ(two.status.code, StudyStatus::Code::kComplete) << two.status.message;
  for (const char* f :
       {"whirl_speed.csv", "smoke.csv", "smoke_cd0_tau0.csv", "smoke_tau0_threshold.csv"}) {
    ASSERT_TRUE(fs::exists(dir / "one" / f)) << f;
    EXPECT_EQ(Read(dir / "one" / f), Read(dir / "two" / f))
        << f << " differs between thread counts";
  }
  const nlohmann::json r = nlohmann::json::parse(Read(one.results_json))["results"];
  // Eq. 3.27 / Fig. 3.3 captions: f_w = 1 without damper, 1.75 at c_d = 0.003.
  EXPECT_NEAR(r["whirl"]["cd_0"]["whirl_speed_mode1"].get<double>(), 1.0, 1e-3);
  EXPECT_NEAR(r["whirl"]["cd_0.003"]["whirl_speed_mode1"].get<double>(), 1.75, 1e-3);
  // Map lines at 0°, 4°, 8°: aligned, the only instability is the whirl above f_w ≈ 1;
  // misaligned, a zone straddles (f_phi + f1)/2 = 0.5625.
  const auto& lines = r["maps"]["smoke"]["slices"][0]["lines"];
  ASSERT_EQ(lines.size(), 3u);
  for (const auto& zone : lines[0]["unstable_intervals"]) {
    EXPECT_GT(zone["first_unstable"].get<double>(), 1.0);
  }
  for (int i = 1; i <= 2; ++i) {
    bool straddles = false;
    for (const auto& zone : lines[i]["unstable_intervals"]) {
      straddles |=
          zone["lower_edge"].get<double>() < 0.5625 && zone["upper_edge"].get<double>() > 0.5625;
    }
    EXPECT_TRUE(straddles) << lines[i].dump();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace design::study
