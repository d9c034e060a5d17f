#include "terminal_progress.h"

#include <unistd.h>

#include <algorithm>

namespace design::cli {

namespace {
std::string Duration(double s) {
  char buf[32];
  if (s < 0 || s > 1e7) return "--:--";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
  }
  return buf;
}
}  // namespace

TerminalProgress::TerminalProgress(std::FILE* stream, double line_period_s)
    : stream_(stream), tty_(isatty(fileno(stream)) != 0), line_period_s_(line_period_s) {}

void TerminalProgress::Start(const std::string& label, std::size_t total,
                             std::size_t already_done) {
  label_ = label;
  total_ = total;
  start_done_ = done_ = already_done;
  t0_ = last_draw_ = std::chrono::steady_clock::now();
  active_ = true;
  if (already_done > 0) {
    std::fprintf(stream_, "%s: resuming, %zu of %zu points already in the journal\n", label.c_str(),
                 already_done, total);
  }
  if (!tty_)
    std::fprintf(stream_, "%s: %zu points to compute\n", label.c_str(), total - already_done);
  std::fflush(stream_);
}

void TerminalProgress::Update(std::size_t done) {
  done_ = done;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if ((tty_ && since > 0.1) || (!tty_ && since > line_period_s_)) {
    last_draw_ = now;
    Draw(false);
  }
}

void TerminalProgress::Draw(bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const std::size_t new_done = done_ - start_done_;
  const double rate = elapsed > 0 ? static_cast<double>(new_done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : -1.0;
  const double frac = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  if (tty_) {
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(std::clamp(filled, 0, width)), '#');
    bar.resize(width, '.');
    std::fprintf(stream_, "\r%s [%s] %zu/%zu %5.1f%%  %.3g pts/s  elapsed %s  ETA %s\x1b[K",
                 label_.c_str(), bar.c_str(), done_, total_, 100 * frac, rate,
                 Duration(elapsed).c_str(), final_line ? "00:00" : Duration(eta).c_str());
    if (final_line) std::fputc('\n', stream_);
  } else {
    std::fprintf(stream_, "%s: %zu/%zu (%.1f%%), %.3g points/s, elapsed %s, ETA %s\n",
                 label_.c_str(), done_, total_, 100 * frac, rate, Duration(elapsed).c_str(),
                 final_line ? "00:00" : Duration(eta).c_str());
  }
  std::fflush(stream_);
}

void TerminalProgress::Finish() {
  if (!active_) return;
  Draw(true);
  active_ = false;
}

void TerminalProgress::Note(const std::string& message) {
  std::fprintf(stream_, "%s\n", message.c_str());
  std::fflush(stream_);
}

}  // namespace design::cli
