#pragma once
// A parallel loop over the ranks of a ProcessGroup with threads inside each rank, dynamically
// scheduled: rank 0 hands out chunks of indices, in the order it is given (largest cost first
// where the caller has a cost model), to whichever rank asks; every result comes back to rank 0
// the moment it is computed, so rank 0 can journal it point by point.
//
// Rank 0 computes too: its calling thread only schedules and receives, its `num_threads` worker
// threads compute like any other rank's. A rank asks for more while it has fewer indices queued
// than threads, so no thread waits for a message round trip; chunks shrink as the work runs out
// (guided scheduling: remaining / (2 × ranks × threads), at least one), so the last expensive
// points are spread over the ranks rather than queued behind each other.
//
// Determinism contract as ParallelFor: results are what the body returns for each index; which
// rank and thread computed them, and in which order they arrived, changes nothing.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <vector>

#include "design/parallel/executor.h"
#include "design/parallel/process_group.h"

namespace design::parallel {

/// Where the time went, per rank (filled on rank 0).
struct DistributedForSummary {
  std::size_t completed{0};  ///< results that reached rank 0
  bool cancelled{false};     ///< a cancel flag (on any rank) stopped the loop early
  /// Seconds the threads of each rank spent inside the body (summed over its threads).
  std::vector<double> busy_s;
  /// CPU seconds of those threads inside the body (what a point costs, whatever the load of
  /// the machine; busy_s also counts time the threads waited for a core).
  std::vector<double> cpu_s;
  /// Points computed by each rank.
  std::vector<std::size_t> points;
  /// Chunks handed to each rank.
  std::vector<std::size_t> chunks;
};

/// Body: the result values of `index`, computed on worker thread `thread` of this rank.
using DistributedBody = std::function<std::vector<double>(std::size_t index, int thread)>;
/// Called on rank 0's calling thread for every result, in arrival order.
using ResultSink = std::function<void(std::size_t index, std::vector<double>&& values)>;

/// A point computed in parts (the box points of one design of a full-box map): the body hands
/// each finished part to `emit(key, values)` on its worker thread, and the part reaches rank 0
/// at once, before its point's result, so that rank 0 can journal it and a killed job loses at
/// most the parts in flight.
using PartEmitter = std::function<void(std::uint64_t key, std::vector<double>&& values)>;
/// Body of a point computed in parts; returns the point's result values as DistributedBody.
using PartedBody =
    std::function<std::vector<double>(std::size_t index, int thread, const PartEmitter& emit)>;
/// Called on rank 0's calling thread for every part, in arrival order.
using PartSink =
    std::function<void(std::size_t index, std::uint64_t key, std::vector<double>&& values)>;

/// A body throws this to give up its point without failing the loop (it was asked to stop in
/// the middle of a long point): the point is left uncomputed, its emitted parts are kept.
struct PointAbandoned : std::exception {
  const char* what() const noexcept override { return "point abandoned"; }
};

/// Runs `body` for every index of `order` over all ranks of `group`, `parallelism.num_threads`
/// threads on each. Every rank calls it at the same point; `order` and `on_result` are used on
/// rank 0 only. A rank stops asking for work when its `cancel` becomes true; rank 0 then stops
/// handing out work to everyone, the points in flight still arrive. When a body throws (or
/// `on_result` throws on rank 0), no more work is handed out and, once every rank has
/// reported, every rank throws std::runtime_error with the first failure's message (naming
/// its rank). Returns on every rank when the loop is over.
DistributedForSummary DistributedFor(ProcessGroup& group, const Parallelism& parallelism,
                                     const std::vector<std::size_t>& order,
                                     const DistributedBody& body, const ResultSink& on_result,
                                     const std::atomic<bool>* cancel = nullptr);

/// The same for a body that computes its points in parts: `on_part` (rank 0) receives every
/// part a body emits, on any rank, before that point's result.
DistributedForSummary DistributedFor(ProcessGroup& group, const Parallelism& parallelism,
                                     const std::vector<std::size_t>& order, const PartedBody& body,
                                     const ResultSink& on_result, const PartSink& on_part,
                                     const std::atomic<bool>* cancel = nullptr);

}  // namespace design::parallel
