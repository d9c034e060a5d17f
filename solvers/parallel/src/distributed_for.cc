#include "design/parallel/distributed_for.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace design::parallel {

namespace {

// Message tags of the loop. A rank's messages arrive in the order it sent them (MPI's
// non-overtaking rule), so its kDone comes after all of its kResult.
enum Tag : int {
  kRequest = 101,  // rank -> 0: [wanted count]
  kWork = 102,     // 0 -> rank: [indices...]; empty = nothing more for you
  kResult = 103,   // rank -> 0: [index, values...]
  kFailure = 104,  // rank -> 0: the message of a body that threw
  kCancel = 105,   // rank -> 0: this rank was asked to stop
  kDone = 106,     // rank -> 0: [busy seconds, CPU seconds, points]; the rank's last message
  kOutcome = 107,  // 0 -> all: "" or the first failure
  kPart = 108,     // rank -> 0: [index, key, values...], before the point's kResult
};

// Plain bytes of trivially copyable values: the ranks run the same program on the same kind of
// machine (doubles travel bit for bit, which is what byte-identical results need).
template <typename T>
void Put(std::string* s, T value) {
  char buf[sizeof(T)];
  std::memcpy(buf, &value, sizeof(T));
  s->append(buf, sizeof(T));
}

template <typename T>
T Get(const std::string& s, std::size_t* pos) {
  if (*pos + sizeof(T) > s.size()) throw std::runtime_error("distributed loop: a short message");
  T value;
  std::memcpy(&value, s.data() + *pos, sizeof(T));
  *pos += sizeof(T);
  return value;
}

// A point's result, or (part) one part of a point computed in parts.
struct PointResult {
  std::size_t index{0};
  std::vector<double> values;
  bool part{false};
  std::uint64_t key{0};  // of a part
};

std::string EncodeResult(const PointResult& r) {
  std::string s;
  Put<std::uint64_t>(&s, r.index);
  if (r.part) Put<std::uint64_t>(&s, r.key);
  for (double v : r.values) Put(&s, v);
  return s;
}

PointResult DecodeResult(const std::string& s, bool part) {
  PointResult r;
  std::size_t pos = 0;
  r.index = static_cast<std::size_t>(Get<std::uint64_t>(s, &pos));
  r.part = part;
  if (part) r.key = Get<std::uint64_t>(s, &pos);
  while (pos < s.size()) r.values.push_back(Get<double>(s, &pos));
  return r;
}

void SendResult(ProcessGroup& group, const PointResult& r) {
  group.Send(0, r.part ? kPart : kResult, EncodeResult(r));
}

// CPU seconds of the calling thread.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The computing side of one rank: `threads` workers taking indices from a local queue and
// leaving results for the rank's talking thread (which alone calls MPI).
class LocalPool {
 public:
  LocalPool(int threads, const PartedBody& body) : body_(body), running_(threads) {
    for (int t = 0; t < threads; ++t) workers_.emplace_back([this, t] { Work(t); });
  }
  LocalPool(const LocalPool&) = delete;
  LocalPool& operator=(const LocalPool&) = delete;
  ~LocalPool() {
    Close();
    for (auto& w : workers_) w.join();
  }

  void Add(const std::vector<std::size_t>& indices) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.insert(queue_.end(), indices.begin(), indices.end());
    }
    work_cv_.notify_all();
  }
  // No more indices: the workers finish the queue and end.
  void Close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    work_cv_.notify_all();
  }
  std::size_t Queued() {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
  }
  std::vector<PointResult> TakeResults() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<PointResult> out;
    out.swap(results_);
    return out;
  }
  // The first failure of a body ("" if none).
  std::string Failure() {
    std::lock_guard<std::mutex> lock(mutex_);
    return failure_;
  }
  // Every worker has ended (closed and drained, or failed).
  bool Finished() {
    std::lock_guard<std::mutex> lock(mutex_);
    return running_ == 0;
  }
  // Sleeps until a result is ready or `timeout` passes.
  void Wait(std::chrono::microseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    event_cv_.wait_for(lock, timeout, [this] { return !results_.empty() || running_ == 0; });
  }
  double busy_s() {
    std::lock_guard<std::mutex> lock(mutex_);
    return busy_s_;
  }
  double cpu_s() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cpu_s_;
  }
  std::size_t points() {
    std::lock_guard<std::mutex> lock(mutex_);
    return points_;
  }

 private:
  void Work(int thread) {
    for (;;) {
      std::size_t index = 0;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        work_cv_.wait(lock, [this] { return !queue_.empty() || closed_ || !failure_.empty(); });
        if (!failure_.empty() || queue_.empty()) break;
        index = queue_.front();
        queue_.pop_front();
      }
      const auto t0 = std::chrono::steady_clock::now();
      const double cpu0 = ThreadCpuSeconds();
      PointResult r{index, {}};
      std::string failure;
      bool abandoned = false;
      const PartEmitter emit = [this, index](std::uint64_t key, std::vector<double>&& values) {
        std::lock_guard<std::mutex> lock(mutex_);
        results_.push_back({index, std::move(values), true, key});
        event_cv_.notify_one();
      };
      try {
        r.values = body_(index, thread, emit);
      } catch (const PointAbandoned&) {
        abandoned = true;
      } catch (const std::exception& e) {
        failure = e.what();
      } catch (...) {
        failure = "unknown exception";
      }
      const double dt =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = ThreadCpuSeconds() - cpu0;
      std::lock_guard<std::mutex> lock(mutex_);
      busy_s_ += dt;
      cpu_s_ += cpu;
      if (!failure.empty()) {
        if (failure_.empty()) failure_ = failure;
        work_cv_.notify_all();
        break;
      }
      if (abandoned) continue;
      ++points_;
      results_.push_back(std::move(r));
      event_cv_.notify_one();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    --running_;
    event_cv_.notify_all();
  }

  const PartedBody& body_;
  std::mutex mutex_;
  std::condition_variable work_cv_, event_cv_;
  std::deque<std::size_t> queue_;
  std::vector<PointResult> results_;
  std::string failure_;
  bool closed_{false};
  int running_;  // workers not yet ended
  double busy_s_{0};
  double cpu_s_{0};
  std::size_t points_{0};
  std::vector<std::thread> workers_;
};

