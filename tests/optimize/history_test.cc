// design/optimize/history.h and batch.h: exact round trip of values through the JSON-lines
// history (including NaN), the cache keyed on exact vectors, a file cut short mid-line, a
// history of another problem rejected, and the batch evaluator's thread-count invariance.

#include "design/optimize/history.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "design/core/error.h"
#include "design/optimize/batch.h"
#include "optimize/test_problems.h"

namespace design::optimize {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("design_history_" + name + "_" + std::to_string(::getpid()) + ".jsonl"))
      .string();
}

TEST(History, ValuesRoundTripExactlyAndResumeFillsTheCache) {
  const std::string path = TempPath("roundtrip");
  std::filesystem::remove(path);
  const Problem p = testing::Disk();
  // Values whose shortest decimal forms are long: 0.1 + 0.2, 1/3, a subnormal, π·1e300.
  const DesignPoint a{Eigen::Vector2d(0.1 + 0.2, 1.0 / 3.0), {}};
  const DesignPoint b{Eigen::Vector2d(4.9e-320, -0.0), {}};
  Evaluation ea{{3.14159265358979e300}, {std::nextafter(1.0, 2.0)}, {}, {}};
  Evaluation eb{{std::numeric_limits<double>::quiet_NaN()}, {-1e-310}, {}, {}};
  {
    HistoryOptions h{path, true};
    EvaluationStore store(p, h);
    EXPECT_TRUE(store.Insert(a, ea, 0.5));
    EXPECT_TRUE(store.Insert(b, eb, 0.25));
    EXPECT_FALSE(store.Insert(a, ea, 0.5));  // already there: not written twice
  }
  EvaluationStore again(p, {path, true});
  EXPECT_EQ(again.replayed(), 2u);
  CachedEvaluation got;
  ASSERT_TRUE(again.Lookup(a, &got));
  EXPECT_EQ(got.evaluation.objectives[0], ea.objectives[0]);
  EXPECT_EQ(got.evaluation.constraints[0], ea.constraints[0]);
  EXPECT_TRUE(got.replayed);
  EXPECT_EQ(got.seconds, 0.5);
  ASSERT_TRUE(again.Lookup(b, &got));
  EXPECT_TRUE(std::isnan(got.evaluation.objectives[0]));
  EXPECT_EQ(got.evaluation.constraints[0], -1e-310);
  // +0.0 and −0.0 are different vectors for the exact-key cache.
  EXPECT_FALSE(again.Lookup({Eigen::Vector2d(4.9e-320, 0.0), {}}, nullptr));
  // No resume: truncated.
  EvaluationStore fresh(p, {path, false});
  EXPECT_EQ(fresh.replayed(), 0u);
  std::filesystem::remove(path);
}

TEST(History, ALineCutShortByAnInterruptionIsDroppedAndOtherProblemsRejected) {
  const std::string path = TempPath("cut");
  std::filesystem::remove(path);
  const Problem p = testing::Disk();
  {
    EvaluationStore store(p, {path, true});
    store.Insert({Eigen::Vector2d(0.1, 0.2), {}}, {{0.3}, {0.05}, {}, {}}, 0.0);
  }
  {
    std::ofstream(path, std::ios::app) << "{\"x\":[0.5,0.";  // killed mid-write
  }
  {
    EvaluationStore store(p, {path, true});
    EXPECT_EQ(store.replayed(), 1u);
    store.Insert({Eigen::Vector2d(0.4, 0.2), {}}, {{0.6}, {0.2}, {}, {}}, 0.0);
  }
  EXPECT_EQ(EvaluationStore(p, {path, true}).replayed(), 2u);
  EXPECT_THROW(EvaluationStore(testing::Rosenbrock(), {path, true}), InputError);
  std::filesystem::remove(path);
}

TEST(Batch, ResultsAreIndependentOfTheThreadCountAndCached) {
  const Problem p = testing::Rosenbrock();
  std::vector<DesignPoint> points;
  for (int i = 0; i < 50; ++i) points.push_back({Eigen::Vector2d(-2 + 0.08 * i, 0.03 * i), {}});
  points.push_back(points[3]);  // a repeat: a cache hit when a store is given
  const BatchResult one = EvaluateBatch(p, points, parallel::Parallelism{1});
  EvaluationStore store(p, {});
  const BatchResult two = EvaluateBatch(p, points, parallel::Parallelism{2}, &store);
  ASSERT_EQ(one.entries.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_TRUE(one.entries[i].ok && two.entries[i].ok);
    EXPECT_EQ(one.entries[i].evaluation.objectives[0], two.entries[i].evaluation.objectives[0]);
    const double x = points[i].continuous[0], y = points[i].continuous[1];
    EXPECT_EQ(one.entries[i].evaluation.objectives[0],
              (1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x));
  }
  EXPECT_EQ(one.evaluated, points.size());
  // With a store, only 50 distinct points are evaluated (the repeat may race its original on
  // two threads; then both evaluate but only one is stored).
  EXPECT_LE(two.evaluated, points.size());
  EXPECT_GE(two.evaluated, points.size() - 1);
  EXPECT_EQ(store.size(), 50u);
}

TEST(Batch, ExceptionsArePerPointAndCancelledStopsTheBatch) {
  Problem p = testing::Rosenbrock();
  p.make_evaluator = MakeEvaluatorFactory([](const DesignPoint& d, Evaluation* e) {
    if (d.continuous[0] == 0.5) throw std::runtime_error("bad point");
    if (d.continuous[0] == 1.5) throw Cancelled("stop");
    e->objectives = {d.continuous[0]};
  });
  std::vector<DesignPoint> points = {{Eigen::Vector2d(0.0, 0.0), {}},
                                     {Eigen::Vector2d(0.5, 0.0), {}},
                                     {Eigen::Vector2d(1.0, 0.0), {}},
                                     {Eigen::Vector2d(1.5, 0.0), {}},
                                     {Eigen::Vector2d(1.9, 0.0), {}}};
  const BatchResult r = EvaluateBatch(p, points, parallel::Parallelism{1});
  EXPECT_TRUE(r.entries[0].ok);
  EXPECT_FALSE(r.entries[1].ok);
  EXPECT_EQ(r.entries[1].error, "bad point");
  EXPECT_TRUE(r.entries[2].ok);
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.entries[4].ok);
  EXPECT_EQ(r.entries[4].error, "not evaluated");
  EXPECT_EQ(r.failed, 3u);
}

}  // namespace
}  // namespace design::optimize
