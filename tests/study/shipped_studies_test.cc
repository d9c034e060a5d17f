// Every study file shipped under studies/ passes `design validate` (read, every key known and in
// range, inputs prepared), so a file named in the README or in another file's header cannot rot
// unnoticed. Driveline parameter files (studies/drivelines/) and include-only driveline files
// (driveline_*.toml) are not studies; they are checked where they are included.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "design/study/runner.h"
#include "design/study/study_kind.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

TEST(ShippedStudies, EveryStudyFileValidates) {
  const StudyRegistry registry = BuiltinStudies();
  const fs::path root = fs::path(DESIGN_SOURCE_DIR) / "studies";
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const fs::path& p = entry.path();
    if (p.extension() != ".toml") continue;
    if (p.parent_path().filename() == "drivelines") continue;
    if (p.filename().string().rfind("driveline_", 0) == 0) continue;
    files.push_back(p);
  }
  std::sort(files.begin(), files.end());
  // The folders that hold the studies the README and docs name.
  EXPECT_GE(files.size(), 29u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    EXPECT_NO_THROW(ValidateStudyFile(registry, f.string()));
  }
}

}  // namespace
}  // namespace design::study
