#pragma once
// Progress for people: a bar with rate and ETA on a terminal, plain periodic lines otherwise
// (CI logs, files), so long work always shows it is alive.

#include <chrono>
#include <cstdio>
#include <string>

#include "design/study/progress.h"

namespace design::cli {

class TerminalProgress final : public study::ProgressSink {
 public:
  /// Writes to `stream`; draws a bar when it is a terminal, else a line every `line_period_s`.
  explicit TerminalProgress(std::FILE* stream, double line_period_s = 10.0);
  void Start(const std::string& label, std::size_t total, std::size_t already_done) override;
  void Update(std::size_t done) override;
  void Finish() override;
  void Note(const std::string& message) override;

 private:
  void Draw(bool final_line);
  std::FILE* stream_;
  bool tty_;
  double line_period_s_;
  std::string label_;
  std::size_t total_{0}, start_done_{0}, done_{0};
  std::chrono::steady_clock::time_point t0_, last_draw_;
  bool active_{false};
};

}  // namespace design::cli
