// The `ncv_stability` study kind end to end on the shipped coarse study file: it validates,
// runs, writes the tables the figures are drawn from, reproduces the whirl onsets of Eq. 3.27,
// finds the first torsion-bending zone only when misaligned, and gives identical tables on one
// and two threads.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

using testing::ReadFile;
using testing::RunShippedStudy;
using testing::ScratchDir;

RunReport RunSmoke(const fs::path& out, int threads) {
  return RunShippedStudy("studies/ncv/smoke.toml", out, threads);
}

TEST(Chapter3Study, SmokeStudyRunsAndReproducesTheOnsetsAndTheFirstTorsionBendingZone) {
  const fs::path dir = ScratchDir("ncv_study_test");
  const RunReport one = RunSmoke(dir / "one", 1);
  ASSERT_EQ(one.status.code, StudyStatus::Code::kComplete) << one.status.message;
  const RunReport two = RunSmoke(dir / "two", 2);
  ASSERT_EQ(two.status.code, StudyStatus::Code::kComplete) << two.status.message;
  for (const char* f :
       {"whirl_speed.csv", "smoke.csv", "smoke_cd0_tau0.csv", "smoke_tau0_threshold.csv"}) {
    ASSERT_TRUE(fs::exists(dir / "one" / f)) << f;
    EXPECT_EQ(ReadFile(dir / "one" / f), ReadFile(dir / "two" / f))
        << f << " differs between thread counts";
  }
  const nlohmann::json r = nlohmann::json::parse(ReadFile(one.results_json))["results"];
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
