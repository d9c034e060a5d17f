#include "design/parallel/executor.h"

#include <exception>
#include <mutex>
#include <thread>

namespace design::parallel {

Parallelism Parallelism::Max() {
  const unsigned n = std::thread::hardware_concurrency();
  return Parallelism{n == 0 ? 1 : static_cast<int>(n)};
}

bool Parallelism::IsValid(std::string* error) const {
  if (num_threads < 1 || num_threads > 1024) {
    if (error) *error = "num_threads = " + std::to_string(num_threads) + ": must be in [1, 1024]";
    return false;
  }
  return true;
}

ParallelForSummary ParallelForIndex(const Parallelism& parallelism, std::size_t count,
                                    const std::function<void(std::size_t, int)>& body,
                                    const std::atomic<bool>* cancel) {
  const int n_threads = parallelism.num_threads < 1 ? 1 : parallelism.num_threads;
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> completed{0};
  std::atomic<bool> stop{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  bool was_cancelled = false;
  std::mutex cancel_mutex;

  auto worker = [&](int thread) {
    for (;;) {
      if (stop.load(std::memory_order_relaxed)) return;
      if (cancel && cancel->load(std::memory_order_relaxed)) {
        std::lock_guard<std::mutex> lock(cancel_mutex);
        was_cancelled = true;
        return;
      }
      const std::size_t index = next.fetch_add(1, std::memory_order_relaxed);
      if (index >= count) return;
      try {
        body(index, thread);
        completed.fetch_add(1, std::memory_order_relaxed);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        stop.store(true);
        return;
      }
    }
  };

  if (n_threads == 1) {
    worker(0);
  } else {
    std::vector<std::thread> threads;
    threads.reserve(static_cast<std::size_t>(n_threads));
    for (int t = 0; t < n_threads; ++t) threads.emplace_back(worker, t);
    for (auto& t : threads) t.join();
  }
  if (first_error) std::rethrow_exception(first_error);
  ParallelForSummary summary;
  summary.completed = completed.load();
  summary.cancelled = was_cancelled;
  return summary;
}

}  // namespace design::parallel