constexpr auto kPoll = std::chrono::microseconds(1000);

void ThrowIfFailed(ProcessGroup& group, std::string outcome) {
  Broadcast(group, 0, kOutcome, &outcome);
  if (!outcome.empty()) throw std::runtime_error(outcome);
}

DistributedForSummary RunRoot(ProcessGroup& group, int threads,
                              const std::vector<std::size_t>& order, const PartedBody& body,
                              const ResultSink& on_result, const PartSink& on_part,
                              const std::atomic<bool>* cancel) {
  const int ranks = group.size();
  DistributedForSummary summary;
  summary.busy_s.assign(static_cast<std::size_t>(ranks), 0.0);
  summary.cpu_s.assign(static_cast<std::size_t>(ranks), 0.0);
  summary.points.assign(static_cast<std::size_t>(ranks), 0);
  summary.chunks.assign(static_cast<std::size_t>(ranks), 0);
  std::size_t next = 0;
  bool stop = false;
  std::string failure;
  bool sink_failed = false;
  auto take = [&](std::size_t want) {
    std::vector<std::size_t> chunk;
    if (stop || next >= order.size()) return chunk;
    const std::size_t remaining = order.size() - next;
    std::size_t size = remaining / (2 * static_cast<std::size_t>(ranks * threads));
    size = std::clamp<std::size_t>(size, 1, std::max<std::size_t>(want, 1));
    size = std::min(size, remaining);
    chunk.assign(order.begin() + static_cast<std::ptrdiff_t>(next),
                 order.begin() + static_cast<std::ptrdiff_t>(next + size));
    next += size;
    return chunk;
  };
  auto deliver = [&](PointResult&& r) {
    // Results computed before another rank failed are still kept (journalled): a resume
    // then loses nothing. After the sink itself failed (a full disk) nothing more is taken.
    if (sink_failed) return;
    try {
      if (r.part) {
        on_part(r.index, r.key, std::move(r.values));
        return;
      }
      on_result(r.index, std::move(r.values));
      ++summary.completed;
    } catch (const std::exception& e) {
      if (failure.empty()) failure = std::string("rank 0: ") + e.what();
      sink_failed = true;
      stop = true;
    }
  };

  LocalPool pool(threads, body);
  bool local_closed = false;
  int done = 0;
  for (;;) {
    if (cancel && cancel->load(std::memory_order_relaxed) && !stop) {
      stop = true;
      summary.cancelled = true;
    }
    if (!local_closed) {
      const std::size_t queued = pool.Queued();
      if (stop) {
        pool.Close();
        local_closed = true;
      } else if (queued < static_cast<std::size_t>(threads)) {
        const std::vector<std::size_t> chunk = take(2 * static_cast<std::size_t>(threads) - queued);
        if (chunk.empty()) {
          pool.Close();
          local_closed = true;
        } else {
          pool.Add(chunk);
          ++summary.chunks[0];
        }
      }
    }
    for (PointResult& r : pool.TakeResults()) deliver(std::move(r));
    if (const std::string f = pool.Failure(); !f.empty() && failure.empty()) {
      failure = "rank 0: " + f;
      stop = true;
    }
    int from = -1, tag = -1;
    std::string msg;
    while (group.TryReceive(-1, &from, &tag, &msg)) {
      const auto r = static_cast<std::size_t>(from);
      std::size_t pos = 0;
      switch (tag) {
        case kRequest: {
          const std::vector<std::size_t> chunk =
              take(static_cast<std::size_t>(Get<std::uint64_t>(msg, &pos)));
          std::string reply;
          for (std::size_t i : chunk) Put<std::uint64_t>(&reply, i);
          group.Send(from, kWork, reply);
          if (!chunk.empty()) ++summary.chunks[r];
          break;
        }
        case kResult:
        case kPart:
          deliver(DecodeResult(msg, tag == kPart));
          break;
        case kFailure:
          if (failure.empty()) failure = "rank " + std::to_string(from) + ": " + msg;
          stop = true;
          break;
        case kCancel:
          if (!stop) summary.cancelled = true;
          stop = true;
          break;
        case kDone:
          summary.busy_s[r] = Get<double>(msg, &pos);
          summary.cpu_s[r] = Get<double>(msg, &pos);
          summary.points[r] = static_cast<std::size_t>(Get<std::uint64_t>(msg, &pos));
          ++done;
          break;
        default:
          failure = "rank 0: unexpected message tag " + std::to_string(tag) + " from rank " +
                    std::to_string(from) + " (the ranks are not running the same sweep)";
          stop = true;
      }
    }
    if (local_closed && pool.Finished() && done == ranks - 1) break;
    pool.Wait(kPoll);
  }
  for (PointResult& r : pool.TakeResults()) deliver(std::move(r));
  summary.busy_s[0] = pool.busy_s();
  summary.cpu_s[0] = pool.cpu_s();
  summary.points[0] = pool.points();
  ThrowIfFailed(group, failure);
  return summary;
}

