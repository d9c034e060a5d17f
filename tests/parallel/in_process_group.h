#pragma once
// A ProcessGroup whose ranks are threads of one process: the distributed loop and the sweep
// engine's MPI path tested without MPI (and without mpirun), with MPI's message order (a
// sender's messages arrive in the order sent; a receive with a tag takes the first of them).

#include <cstdlib>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "design/parallel/process_group.h"

namespace design::testing {

class InProcessHub {
 public:
  explicit InProcessHub(int size) : boxes_(static_cast<std::size_t>(size)) {}
  int size() const { return static_cast<int>(boxes_.size()); }
  void Post(int to, int from, int tag, const std::string& bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    boxes_[static_cast<std::size_t>(to)].push_back({from, tag, bytes});
  }
  bool Take(int rank, int tag, int* from, int* tag_received, std::string* bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& box = boxes_[static_cast<std::size_t>(rank)];
    for (auto it = box.begin(); it != box.end(); ++it) {
      if (tag >= 0 && it->tag != tag) continue;
      if (from) *from = it->from;
      if (tag_received) *tag_received = it->tag;
      *bytes = it->bytes;
      box.erase(it);
      return true;
    }
    return false;
  }
  /// Messages nobody received (a loop that leaves one behind corrupts the next).
  std::size_t Pending() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (const auto& b : boxes_) n += b.size();
    return n;
  }

 private:
  struct Message {
    int from;
    int tag;
    std::string bytes;
  };
  std::mutex mutex_;
  std::vector<std::deque<Message>> boxes_;
};

class InProcessRank final : public parallel::ProcessGroup {
 public:
  InProcessRank(InProcessHub* hub, int rank) : hub_(hub), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return hub_->size(); }
  std::string backend() const override { return "in-process"; }
  void Send(int to, int tag, const std::string& bytes) override {
    hub_->Post(to, rank_, tag, bytes);
  }
  bool TryReceive(int tag, int* from, int* tag_received, std::string* bytes) override {
    return hub_->Take(rank_, tag, from, tag_received, bytes);
  }
  [[noreturn]] void Abort(int) override { std::abort(); }

 private:
  InProcessHub* hub_;
  int rank_;
};

}  // namespace design::testing
