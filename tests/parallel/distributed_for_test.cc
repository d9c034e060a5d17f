// The distributed loop over ranks that are threads of this process (in_process_group.h): every
// index computed once and delivered to rank 0, a slow rank given less work, a failure or a
// cancel on any rank ending every rank cleanly, no message left behind for the next loop.

#include "design/parallel/distributed_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "parallel/in_process_group.h"

namespace design::parallel {
namespace {

using design::testing::InProcessHub;
using design::testing::InProcessRank;

// An index's values: depend on the index only, and are not trivially its own copy.
std::vector<double> Values(std::size_t i) {
  const double x = static_cast<double>(i);
  return {std::sin(x), x * x, 1.0 / (1.0 + x)};
}

struct RankOutcome {
  DistributedForSummary summary;
  std::string error;
};

// Runs DistributedFor on `ranks` threads-as-ranks; rank 0's results land in `*delivered`.
std::vector<RankOutcome> RunLoop(InProcessHub& hub, int threads,
                                 const std::vector<std::size_t>& order,
                                 const std::function<std::vector<double>(std::size_t, int rank)>& f,
                                 std::map<std::size_t, std::vector<double>>* delivered,
                                 std::vector<std::atomic<bool>>* cancel = nullptr) {
  const int ranks = hub.size();
  std::vector<RankOutcome> outcomes(static_cast<std::size_t>(ranks));
  std::vector<std::thread> rank_threads;
  for (int r = 0; r < ranks; ++r) {
    rank_threads.emplace_back([&, r] {
      InProcessRank group(&hub, r);
      try {
        outcomes[static_cast<std::size_t>(r)].summary = DistributedFor(
            group, Parallelism{threads}, r == 0 ? order : std::vector<std::size_t>{},
            [&, r](std::size_t i, int) { return f(i, r); },
            [&](std::size_t i, std::vector<double>&& v) {
              EXPECT_TRUE(delivered->emplace(i, std::move(v)).second) << "index " << i << " twice";
            },
            cancel ? &(*cancel)[static_cast<std::size_t>(r)] : nullptr);
      } catch (const std::exception& e) {
        outcomes[static_cast<std::size_t>(r)].error = e.what();
      }
    });
  }
  for (auto& t : rank_threads) t.join();
  return outcomes;
}

std::vector<std::size_t> Iota(std::size_t n) {
  std::vector<std::size_t> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

TEST(DistributedFor, EveryIndexOnceWithItsOwnValuesForAnyRanksAndThreads) {
  for (int ranks : {1, 2, 3}) {
    for (int threads : {1, 3}) {
      InProcessHub hub(ranks);
      std::vector<std::size_t> order = Iota(157);
      std::reverse(order.begin(), order.end());  // a cost order: any permutation
      std::map<std::size_t, std::vector<double>> got;
      const auto out = RunLoop(
          hub, threads, order, [](std::size_t i, int) { return Values(i); }, &got);
      for (const auto& o : out) EXPECT_EQ(o.error, "") << ranks << " x " << threads;
      ASSERT_EQ(got.size(), order.size()) << ranks << " x " << threads;
      for (const auto& [i, v] : got) EXPECT_EQ(v, Values(i)) << "index " << i;
      const DistributedForSummary& s = out[0].summary;
      EXPECT_EQ(s.completed, order.size());
      ASSERT_EQ(s.points.size(), static_cast<std::size_t>(ranks));
      EXPECT_EQ(std::accumulate(s.points.begin(), s.points.end(), std::size_t{0}), order.size());
      EXPECT_EQ(hub.Pending(), 0u) << "a message was left for the next loop";
    }
  }
}

TEST(DistributedFor, ASlowRankIsGivenLessWork) {
  // Rank 1 takes 30x longer per point: a static split would give it a third of the points and
  // make everyone wait for it; the dynamic schedule gives it far fewer.
  InProcessHub hub(3);
  std::map<std::size_t, std::vector<double>> got;
  const auto out = RunLoop(
      hub, 1, Iota(240),
      [](std::size_t i, int rank) {
        std::this_thread::sleep_for(std::chrono::microseconds(rank == 1 ? 6000 : 200));
        return Values(i);
      },
      &got);
  ASSERT_EQ(got.size(), 240u);
  const DistributedForSummary& s = out[0].summary;
  EXPECT_LT(s.points[1], 240u / 6) << "slow rank got " << s.points[1] << " points";
  EXPECT_GT(s.points[0], s.points[1]);
  EXPECT_GT(s.points[2], s.points[1]);
  for (int r = 0; r < 3; ++r) EXPECT_GT(s.busy_s[static_cast<std::size_t>(r)], 0.0) << r;
}

TEST(DistributedFor, AFailureOnAnyRankEndsEveryRankWithItsMessage) {
  InProcessHub hub(3);
  std::map<std::size_t, std::vector<double>> got;
  const auto out = RunLoop(
      hub, 2, Iota(60),
      [](std::size_t i, int) {
        if (i == 17) throw std::runtime_error("point 17 has no solution");
        return Values(i);
      },
      &got);
  for (const auto& o : out) {
    EXPECT_NE(o.error.find("point 17 has no solution"), std::string::npos) << o.error;
    EXPECT_NE(o.error.find("rank "), std::string::npos) << o.error;
  }
  EXPECT_EQ(got.count(17), 0u);
  for (const auto& [i, v] : got) EXPECT_EQ(v, Values(i));  // what arrived is kept, and right
  EXPECT_EQ(hub.Pending(), 0u);
}

TEST(DistributedFor, ACancelOnAWorkerStopsTheLoopAndTheNextLoopIsClean) {
  InProcessHub hub(3);
  std::vector<std::atomic<bool>> cancel(3);
  std::atomic<int> calls{0};
  std::map<std::size_t, std::vector<double>> got;
  const auto out = RunLoop(
      hub, 2, Iota(2000),
      [&](std::size_t i, int) {
        if (++calls == 50) cancel[2].store(true);
        std::this_thread::sleep_for(std::chrono::microseconds(100));
        return Values(i);
      },
      &got, &cancel);
  for (const auto& o : out) EXPECT_EQ(o.error, "");
  EXPECT_TRUE(out[0].summary.cancelled);
  EXPECT_LT(got.size(), 2000u);
  EXPECT_EQ(out[0].summary.completed, got.size());
  for (const auto& [i, v] : got) EXPECT_EQ(v, Values(i));
  EXPECT_EQ(hub.Pending(), 0u);
  // The same ranks go on to another loop (the next sweep of a study) without stale messages.
  std::map<std::size_t, std::vector<double>> next;
  const auto again = RunLoop(
      hub, 2, Iota(40), [](std::size_t i, int) { return Values(i + 1000); }, &next);
  ASSERT_EQ(next.size(), 40u);
  for (const auto& [i, v] : next) EXPECT_EQ(v, Values(i + 1000));
}

TEST(DistributedFor, NothingToDoReturnsOnEveryRank) {
  InProcessHub hub(3);
  std::map<std::size_t, std::vector<double>> got;
  const auto out = RunLoop(
      hub, 2, {}, [](std::size_t i, int) { return Values(i); }, &got);
  for (const auto& o : out) EXPECT_EQ(o.error, "");
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(hub.Pending(), 0u);
}

// A point computed in parts: every part of every index reaches rank 0 before the index's
// result, with its own values; an index whose body gives up (PointAbandoned, as a sweep point
// does when it is asked to stop between two parts) is left out, its parts kept.
TEST(DistributedFor, PartsReachRankZeroBeforeTheirPointAndAnAbandonedPointKeepsItsParts) {
  constexpr std::size_t kIndices = 41, kParts = 4, kAbandoned = 17;
  for (int ranks : {1, 3}) {
    InProcessHub hub(ranks);
    std::map<std::size_t, std::vector<double>> delivered;
    std::map<std::size_t, std::map<std::uint64_t, std::vector<double>>> parts;
    std::vector<RankOutcome> outcomes(static_cast<std::size_t>(ranks));
    std::vector<std::thread> rank_threads;
    for (int r = 0; r < ranks; ++r) {
      rank_threads.emplace_back([&, r] {
        InProcessRank group(&hub, r);
        const PartedBody body = [](std::size_t i, int, const PartEmitter& emit) {
          for (std::uint64_t k = 0; k < kParts; ++k) {
            if (i == kAbandoned && k == 2) throw PointAbandoned();
            emit(k, {Values(i)[0] + static_cast<double>(k)});
          }
          return Values(i);
        };
        try {
          outcomes[static_cast<std::size_t>(r)].summary = DistributedFor(
              group, Parallelism{2}, r == 0 ? Iota(kIndices) : std::vector<std::size_t>{}, body,
              [&](std::size_t i, std::vector<double>&& v) {
                EXPECT_EQ(parts[i].size(), kParts) << "index " << i << " before its parts";
                EXPECT_TRUE(delivered.emplace(i, std::move(v)).second) << "index " << i;
              },
              [&](std::size_t i, std::uint64_t k, std::vector<double>&& v) {
                EXPECT_TRUE(parts[i].emplace(k, std::move(v)).second) << i << " part " << k;
              });
        } catch (const std::exception& e) {
          outcomes[static_cast<std::size_t>(r)].error = e.what();
        }
      });
    }
    for (auto& t : rank_threads) t.join();
    for (const RankOutcome& o : outcomes) EXPECT_EQ(o.error, "");
    EXPECT_EQ(hub.Pending(), 0u);
    EXPECT_EQ(delivered.size(), kIndices - 1);
    EXPECT_EQ(delivered.count(kAbandoned), 0u);
    EXPECT_EQ(outcomes[0].summary.completed, kIndices - 1);
    ASSERT_EQ(parts.size(), kIndices);
    for (const auto& [i, by_key] : parts) {
      EXPECT_EQ(by_key.size(), i == kAbandoned ? 2u : kParts) << "index " << i;
      for (const auto& [k, v] : by_key) {
        EXPECT_EQ(v, std::vector<double>{Values(i)[0] + static_cast<double>(k)});
      }
    }
  }
}

}  // namespace
}  // namespace design::parallel
