#include "design/optimize/batch.h"

#include <chrono>

#include "design/core/error.h"
#include "internal.h"

namespace design::optimize {

namespace internal {

EvaluatorPool::EvaluatorPool(const Problem& problem, int num_threads)
    : problem_(problem), evaluators_(static_cast<std::size_t>(num_threads < 1 ? 1 : num_threads)) {}

Evaluator& EvaluatorPool::Get(int thread) {
  auto& slot = evaluators_[static_cast<std::size_t>(thread)];
  if (!slot) {
    slot = problem_.make_evaluator();
    DESIGN_THROW_UNLESS(slot != nullptr, "Problem.make_evaluator returned no evaluator");
  }
  return *slot;
}

}  // namespace internal

BatchResult EvaluateBatch(const Problem& problem, const std::vector<DesignPoint>& points,
                          const parallel::Parallelism& parallelism, EvaluationStore* store,
                          const std::atomic<bool>* cancel) {
  std::string why;
  DESIGN_THROW_UNLESS(problem.IsValid(&why), "Problem." + why);
  DESIGN_THROW_UNLESS(parallelism.IsValid(&why), "Parallelism." + why);
  for (std::size_t i = 0; i < points.size(); ++i) {
    DESIGN_THROW_UNLESS(points[i].continuous.size() == problem.space.num_continuous() &&
                            points[i].discrete.size() == problem.space.discrete.size(),
                        "EvaluateBatch: points[" + std::to_string(i) + "] has the wrong size");
  }
  const auto t0 = std::chrono::steady_clock::now();
  BatchResult result;
  result.entries.resize(points.size());
  for (auto& e : result.entries) e.error = "not evaluated";
  internal::EvaluatorPool pool(problem, parallelism.num_threads);
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> evaluated{0};
  parallel::ParallelForIndex(
      parallelism, points.size(),
      [&](std::size_t index, int thread) {
        BatchEntry& entry = result.entries[index];
        if (cancel && cancel->load()) {
          stop.store(true);
          return;
        }
        try {
          bool cached = false;
          entry.evaluation = EvaluateThroughStore(problem, pool.Get(thread), store, points[index],
                                                  &cached, &entry.seconds);
          entry.cached = cached;
          entry.ok = true;
          entry.error.clear();
          if (!cached) evaluated.fetch_add(1);
        } catch (const Cancelled& e) {
          entry.error = std::string("cancelled: ") + e.what();
          stop.store(true);
        } catch (const std::exception& e) {
          entry.error = e.what();
        } catch (...) {
          entry.error = "unknown exception";
        }
      },
      &stop);
  result.evaluated = evaluated.load();
  for (const auto& e : result.entries) result.failed += e.ok ? 0 : 1;
  result.cancelled = stop.load();
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace design::optimize
