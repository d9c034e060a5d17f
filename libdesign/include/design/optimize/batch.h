#pragma once
// Parallel batch evaluation of many design points (a population, a grid, a Latin hypercube):
// one evaluator per thread, results stored by index so that they do not depend on the thread
// count (design/parallel/executor.h determinism contract).

#include <atomic>
#include <string>
#include <vector>

#include "design/optimize/history.h"
#include "design/optimize/problem.h"
#include "design/parallel/executor.h"

namespace design::optimize {

/// Outcome of one point of a batch.
struct BatchEntry {
  Evaluation evaluation;  ///< the values (empty vectors if it failed or was not run)
  bool ok{false};         ///< evaluated (or found in the cache) without an exception
  bool cached{false};     ///< found in the store's cache
  double seconds{0.0};    ///< evaluation wall time (s; the original time for a cache hit)
  std::string error;      ///< the exception's message if !ok
};

/// Outcome of a batch.
struct BatchResult {
  std::vector<BatchEntry> entries;  ///< one per input point, same order
  std::size_t evaluated{0};         ///< evaluator calls made (cache misses)
  std::size_t failed{0};            ///< entries with an exception (or not run)
  bool cancelled{false};            ///< an evaluator threw Cancelled or *cancel became true
  double wall_seconds{0.0};         ///< elapsed time of the whole batch (s)
};

/// Evaluates every point with `parallelism.num_threads` evaluators made by
/// problem.make_evaluator. Exceptions are caught per point (reported in its entry); a Cancelled
/// exception or `*cancel` stops the batch (remaining entries !ok, error "not evaluated").
/// `store` may be null. Throws InputError if the problem or parallelism is invalid or a point
/// has the wrong size.
BatchResult EvaluateBatch(const Problem& problem, const std::vector<DesignPoint>& points,
                          const parallel::Parallelism& parallelism,
                          EvaluationStore* store = nullptr,
                          const std::atomic<bool>* cancel = nullptr);

}  // namespace design::optimize
