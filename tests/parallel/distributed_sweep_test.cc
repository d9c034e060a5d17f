// The sweep engine's multi-process path with ranks that are threads of this process
// (in_process_group.h): the files of a run on 3 ranks x 2 threads equal a one-thread run's, an
// interrupted job resumes computing only the missing points, a refusal on rank 0 reaches every
// rank, and a cost model orders the computation (largest first) without changing a result.

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "design/core/error.h"
#include "design/study/runner.h"
#include "design/study/sweep.h"
#include "files_and_commands.h"
#include "parallel/in_process_group.h"
#include "study/toy_study.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;
using design::testing::InProcessHub;
using design::testing::InProcessRank;
using testing::ToyHooks;
using testing::ToyRegistry;

using design::testing::ReadFile;

std::vector<std::string> Lines(const fs::path& p) {
  std::ifstream is(p);
  std::vector<std::string> lines;
  for (std::string line; std::getline(is, line);) lines.push_back(line);
  return lines;
}

constexpr std::size_t kPoints = 23 * 7;

class DistributedSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = design::testing::FreshDirForThisTest("design_distributed_sweep_test");
    study_ = (dir_ / "toy.toml").string();
    std::ofstream(study_) << testing::kToyStudyText;
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunOptions Options(const std::string& out, int threads, bool resume) const {
    RunOptions o;
    o.output_dir = (dir_ / out).string();
    o.parallelism.num_threads = threads;
    o.resume = resume;
    o.plots.enabled = false;
    return o;
  }

  struct RankRun {
    RunReport report;
    std::string input_error;
  };

  // The study on `ranks` in-process ranks; `cancel` is rank 0's flag (its Ctrl-C).
  // `cancel_every_rank`: the flag is every rank's (mpirun passes a Ctrl-C on to every rank).
  std::vector<RankRun> RunOnRanks(const std::string& out, int ranks, int threads, bool resume,
                                  ToyHooks hooks = {}, const std::atomic<bool>* cancel = nullptr,
                                  bool cancel_every_rank = false) {
    InProcessHub hub(ranks);
    std::vector<RankRun> runs(static_cast<std::size_t>(ranks));
    std::vector<std::thread> rank_threads;
    for (int r = 0; r < ranks; ++r) {
      rank_threads.emplace_back([&, r] {
        InProcessRank group(&hub, r);
        RunOptions o = Options(out, threads, resume);
        o.processes = &group;
        SilentProgress quiet;
        try {
          runs[static_cast<std::size_t>(r)].report = RunStudyFile(
              ToyRegistry(hooks), study_, o, quiet, r == 0 || cancel_every_rank ? cancel : nullptr);
        } catch (const InputError& e) {
          runs[static_cast<std::size_t>(r)].input_error = e.what();
        }
      });
    }
    for (auto& t : rank_threads) t.join();
    EXPECT_EQ(hub.Pending(), 0u) << "messages left unreceived";
    return runs;
  }

  RunReport RunAlone(const std::string& out, int threads) const {
    SilentProgress quiet;
    return RunStudyFile(ToyRegistry(), study_, Options(out, threads, false), quiet);
  }

  fs::path dir_;
  std::string study_;
};

TEST_F(DistributedSweep, ThreeRanksTimesTwoThreadsWriteTheOneThreadFiles) {
  ASSERT_EQ(RunAlone("one", 1).status.code, StudyStatus::Code::kComplete);
  const auto runs = RunOnRanks("ranks", 3, 2, false);
  for (const RankRun& r : runs) {
    ASSERT_EQ(r.input_error, "");
    EXPECT_EQ(r.report.status.code, StudyStatus::Code::kComplete) << r.report.status.message;
  }
  for (const char* csv : {"toy.csv", "toy_grid.csv"}) {
    EXPECT_EQ(ReadFile(dir_ / "ranks" / csv), ReadFile(dir_ / "one" / csv)) << csv;
  }
  // The journal holds the same lines; their order is the order of completion.
  const std::vector<std::string> a = Lines(dir_ / "one" / "journal-toy.jsonl");
  const std::vector<std::string> b = Lines(dir_ / "ranks" / "journal-toy.jsonl");
  EXPECT_EQ(a.size(), kPoints + 1);
  EXPECT_EQ(std::multiset<std::string>(a.begin(), a.end()),
            std::multiset<std::string>(b.begin(), b.end()));
  // Only rank 0 wrote the folder; results.json says how the points were shared out.
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir_ / "ranks")) {
    files.insert(e.path().filename().string());
  }
  EXPECT_EQ(files, (std::set<std::string>{".design.lock", "journal-toy.jsonl", "results.json",
                                          "toy.csv", "toy_grid.csv"}));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / "ranks" / "results.json"));
  EXPECT_EQ(j["run"]["processes"], 3);
  ASSERT_EQ(j["run"]["schedule"].size(), 1u);
  const nlohmann::json& s = j["run"]["schedule"][0];
  EXPECT_EQ(s["computed"], kPoints);
  std::size_t points = 0;
  for (const auto& p : s["points"]) points += p.get<std::size_t>();
  EXPECT_EQ(points, kPoints);
}

