// Sharded runs of shipped multi-sweep studies: each `--shard i/N` does its slice of every sweep
// in one go (a sweep a later one reads is computed whole in every shard), and `design merge`
// then finishes the study with files identical to an unsharded run's.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "design/study/runner.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

std::set<std::string> Names(const fs::path& dir, const std::string& extension) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == extension) names.insert(e.path().filename().string());
  }
  return names;
}

class ShardedStudy : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("design_sharded_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  RunOptions Options(const std::string& out, int shard = 0, int shards = 1) const {
    RunOptions o;
    o.output_dir = (dir_ / out).string();
    o.parallelism.num_threads = 2;
    o.shard_index = shard;
    o.shard_count = shards;
    o.plots.enabled = false;
    return o;
  }
  fs::path dir_;
};

TEST_P(ShardedStudy, EveryShardFinishesEverySweepAndMergeEqualsTheWhole) {
  const std::string study = std::string(DESIGN_SOURCE_DIR) + "/studies/" + GetParam();
  const StudyRegistry registry = BuiltinStudies();
  SilentProgress quiet;
  const RunReport whole = RunStudyFile(registry, study, Options("whole"), quiet);
  ASSERT_EQ(whole.status.code, StudyStatus::Code::kComplete) << whole.status.message;
  const std::set<std::string> journals = Names(dir_ / "whole", ".jsonl");
  ASSERT_GE(journals.size(), 2u) << "not a multi-sweep study";

  constexpr int kShards = 2;
  std::vector<std::string> shard_dirs;
  for (int s = 0; s < kShards; ++s) {
    const std::string name = "shard" + std::to_string(s);
    const RunReport r = RunStudyFile(registry, study, Options(name, s, kShards), quiet);
    EXPECT_EQ(r.status.code, StudyStatus::Code::kPartial);
    EXPECT_NE(r.status.message.find("its slice of every sweep"), std::string::npos)
        << r.status.message;
    // It used to stop after its slice of the first sweep.
    EXPECT_EQ(Names(dir_ / name, ".jsonl"), journals) << name;
    shard_dirs.push_back((dir_ / name).string());
  }
  const RunReport merged = MergeShards(registry, study, shard_dirs, Options("merged"), quiet);
  ASSERT_EQ(merged.status.code, StudyStatus::Code::kComplete) << merged.status.message;
  const std::set<std::string> csvs = Names(dir_ / "whole", ".csv");
  EXPECT_EQ(Names(dir_ / "merged", ".csv"), csvs);
  for (const std::string& csv : csvs) {
    EXPECT_EQ(ReadFile(dir_ / "merged" / csv), ReadFile(dir_ / "whole" / csv)) << csv;
  }
  // The same shard twice (points overlap, NaN ones included) merges to the same result.
  shard_dirs.push_back(shard_dirs.front());
  const RunReport again = MergeShards(registry, study, shard_dirs, Options("again"), quiet);
  ASSERT_EQ(again.status.code, StudyStatus::Code::kComplete) << again.status.message;
  for (const std::string& csv : csvs) {
    EXPECT_EQ(ReadFile(dir_ / "again" / csv), ReadFile(dir_ / "whole" / csv)) << csv;
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedSmokeStudies, ShardedStudy,
                         ::testing::Values("ncv/smoke.toml", "robust/smoke.toml"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           return std::string(param.param).substr(0, param.param[0] == 'n' ? 3 : 6);
                         });

}  // namespace
}  // namespace design::study
