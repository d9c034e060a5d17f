#pragma once
// The explicit parallel executor. There is no hidden thread pool: every parallel algorithm of
// the toolkit takes a `Parallelism` argument, and work is spread over exactly that many threads
// for the duration of the call (Drake's SolveInParallel pattern).
//
// Determinism contract: the body is called once per index, with a workspace owned by the calling
// thread. If the body's result depends only on its index (the workspace being scratch memory),
// the results are bit-identical for any thread count; the order of calls is not.

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace design::parallel {

/// How many threads a parallel call may use.
struct Parallelism {
  /// Number of worker threads (≥ 1). 1 runs on the calling thread.
  int num_threads{1};

  /// All hardware threads of the machine.
  static Parallelism Max();
  /// Exactly one thread, on the caller.
  static Parallelism None() { return Parallelism{1}; }

  bool IsValid(std::string* error) const;
};

/// Outcome of a ParallelFor.
struct ParallelForSummary {
  std::size_t completed{0};  ///< bodies that ran to completion
  bool cancelled{false};     ///< the cancel flag stopped the loop early
};

/// Type-erased core: calls body(index, thread_id) for every index in [0, count) in increasing
/// order of claim (an atomic counter), on `parallelism.num_threads` threads. Stops claiming new
/// indices when `cancel` becomes true (if given) or when a body throws; rethrows the first
/// exception after all threads joined.
ParallelForSummary ParallelForIndex(const Parallelism& parallelism, std::size_t count,
                                    const std::function<void(std::size_t index, int thread)>& body,
                                    const std::atomic<bool>* cancel = nullptr);

/// ParallelFor with one workspace per thread, made by `make_workspace()` on that thread before
/// its first body call (Pinocchio's one-Data-per-thread pattern).
template <typename Workspace, typename MakeWorkspace, typename Body>
ParallelForSummary ParallelFor(const Parallelism& parallelism, std::size_t count,
                               MakeWorkspace&& make_workspace, Body&& body,
                               const std::atomic<bool>* cancel = nullptr) {
  const int n = parallelism.num_threads < 1 ? 1 : parallelism.num_threads;
  std::vector<std::unique_ptr<Workspace>> workspaces(static_cast<std::size_t>(n));
  return ParallelForIndex(
      parallelism, count,
      [&](std::size_t index, int thread) {
        auto& ws = workspaces[static_cast<std::size_t>(thread)];
        if (!ws) ws = std::make_unique<Workspace>(make_workspace());
        body(index, *ws);
      },
      cancel);
}

}  // namespace design::parallel