DistributedForSummary RunWorker(ProcessGroup& group, int threads, const PartedBody& body,
                                const std::atomic<bool>* cancel) {
  LocalPool pool(threads, body);
  bool asked = false, closed = false, reported = false;
  for (;;) {
    for (const PointResult& r : pool.TakeResults()) SendResult(group, r);
    if (const std::string f = pool.Failure(); !f.empty() && !reported) {
      group.Send(0, kFailure, f);
      reported = true;
      closed = true;
      pool.Close();
    }
    if (!closed && cancel && cancel->load(std::memory_order_relaxed)) {
      group.Send(0, kCancel, {});
      closed = true;
      pool.Close();
    }
    const std::size_t queued = pool.Queued();
    if (!closed && !asked && queued < static_cast<std::size_t>(threads)) {
      std::string want;
      Put<std::uint64_t>(&want, 2 * static_cast<std::size_t>(threads) - queued);
      group.Send(0, kRequest, want);
      asked = true;
    }
    std::string msg;
    while (asked && group.TryReceive(kWork, nullptr, nullptr, &msg)) {
      asked = false;
      if (msg.empty()) {
        closed = true;
        pool.Close();
      } else if (!closed) {
        std::vector<std::size_t> chunk;
        std::size_t pos = 0;
        while (pos < msg.size())
          chunk.push_back(static_cast<std::size_t>(Get<std::uint64_t>(msg, &pos)));
        pool.Add(chunk);
      }
      // Work that arrives after this rank stopped is dropped: rank 0 sees its points missing
      // and the journal does not have them (a --resume computes them).
    }
    // Leave only with no reply outstanding: a late kWork would be read by the next loop.
    if (closed && !asked && pool.Finished()) break;
    pool.Wait(kPoll);
  }
  for (const PointResult& r : pool.TakeResults()) SendResult(group, r);
  std::string done;
  Put(&done, pool.busy_s());
  Put(&done, pool.cpu_s());
  Put<std::uint64_t>(&done, pool.points());
  group.Send(0, kDone, done);
  DistributedForSummary summary;
  summary.cancelled = cancel && cancel->load();
  ThrowIfFailed(group, {});
  return summary;
}

}  // namespace

DistributedForSummary DistributedFor(ProcessGroup& group, const Parallelism& parallelism,
                                     const std::vector<std::size_t>& order, const PartedBody& body,
                                     const ResultSink& on_result, const PartSink& on_part,
                                     const std::atomic<bool>* cancel) {
  const int threads = parallelism.num_threads < 1 ? 1 : parallelism.num_threads;
  if (group.rank() == 0) return RunRoot(group, threads, order, body, on_result, on_part, cancel);
  return RunWorker(group, threads, body, cancel);
}

DistributedForSummary DistributedFor(ProcessGroup& group, const Parallelism& parallelism,
                                     const std::vector<std::size_t>& order,
                                     const DistributedBody& body, const ResultSink& on_result,
                                     const std::atomic<bool>* cancel) {
  const PartedBody whole = [&body](std::size_t index, int thread, const PartEmitter&) {
    return body(index, thread);
  };
  const PartSink no_parts = [](std::size_t, std::uint64_t, std::vector<double>&&) {};
  return DistributedFor(group, parallelism, order, whole, on_result, no_parts, cancel);
}

}  // namespace design::parallel
