#pragma once
// Progress of long work is reported through this interface, never printed by the library.

#include <cstddef>
#include <string>

namespace design::study {

/// Receives progress of long work. Calls come from one thread at a time.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// A new task of `total` units starts; `already_done` of them were recovered (resume).
  virtual void Start(const std::string& label, std::size_t total, std::size_t already_done) = 0;
  /// `done` units (including recovered ones) are finished.
  virtual void Update(std::size_t done) = 0;
  /// The task ended (complete or not).
  virtual void Finish() = 0;
  /// A one-line note for the user (e.g. "plots skipped: ...").
  virtual void Note(const std::string& message) = 0;
};

/// A sink that discards everything (library calls without a user watching).
class SilentProgress final : public ProgressSink {
 public:
  void Start(const std::string&, std::size_t, std::size_t) override {}
  void Update(std::size_t) override {}
  void Finish() override {}
  void Note(const std::string&) override {}
};

}  // namespace design::study
