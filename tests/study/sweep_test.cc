// The sweep engine and the study runner: identical results for any thread count, resume after
// an interrupt or a kill -9 gives the same files as an uninterrupted run, shards + merge equal
// the whole, and journals of another study are refused.

#include "design/study/sweep.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "design/core/version.h"
#include "design/study/runner.h"
#include "files_and_commands.h"
#include "study/toy_study.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;
using testing::ToyHooks;
using testing::ToyRegistry;

using design::testing::ReadFile;

class SweepRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = design::testing::FreshDirForThisTest("design_sweep_test");
    study_ = (dir_ / "toy.toml").string();
    std::ofstream(study_) << testing::kToyStudyText;
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunReport Run(const std::string& out, int threads, bool resume = false, ToyHooks hooks = {},
                const std::atomic<bool>* cancel = nullptr, int shard = 0, int shards = 1) {
    RunOptions o;
    o.output_dir = (dir_ / out).string();
    o.parallelism.num_threads = threads;
    o.resume = resume;
    o.shard_index = shard;
    o.shard_count = shards;
    o.plots.enabled = false;
    SilentProgress quiet;
    return RunStudyFile(ToyRegistry(hooks), study_, o, quiet, cancel);
  }
  std::string Csv(const std::string& out) { return ReadFile(dir_ / out / "toy.csv"); }
  // `design merge` of the shard folders `shards` (under dir_) into dir_/merged.
  RunReport Merge(const std::vector<std::string>& shards) {
    RunOptions o;
    o.output_dir = (dir_ / "merged").string();
    o.plots.enabled = false;
    std::vector<std::string> dirs;
    for (const std::string& s : shards) dirs.push_back((dir_ / s).string());
    SilentProgress quiet;
    return MergeShards(ToyRegistry(), study_, dirs, o, quiet);
  }

  fs::path dir_;
  std::string study_;
};

constexpr std::size_t kPoints = 23 * 7;

TEST_F(SweepRun, IdenticalForAnyThreadCount) {
  Run("t1", 1);
  Run("t2", 2);
  Run("t5", 5);
  const std::string one = Csv("t1");
  ASSERT_FALSE(one.empty());
  EXPECT_EQ(one, Csv("t2"));
  EXPECT_EQ(one, Csv("t5"));
  // One row per grid point plus the header.
  EXPECT_EQ(static_cast<std::size_t>(std::count(one.begin(), one.end(), '\n')), kPoints + 1);
}

TEST_F(SweepRun, ValuesMatchTheFormulaAtEveryPoint) {
  Run("v", 2);
  std::istringstream is(Csv("v"));
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(line, "x_rad,y_rad,f,g,h,x_deg,y_deg");  // the angles again in degrees, after
  std::size_t n = 0;
  std::set<std::string> non_finite;
  while (std::getline(is, line)) {
    double x, y, f, g;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &x, &y, &f, &g), 4);
    EXPECT_EQ(f, std::sin(x) * std::cos(y) + x * y / 7.0);  // round-trip exact
    EXPECT_EQ(g, std::exp(-x * x) / (1.0 + y * y));
    std::string h;  // the fifth column
    std::istringstream fields(line);
    for (int k = 0; k < 5; ++k) std::getline(fields, h, ',');
    if (n % 4 < 3) non_finite.insert(h);
    ++n;
  }
  EXPECT_EQ(non_finite.size(), 3u) << "NaN, +inf and -inf must be written distinctly";
  EXPECT_EQ(n, kPoints);
}

TEST_F(SweepRun, ResumeAfterInterruptRecomputesNothingAndMatches) {
  Run("whole", 2);
  std::atomic<bool> cancel{false};
  std::atomic<std::size_t> computed{0};
  ToyHooks hooks{40, &computed, &cancel, 0};
  const RunReport partial = Run("resumed", 2, false, hooks, &cancel);
  EXPECT_EQ(partial.status.code, StudyStatus::Code::kPartial);
  EXPECT_NE(partial.status.message.find("--resume"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "resumed" / "results.json"));

  // Count the points recomputed on resume: exactly the ones not yet in the journal.
  std::atomic<bool> never{false};
  std::atomic<std::size_t> recomputed{0};
  ToyHooks count{1000000, &recomputed, &never, 0};
  const RunReport rest = Run("resumed", 2, true, count);
  EXPECT_EQ(rest.status.code, StudyStatus::Code::kComplete);
  EXPECT_EQ(recomputed.load() + computed.load(), kPoints);
  EXPECT_EQ(Csv("resumed"), Csv("whole"));
}

