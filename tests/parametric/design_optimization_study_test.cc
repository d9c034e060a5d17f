// The design_optimization study kind end to end on studies/design/smoke.toml: what results.json
// says, the same answer on 1 and 2 threads, a resumed run replays every evaluation instead of
// recomputing, and an existing history is not overwritten without --resume.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "design/core/error.h"
#include "design/study/kinds.h"
#include "design/study/runner.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

std::string Smoke() { return std::string(DESIGN_SOURCE_DIR) + "/studies/design/smoke.toml"; }

RunReport RunSmoke(const fs::path& out, int threads, bool resume) {
  RunOptions o;
  o.output_dir = out.string();
  o.parallelism.num_threads = threads;
  o.plots.enabled = false;
  o.resume = resume;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(), Smoke(), o, progress);
}

nlohmann::json Results(const RunReport& r) {
  std::ifstream in(r.results_json);
  return nlohmann::json::parse(in)["results"];
}

class DesignOptimizationStudy : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("design_opt_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(DesignOptimizationStudy, SmokeFindsAFeasibleOptimumAndReportsBothDesigns) {
  const RunReport r = RunSmoke(dir_ / "a", 1, false);
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  const nlohmann::json j = Results(r);
  EXPECT_TRUE(j["feasible"].get<bool>());
  // Lighter than the 0.1143 m baseline, with the frequency bound active.
  EXPECT_LT(j["optimum"]["shaft_mass_kg"]["value"].get<double>(),
            j["baseline"]["shaft_mass_kg"]["value"].get<double>());
  EXPECT_NEAR(j["optimum"]["first_bending_frequency_Hz"]["value"].get<double>(), 80.0, 0.01);
  EXPECT_EQ(j["variables"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["variables"][0]["baseline"].get<double>(), 0.1143);
  EXPECT_EQ(j["starts"].size(), 2u);
  for (const char* f : {"history.csv", "evaluators.csv", "design_map.csv"}) {
    EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
  }
}

TEST_F(DesignOptimizationStudy, SameOptimumOnOneAndTwoThreads) {
  const nlohmann::json one = Results(RunSmoke(dir_ / "one", 1, false));
  const nlohmann::json two = Results(RunSmoke(dir_ / "two", 2, false));
  for (std::size_t k = 0; k < one["variables"].size(); ++k) {
    EXPECT_EQ(one["variables"][k]["optimum"].get<double>(),
              two["variables"][k]["optimum"].get<double>());
  }
  EXPECT_EQ(one["optimum"], two["optimum"]);
  EXPECT_EQ(one["evaluations"], two["evaluations"]);
}

TEST_F(DesignOptimizationStudy, ResumeReplaysTheHistoryAndARunWithoutResumeKeepsIt) {
  const nlohmann::json first = Results(RunSmoke(dir_ / "r", 1, false));
  // Without --resume the history is not overwritten.
  EXPECT_THROW(RunSmoke(dir_ / "r", 1, false), InputError);
  fs::remove(dir_ / "r" / "results.json");
  const nlohmann::json again = Results(RunSmoke(dir_ / "r", 1, true));
  EXPECT_EQ(again["evaluations"].get<std::size_t>(), 0u);  // nothing recomputed
  EXPECT_EQ(again["replayed"].get<std::size_t>(), first["evaluations"].get<std::size_t>());
  EXPECT_EQ(again["optimum"], first["optimum"]);
}

}  // namespace
}  // namespace design::study
