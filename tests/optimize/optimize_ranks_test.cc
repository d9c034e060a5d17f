// A multistart shared out over the ranks of a process group (OptimizeOptions::processes) with
// ranks that are threads of this process (tests/parallel/in_process_group.h): 3 ranks x 2
// threads give every start of the one-thread, one-process run bit for bit, on every rank (NLopt;
// Ipopt under mpirun in tests/mpi);
// every evaluation made on any rank reaches rank 0's history once; a resume on the ranks
// replays that history everywhere and evaluates nothing.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "design/optimize/optimize.h"
#include "optimize/test_problems.h"
#include "parallel/in_process_group.h"

namespace design::optimize {
namespace {

using design::testing::InProcessHub;
using design::testing::InProcessRank;

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("design_optimize_ranks_" + name + "_" + std::to_string(::getpid()) + ".jsonl"))
      .string();
}

// Optimize on `ranks` in-process ranks; rank 0 keeps its history at `history` (the others
// none, as ranks other than 0 write only scratch files).
std::vector<OptimizeResult> OnRanks(const Problem& problem, OptimizeOptions o, int ranks,
                                    const std::string& history) {
  InProcessHub hub(ranks);
  std::vector<OptimizeResult> results(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r, o]() mutable {
      InProcessRank group(&hub, r);
      o.processes = &group;
      o.history.path = r == 0 ? history : std::string();
      results[static_cast<std::size_t>(r)] = Optimize(problem, o);
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(hub.Pending(), 0u) << "messages left unreceived";
  return results;
}

// Every start of `b` is `a`'s: status, message, best point and values, requests.
void ExpectSameStarts(const OptimizeResult& a, const OptimizeResult& b, const std::string& what) {
  ASSERT_EQ(a.starts.size(), b.starts.size()) << what;
  for (std::size_t s = 0; s < a.starts.size(); ++s) {
    const StartResult& x = a.starts[s];
    const StartResult& y = b.starts[s];
    EXPECT_EQ(x.start, y.start) << what << " start " << s;
    EXPECT_EQ(x.status, y.status) << what << " start " << s;
    EXPECT_EQ(x.message, y.message) << what << " start " << s;
    EXPECT_TRUE(x.start_point == y.start_point) << what << " start " << s;
    EXPECT_TRUE(x.best.continuous == y.best.continuous) << what << " start " << s;
    EXPECT_EQ(x.best_evaluation.objectives, y.best_evaluation.objectives) << what << " " << s;
    EXPECT_EQ(x.best_evaluation.constraints, y.best_evaluation.constraints) << what << " " << s;
    EXPECT_EQ(x.feasible, y.feasible) << what << " start " << s;
    EXPECT_EQ(x.requests, y.requests) << what << " start " << s;
    EXPECT_EQ(x.iterations, y.iterations) << what << " start " << s;
    // Not `evaluations`: the cache misses of a start, which depend on which other starts shared
    // its store (a point two starts request is evaluated once per store), as between thread
    // counts.
  }
  EXPECT_EQ(a.best_start, b.best_start) << what;
  EXPECT_TRUE(a.best.continuous == b.best.continuous) << what;
  EXPECT_EQ(a.best_objective, b.best_objective) << what;
  EXPECT_EQ(a.status, b.status) << what;
}

std::size_t HistoryEvaluations(const std::string& path) {
  std::ifstream in(path);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) {
    lines += line.find("\"seconds\"") != std::string::npos ? 1 : 0;
  }
  return lines;
}

// `p` with every evaluation 0.5 ms slower: the starts last long enough for every rank to ask
// for one.
Problem Slow(Problem p) {
  const auto make = p.make_evaluator;
  p.make_evaluator = [make]() -> std::unique_ptr<Evaluator> {
    struct SlowEvaluator final : Evaluator {
      std::unique_ptr<Evaluator> inner;
      void Evaluate(const DesignPoint& x, Evaluation* e) override {
        std::this_thread::sleep_for(std::chrono::microseconds(500));
        inner->Evaluate(x, e);
      }
      bool ProvidesGradients() const override { return inner->ProvidesGradients(); }
    };
    auto slow = std::make_unique<SlowEvaluator>();
    slow->inner = make();
    return slow;
  };
  return p;
}

struct Case {
  std::string name;
  Problem problem;
  OptimizeOptions options;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  OptimizeOptions cobyla;
  cobyla.driver.nlopt.algorithm = NloptAlgorithm::kCobyla;
  cobyla.driver.max_evaluations = 300;
  cobyla.multistart.num_starts = 7;
  cases.push_back({"COBYLA disk", Slow(design::optimize::testing::Disk()), cobyla});
  OptimizeOptions crs = cobyla;  // stochastic: seeded per start
  crs.driver.nlopt.algorithm = NloptAlgorithm::kCrs2;
  crs.driver.max_evaluations = 400;
  crs.multistart.seed = 42;
  cases.push_back({"CRS2 Rosenbrock", Slow(design::optimize::testing::Rosenbrock()), crs});
  // Not Ipopt: ranks that are threads of one process would run Ipopt (MUMPS) concurrently in
  // one process, which it does not support; MPI ranks are processes (tests/mpi).
  return cases;
}

TEST(OptimizeOnRanks, ThreeRanksTimesTwoThreadsGiveTheOneProcessStartsOnEveryRank) {
  for (Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    c.options.parallelism.num_threads = 1;
    const OptimizeResult one = Optimize(c.problem, c.options);
    ASSERT_GT(one.evaluations, 0u);
    c.options.parallelism.num_threads = 2;
    const std::string history = TempPath("history");
    std::filesystem::remove(history);
    const std::vector<OptimizeResult> ranks = OnRanks(c.problem, c.options, 3, history);
    for (std::size_t r = 0; r < ranks.size(); ++r) {
      ExpectSameStarts(one, ranks[r], c.name + ", rank " + std::to_string(r));
    }
    // The starts were shared out: every one ran once, not all on rank 0.
    const std::vector<std::size_t>& where = ranks[0].starts_per_rank;
    ASSERT_EQ(where.size(), 3u);
    EXPECT_EQ(where[0] + where[1] + where[2], one.starts.size());
    EXPECT_LT(where[0], one.starts.size()) << "every start ran on rank 0";
    // Every point evaluated, wherever, is in rank 0's history once (the one-thread run
    // evaluates each distinct point once).
    EXPECT_EQ(HistoryEvaluations(history), one.evaluations);

    // Resumed on the ranks: rank 0 replays its history, the other ranks get it too.
    c.options.history.resume = true;
    const std::vector<OptimizeResult> again = OnRanks(c.problem, c.options, 3, history);
    for (std::size_t r = 0; r < again.size(); ++r) {
      EXPECT_EQ(again[r].evaluations, 0u) << "rank " << r << " evaluated again";
      EXPECT_EQ(again[r].replayed, one.evaluations) << "rank " << r;
      EXPECT_TRUE(again[r].best.continuous == one.best.continuous) << "rank " << r;
    }
    EXPECT_EQ(HistoryEvaluations(history), one.evaluations);
    std::filesystem::remove(history);
  }
}

}  // namespace
}  // namespace design::optimize
