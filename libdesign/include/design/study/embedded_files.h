#pragma once
// Shipped study files compiled into the library, so that a built-in model is the shipped file
// itself rather than a second definition in C++: the Configuration I driveline of a study that
// gives no [driveline] segments is studies/drivelines/ah64_config1_ncv.toml (which includes
// ah64_config1.toml), read by the same readers as any study file
// (design/study/configuration_one.h).
// The files are embedded at build time (cmake/EmbedStudyFiles.cmake): editing a shipped
// driveline file and rebuilding changes the built-in model with it.

#include <string_view>
#include <vector>

namespace design::study {

/// One compiled-in file: its path relative to the source tree (e.g.
/// "studies/drivelines/ah64_config1.toml") and its text.
struct EmbeddedFile {
  std::string_view path;
  std::string_view text;
};

/// Every compiled-in study file (constant data).
std::vector<EmbeddedFile> EmbeddedStudyFiles();

}  // namespace design::study
