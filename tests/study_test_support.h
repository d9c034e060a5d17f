#pragma once
// Helpers shared by the tests that run shipped study files end to end: read an output file,
// make a scratch folder, run a study file of the source tree with plots off.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "design/study/runner.h"
#include "design/study/study_kind.h"

namespace design::testing {

/// The whole content of a file ("" if it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream is(path);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

/// An empty folder `<temp>/<tag>_<pid>` (removed first if it exists).
inline std::filesystem::path ScratchDir(const std::string& tag) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (tag + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

/// Runs the study file at `relative_path` (from the source tree) into `out` on `threads`
/// threads, without plots and without progress output.
inline study::RunReport RunShippedStudy(const std::string& relative_path,
                                        const std::filesystem::path& out, int threads) {
  study::RunOptions options;
  options.output_dir = out.string();
  options.parallelism.num_threads = threads;
  options.plots.enabled = false;
  study::SilentProgress progress;
  return study::RunStudyFile(study::BuiltinStudies(),
                             std::string(DESIGN_SOURCE_DIR) + "/" + relative_path, options,
                             progress);
}

}  // namespace design::testing