TEST_F(SweepRun, ResumeAfterKillNineMatches) {
  Run("whole", 1);
  const fs::path out = dir_ / "killed";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ToyHooks slow;
    slow.sleep_us = 3000;  // ~0.25 s for the grid on 2 threads: we kill it half way
    Run("killed", 2, false, slow);
    _exit(0);
  }
  // Wait until the journal has some points, then kill without warning.
  const fs::path journal = out / "journal-toy.jsonl";
  for (int i = 0; i < 2000; ++i) {
    if (fs::exists(journal) && fs::file_size(journal) > 2000) break;
    usleep(1000);
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it was killed";
  // Simulate the worst case too: a torn last line.
  std::ofstream(journal, std::ios::app) << "{\"i\":17,\"v\":[0.12";
  const RunReport rest = Run("killed", 2, true);
  EXPECT_EQ(rest.status.code, StudyStatus::Code::kComplete);
  EXPECT_EQ(Csv("killed"), Csv("whole"));
}

// Points computed in parts (a full-box map's designs): an interrupt between two parts keeps
// the parts computed so far, the resume computes only the others, on any thread count, and
// every point's value is the sum of its parts' as the formula gives it, bit for bit.
TEST_F(SweepRun, PointsInPartsResumeFromTheirSavedParts) {
  std::ofstream(study_) << testing::kToyPartsStudyText;
  constexpr std::size_t kParts = 5, kStopAfter = 103;  // in the middle of point 20
  std::atomic<bool> cancel{false};
  std::atomic<std::size_t> computed{0};
  // One thread: the interrupt lands in a known place.
  const RunReport partial =
      Run("resumed", 1, false, ToyHooks::StopAfterParts(kStopAfter, &cancel, &computed), &cancel);
  EXPECT_EQ(partial.status.code, StudyStatus::Code::kPartial);
  EXPECT_NE(partial.status.message.find("--resume"), std::string::npos);
  const design::testing::JournalTally saved =
      design::testing::TallyJournal(dir_ / "resumed" / "journal-toy.jsonl");
  EXPECT_EQ(saved.parts, computed.load()) << "a computed part did not reach the journal";
  EXPECT_EQ(saved.parts, kStopAfter);
  EXPECT_EQ(saved.points, kStopAfter / kParts);
  EXPECT_EQ(saved.Unfinished(), 1u) << "the point in flight must keep its parts";

  std::atomic<std::size_t> recomputed{0};
  const RunReport rest = Run("resumed", 2, true, ToyHooks::CountParts(&recomputed));
  ASSERT_EQ(rest.status.code, StudyStatus::Code::kComplete) << rest.status.message;
  EXPECT_EQ(recomputed.load(), kPoints * kParts - kStopAfter);
  const design::testing::JournalTally all =
      design::testing::TallyJournal(dir_ / "resumed" / "journal-toy.jsonl");
  EXPECT_FALSE(all.AnyPartTwice());
  EXPECT_EQ(all.points, kPoints);

  Run("whole", 1);
  EXPECT_EQ(Csv("resumed"), Csv("whole"));
  std::istringstream is(Csv("whole"));
  std::string line;
  std::getline(is, line);
  std::size_t n = 0;
  while (std::getline(is, line)) {
    double x, y, f;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &x, &y, &f), 3);
    double sum = 0.0;
    for (std::size_t k = 0; k < kParts; ++k) {
      sum += std::cos(x * static_cast<double>(k + 1)) + y / static_cast<double>(k + 1);
    }
    EXPECT_EQ(f, sum) << line;
    ++n;
  }
  EXPECT_EQ(n, kPoints);
}

TEST_F(SweepRun, ShardsMergeToTheWhole) {
  Run("whole", 2);
  for (int s = 0; s < 3; ++s) {
    const RunReport r = Run("shard" + std::to_string(s), 1, false, {}, nullptr, s, 3);
    EXPECT_EQ(r.status.code, StudyStatus::Code::kPartial);
  }
  const RunReport merged = Merge({"shard0", "shard1", "shard2"});
  EXPECT_EQ(merged.status.code, StudyStatus::Code::kComplete);
  EXPECT_EQ(Csv("merged"), Csv("whole"));
}

