#pragma once
// Helpers shared by the tests that run shipped study files end to end: read an output file or
// CSV table, make a scratch folder, run a study file of the source tree with plots off.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "design/study/runner.h"
#include "design/study/study_kind.h"
#include "files_and_commands.h"

namespace design::testing {

/// A CSV table written by a study: `#` comment lines, a header, numbers ("nan", "inf" parse).
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// Index of the column `name`; a test failure (and 0) if there is none.
  std::size_t Column(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c] == name) return c;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

/// Reads a study's CSV table (empty if the file cannot be read).
inline Csv ReadCsv(const std::filesystem::path& path) {
  Csv t;
  std::istringstream is(ReadFile(path));
  std::string line;
  while (std::getline(is, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string cell;
    if (t.columns.empty()) {
      while (std::getline(ls, cell, ',')) t.columns.push_back(cell);
      continue;
    }
    std::vector<double> row;
    while (std::getline(ls, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    t.rows.push_back(row);
  }
  return t;
}

/// An empty folder `<temp>/<tag>_<pid>` (removed first if it exists).
inline std::filesystem::path ScratchDir(const std::string& tag) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (tag + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// `text` with `from` replaced by `to` (which must occur), written to `dir`/study.toml and
// validated: the refused key path and the message, or two empty strings when it validates.
inline std::pair<std::string, std::string> ValidationErrorOfEdit(const std::string& text,
                                                                 const std::string& from,
                                                                 const std::string& to,
                                                                 const std::filesystem::path& dir) {
  std::string s = text;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  std::filesystem::create_directories(dir);
  const std::filesystem::path f = dir / "study.toml";
  std::ofstream(f) << s;
  try {
    study::ValidateStudyFile(study::BuiltinStudies(), f.string());
  } catch (const study::StudyFileError& e) {
    return std::make_pair(e.key_path(), std::string(e.what()));
  }
  return std::make_pair(std::string(), std::string());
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