TEST_F(DistributedSweep, AnInterruptedJobResumesComputingOnlyTheMissingPoints) {
  ASSERT_EQ(RunAlone("one", 1).status.code, StudyStatus::Code::kComplete);
  std::atomic<bool> cancel{false};
  std::atomic<std::size_t> computed{0};
  ToyHooks hooks;
  hooks.cancel_after = 40;
  hooks.computed = &computed;
  hooks.cancel = &cancel;  // rank 0's flag, set from whichever rank computes the 40th point
  hooks.sleep_us = 300;
  const auto first = RunOnRanks("job", 3, 2, false, hooks, &cancel);
  for (const RankRun& r : first) {
    ASSERT_EQ(r.input_error, "");
    EXPECT_EQ(r.report.status.code, StudyStatus::Code::kPartial) << r.report.status.message;
  }
  const std::size_t saved = Lines(dir_ / "job" / "journal-toy.jsonl").size() - 1;
  ASSERT_GT(saved, 0u);
  ASSERT_LT(saved, kPoints);
  // Everything computed before the stop reached the journal (nothing in flight was lost).
  EXPECT_EQ(saved, computed.load());

  std::atomic<std::size_t> recomputed{0};
  std::atomic<bool> never{false};
  ToyHooks count;
  count.computed = &recomputed;
  count.cancel = &never;
  count.cancel_after = kPoints * 10;
  const auto second = RunOnRanks("job", 3, 2, true, count);
  for (const RankRun& r : second) {
    ASSERT_EQ(r.input_error, "");
    EXPECT_EQ(r.report.status.code, StudyStatus::Code::kComplete) << r.report.status.message;
  }
  EXPECT_EQ(recomputed.load(), kPoints - saved);
  EXPECT_EQ(ReadFile(dir_ / "job" / "toy.csv"), ReadFile(dir_ / "one" / "toy.csv"));
}

// Points computed in parts on 3 ranks x 2 threads: every part computed anywhere before the stop
// reaches rank 0's journal, the resume (on the ranks again) computes only the parts not saved,
// and the table is the one-thread run's.
TEST_F(DistributedSweep, PointsInPartsSaveEveryPartComputedOnAnyRankAndResumeFromThem) {
  std::ofstream(study_) << testing::kToyPartsStudyText;
  constexpr std::size_t kParts = 5;
  ASSERT_EQ(RunAlone("one", 1).status.code, StudyStatus::Code::kComplete);
  std::atomic<bool> cancel{false};
  std::atomic<std::size_t> computed{0};
  const ToyHooks stop = ToyHooks::StopAfterParts(90, &cancel, &computed, 300);
  for (const RankRun& r : RunOnRanks("job", 3, 2, false, stop, &cancel, true)) {
    ASSERT_EQ(r.input_error, "");
    EXPECT_EQ(r.report.status.code, StudyStatus::Code::kPartial) << r.report.status.message;
  }
  const design::testing::JournalTally saved =
      design::testing::TallyJournal(dir_ / "job" / "journal-toy.jsonl");
  EXPECT_EQ(saved.parts, computed.load()) << "a part computed on some rank was lost";
  ASSERT_LT(saved.points, kPoints);
  // At least the point whose part asked for the stop (on whichever rank) stopped in the middle.
  EXPECT_GE(saved.Unfinished(), 1u) << "the points in flight must keep their parts";

  std::atomic<std::size_t> recomputed{0};
  for (const RankRun& r : RunOnRanks("job", 3, 2, true, ToyHooks::CountParts(&recomputed))) {
    ASSERT_EQ(r.input_error, "");
    EXPECT_EQ(r.report.status.code, StudyStatus::Code::kComplete) << r.report.status.message;
  }
  EXPECT_EQ(recomputed.load(), kPoints * kParts - saved.parts);
  EXPECT_FALSE(design::testing::TallyJournal(dir_ / "job" / "journal-toy.jsonl").AnyPartTwice());
  EXPECT_EQ(ReadFile(dir_ / "job" / "toy.csv"), ReadFile(dir_ / "one" / "toy.csv"));
}

TEST_F(DistributedSweep, AFolderRankZeroRefusesIsRefusedOnEveryRank) {
  ASSERT_EQ(RunAlone("used", 1).status.code, StudyStatus::Code::kComplete);
  fs::remove(dir_ / "used" / "results.json");  // journals left: needs --resume
  const auto runs = RunOnRanks("used", 3, 1, false);
  for (const RankRun& r : runs) {
    EXPECT_NE(r.input_error.find("--resume"), std::string::npos) << r.input_error;
  }
}

TEST(SweepCostModel, PointsAreComputedLargestCostFirstAndTheTableIsUnchanged) {
  const fs::path dir =
      fs::temp_directory_path() / ("design_sweep_cost_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  auto run = [&](const std::string& name, bool with_cost) {
    RunOptions o;
    o.output_dir = (dir / name).string();
    SilentProgress quiet;
    RunContext context(o, "hash", &quiet, nullptr);
    SweepSpec spec{"cost", Grid({{"x", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}}}), {"y"}};
    if (with_cost) {
      spec.relative_cost = [](const std::vector<double>& p, std::size_t) {
        return static_cast<double>(static_cast<int>(p[0]) % 3);  // 2,2,2 then 1,1,1 then 0,...
      };
    }
    struct None {};
    return Sweep<None>(
        context, spec, [] { return None{}; },
        [](const std::vector<double>& p, std::size_t, None&) {
          return std::vector<double>{p[0] * p[0] - 3.0};
        });
  };
  const SweepResult plain = run("plain", false);
  const SweepResult costed = run("costed", true);
  ASSERT_TRUE(plain.complete && costed.complete);
  EXPECT_EQ(costed.table.rows, plain.table.rows);
  std::vector<std::size_t> order;
  for (const std::string& line : Lines(dir / "costed" / "journal-cost.jsonl")) {
    const nlohmann::json j = nlohmann::json::parse(line);
    if (j.contains("i")) order.push_back(j["i"].get<std::size_t>());
  }
  EXPECT_EQ(order, (std::vector<std::size_t>{2, 5, 8, 1, 4, 7, 0, 3, 6, 9}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace design::study