TEST_F(SweepRun, MergeWithAMissingShardIsRefused) {
  Run("shard0", 1, false, {}, nullptr, 0, 2);
  try {
    Merge({"shard0"});
    ADD_FAILURE() << "merge of half the shards must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

TEST_F(SweepRun, RefusesToOverwriteOrResumeAnotherStudy) {
  Run("out", 1);
  EXPECT_THROW(Run("out", 1), InputError);  // journal exists, no --resume
  std::ofstream(study_) << "kind = \"toy\"\n[grid]\nx_deg = [1, 2]\ny_deg = [3]\n";
  try {
    Run("out", 1, true);
    ADD_FAILURE() << "resuming another study's journal must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("different study"), std::string::npos) << e.what();
  }
}

TEST_F(SweepRun, OverlappingShardsWithNanPointsMerge) {
  // Every fourth point's h is NaN: the same shard given twice used to be "point 0 differs
  // between shards" (NaN != NaN).
  Run("whole", 2);
  for (int s = 0; s < 2; ++s) Run("shard" + std::to_string(s), 1, false, {}, nullptr, s, 2);
  const RunReport merged = Merge({"shard0", "shard0", "shard1"});
  EXPECT_EQ(merged.status.code, StudyStatus::Code::kComplete);
  EXPECT_EQ(Csv("merged"), Csv("whole"));
}

TEST_F(SweepRun, DifferingShardsAreStillRefused) {
  Run("shard0", 1, false, {}, nullptr, 0, 2);
  fs::copy(dir_ / "shard0", dir_ / "other");
  // Change one value of one point in the copy.
  const fs::path j = dir_ / "other" / "journal-toy.jsonl";
  std::string text = ReadFile(j);
  const auto at = text.find("{\"i\":2,\"v\":[");
  ASSERT_NE(at, std::string::npos);
  const std::size_t first = at + std::string("{\"i\":2,\"v\":[").size();
  text.replace(first, text.find(',', first) - first, "12345");
  std::ofstream(j, std::ios::binary | std::ios::trunc) << text;
  try {
    Merge({"shard0", "other"});
    ADD_FAILURE() << "differing shards must not merge";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point 2 differs"), std::string::npos) << e.what();
  }
}

TEST_F(SweepRun, ARefusedRunHasWrittenNothing) {
  Run("out", 1);
  const std::string before = ReadFile(dir_ / "out" / "toy_grid.csv");
  const std::string results = ReadFile(dir_ / "out" / "results.json");
  // Another study into the same folder: refused before its first file (it used to overwrite the
  // tables it writes before its sweep).
  std::ofstream(study_, std::ios::trunc) << "kind = \"toy\"\n[grid]\nx_deg = [1, 2]\ny_deg = [3]\n";
  for (bool resume : {false, true}) {
    try {
      Run("out", 1, resume);
      ADD_FAILURE() << "another study's folder must be refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("different study"), std::string::npos) << e.what();
    }
    EXPECT_EQ(ReadFile(dir_ / "out" / "toy_grid.csv"), before);
    EXPECT_EQ(ReadFile(dir_ / "out" / "results.json"), results);
  }
}

TEST_F(SweepRun, RefusesAFolderThatHoldsNothingOfThisStudy) {
  // `--out /` used to write into the root folder.
  fs::create_directories(dir_ / "busy");
  std::ofstream(dir_ / "busy" / "notes.txt") << "mine\n";
  try {
    Run("busy", 1);
    ADD_FAILURE() << "a non-empty foreign folder must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "busy" / "toy_grid.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "busy" / "journal-toy.jsonl"));
  EXPECT_FALSE(fs::exists(dir_ / "busy" / ".design.lock"));
  // A file in place of the folder.
  std::ofstream(dir_ / "plain") << "x\n";
  EXPECT_THROW(Run("plain", 1), InputError);
  // Its own finished folder is this study's: a rerun with --resume computes nothing new.
  Run("mine", 1);
  EXPECT_NO_THROW(Run("mine", 1, true));
}

TEST_F(SweepRun, ASecondWriterIsRefusedByTheFolderLock) {
  // No lock used to let two runs (or a run and a --resume) interleave journal lines.
  fs::create_directories(dir_ / "out");
  const int fd = ::open((dir_ / "out" / ".design.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // as another design process would hold it
  try {
    Run("out", 1);
    ADD_FAILURE() << "a locked folder must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another design run"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "out" / "journal-toy.jsonl"));
  ::close(fd);  // the other run ends: the folder is free
  EXPECT_EQ(Run("out", 1).status.code, StudyStatus::Code::kComplete);
}

TEST_F(SweepRun, ResultsJsonEchoesInputsAndProvenance) {
  Run("r", 1);
  const auto j = nlohmann::json::parse(ReadFile(dir_ / "r" / "results.json"));
  EXPECT_EQ(j.at("study").at("kind"), "toy");
  EXPECT_EQ(j.at("inputs").at("as_given").at("grid").at("y_deg").size(), 7u);
  EXPECT_TRUE(j.at("program").contains("git_revision"));
  // The instruction sets the numbers were computed with (they differ in the last bits).
  EXPECT_EQ(j.at("program").at("instruction_sets"), design::InstructionSets());
  EXPECT_NE(j.at("program").at("instruction_sets").get<std::string>().find("SSE2"),
            std::string::npos);
  EXPECT_TRUE(j.at("run").contains("wall_time_s"));
  EXPECT_EQ(j.at("results").at("points"), kPoints);
}

TEST(Grid, RowMajorWithLastAxisFastest) {
  const Grid g({{"a", {1, 2}}, {"b", {10, 20, 30}}});
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g.Point(0), (std::vector<double>{1, 10}));
  EXPECT_EQ(g.Point(2), (std::vector<double>{1, 30}));
  EXPECT_EQ(g.Point(3), (std::vector<double>{2, 10}));
}

}  // namespace
}  // namespace design::study
