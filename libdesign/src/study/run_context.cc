#include "design/study/run_context.h"

namespace design::study {

bool RunOptions::IsValid(std::string* error) const {
  if (!parallelism.IsValid(error)) return false;
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    if (error) {
      *error = "shard " + std::to_string(shard_index) + "/" + std::to_string(shard_count) +
               ": need 0 <= i < N";
    }
    return false;
  }
  if (output_dir.empty()) {
    if (error) *error = "output folder must not be empty";
    return false;
  }
  return true;
}

RunContext::RunContext(RunOptions options, std::string study_hash, ProgressSink* progress,
                       const std::atomic<bool>* cancel)
    : options_(std::move(options)),
      study_hash_(std::move(study_hash)),
      output_(options_.output_dir),
      progress_(progress),
      cancel_(cancel) {}

void RunContext::Warn(const std::string& code, const std::string& message) {
  warnings_.push_back({{"code", code}, {"message", message}});
  progress_->Note("WARNING: " + message);
}

}  // namespace design::study
