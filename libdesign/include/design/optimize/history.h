#pragma once
// The evaluation store: a cache keyed on the exact design vector (bit pattern of every
// continuous and discrete value), optionally backed by a history file of JSON lines written as
// the run goes. A run that was interrupted resumes by replaying its history into the cache: a
// deterministic driver then requests the same points in the same order, finds the first k in the
// cache and only evaluates the rest.
//
// History format (one JSON object per line, UTF-8; doubles written with round-trip precision,
// NaN/∞ as null):
//   {"header":{"continuous":[names],"discrete":[names],"objectives":[names],"constraints":[names]}}
//   {"x":[...],"discrete":[...],"objectives":[...],"constraints":[...],"seconds":t}
//   ... (optional "objective_gradients"/"constraint_gradients": arrays of arrays)
// Evaluations that threw are not recorded (a resumed run retries them).

#include <cstddef>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "design/optimize/problem.h"

namespace design::optimize {

/// Where and how a run keeps its history.
struct HistoryOptions {
  /// JSON-lines file; empty: in-memory cache only.
  std::string path;
  /// If the file exists: true replays it into the cache and appends; false truncates it.
  bool resume{true};

  /// Always true (any path is accepted; open errors throw InputError at use).
  bool IsValid(std::string* error) const;
};

/// A cached evaluation.
struct CachedEvaluation {
  Evaluation evaluation;  ///< the values
  double seconds{0.0};    ///< wall time of the original evaluation (s)
  bool replayed{false};   ///< true if it came from a history file
};

/// Thread-safe evaluation cache with an append-only JSON-lines history.
class EvaluationStore {
 public:
  /// A store for `problem` (only names and sizes are used; the problem must outlive the store).
  /// Throws InputError if the history file cannot be opened or its header does not match.
  EvaluationStore(const Problem& problem, const HistoryOptions& options);
  ~EvaluationStore();
  EvaluationStore(const EvaluationStore&) = delete;
  EvaluationStore& operator=(const EvaluationStore&) = delete;

  /// Copies the cached evaluation of `point` into *out and returns true, or returns false.
  bool Lookup(const DesignPoint& point, CachedEvaluation* out) const;
  /// Inserts a new evaluation and appends it to the history (flushed). Returns false (and
  /// writes nothing) if the point was already present (two threads evaluated it concurrently).
  bool Insert(const DesignPoint& point, const Evaluation& evaluation, double seconds);

  /// Number of cached points.
  std::size_t size() const;
  /// Every cached evaluation with its point, in no particular order (to hand a store's contents
  /// to the other ranks of an MPI job, OptimizeOptions::processes).
  std::vector<std::pair<DesignPoint, CachedEvaluation>> Entries() const;
  /// Number of points replayed from the history file at construction.
  std::size_t replayed() const { return replayed_; }
  /// Called after each successful Insert with the number of points inserted so far (under the
  /// store's lock, so calls are serialised; from whichever thread inserted). For progress.
  void SetInsertHook(std::function<void(std::size_t inserted)> hook) { hook_ = std::move(hook); }

 private:
  const Problem& problem_;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, CachedEvaluation> cache_;
  std::ofstream history_;
  std::size_t replayed_{0};
  std::size_t inserted_{0};
  std::function<void(std::size_t)> hook_;
};

/// Evaluates `point` through the store: a cache hit returns the stored values (sets *cached);
/// a miss calls evaluator.Evaluate, checks the sizes against the problem (InputError if wrong),
/// times it and inserts it. Exceptions from the evaluator propagate (nothing is stored).
/// `store` may be null (no caching).
Evaluation EvaluateThroughStore(const Problem& problem, Evaluator& evaluator,
                                EvaluationStore* store, const DesignPoint& point,
                                bool* cached = nullptr, double* seconds = nullptr);

}  // namespace design::optimize
