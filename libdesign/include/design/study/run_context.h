#pragma once
// Everything a study kind's Run() is given: where to write, how many threads, whether to
// resume, which shard of its grids to compute, where to report progress, when to stop.

#include <atomic>
#include <nlohmann/json.hpp>
#include <string>

#include "design/parallel/executor.h"
#include "design/parallel/process_group.h"
#include "design/study/output.h"
#include "design/study/progress.h"

namespace design::study {

/// How a study is run (from the command line).
struct RunOptions {
  /// Output folder.
  std::string output_dir{"out"};
  /// Threads for grid evaluations.
  parallel::Parallelism parallelism{};
  /// Continue the journals already in output_dir instead of refusing to touch them.
  bool resume{false};
  /// This run computes grid points with index % shard_count == shard_index.
  int shard_index{0};
  int shard_count{1};
  /// Compute nothing: every grid point must already be in the journals (used by `merge`).
  bool no_compute{false};
  PlotOptions plots{};
  /// Compute the points of a sweep that has a cost model largest cost first (SweepSpec::
  /// relative_cost); false: in index order, as a sweep without one. Results are the same
  /// either way; the order decides how well the last points spread over threads and ranks.
  bool cost_order{true};
  /// The processes of an MPI job that run this study together (not owned; opened once by the
  /// program, design/parallel/process_group.h). Null, or a group of one: this process alone.
  /// Every rank runs the whole study; its sweeps are shared out point by point (sweep.h) and
  /// only rank 0 writes the output folder.
  parallel::ProcessGroup* processes{nullptr};

  bool IsValid(std::string* error) const;
};

/// Per-run state handed to PreparedStudy::Run.
class RunContext {
 public:
  RunContext(RunOptions options, std::string study_hash, ProgressSink* progress,
             const std::atomic<bool>* cancel);

  const RunOptions& options() const { return options_; }
  OutputDirectory& output() { return output_; }
  const OutputDirectory& output() const { return output_; }
  ProgressSink& progress() { return *progress_; }
  /// Set (by a signal handler, a GUI, a test) to ask long work to stop at the next point.
  const std::atomic<bool>* cancel() const { return cancel_; }
  bool cancelled() const { return cancel_ && cancel_->load(); }
  /// Hash of the study's inputs; journals written under another hash are refused on resume.
  const std::string& study_hash() const { return study_hash_; }
  /// The study's headline results, written under "results" in results.json.
  nlohmann::json& results() { return results_; }
  /// Records something a result would otherwise pass unflagged (a design beyond a capacity, a
  /// peak at the end of its grid, an optimum on a bound): listed under "warnings" in every
  /// results.json as {code, message}, and printed as a note. `code` is a stable identifier
  /// ("force_capacity"), `message` one line for the user.
  void Warn(const std::string& code, const std::string& message);
  /// The warnings so far (an array, empty if none).
  const nlohmann::json& warnings() const { return warnings_; }
  /// How each sweep's points were shared out: one {sweep, computed, ranks, threads, busy_s[],
  /// points[], chunks[]} per sweep that computed something, for the "run" part of results.json
  /// (timings, so never in the result tables).
  nlohmann::json& schedule() { return schedule_; }
  const nlohmann::json& schedule() const { return schedule_; }

 private:
  RunOptions options_;
  std::string study_hash_;
  OutputDirectory output_;
  ProgressSink* progress_;
  const std::atomic<bool>* cancel_;
  nlohmann::json results_ = nlohmann::json::object();
  nlohmann::json warnings_ = nlohmann::json::array();
  nlohmann::json schedule_ = nlohmann::json::array();
};

}  // namespace design::study
