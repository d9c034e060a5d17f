#pragma once
// Running a study file end to end: load and validate it (before any computation), run its kind,
// render plots, and write results.json. This is what `design run|validate|merge` call.

#include <atomic>
#include <string>
#include <vector>

#include "design/study/study_kind.h"

namespace design::study {

/// A validated study, ready to run.
struct ValidatedStudy {
  StudyInput input;
  std::string file;
  std::string kind;
  std::string title;
  std::unique_ptr<PreparedStudy> prepared;
};

/// Loads `path`, checks every key (unknown keys are errors) and prepares the study.
/// Throws StudyFileError / InputError with file, line, key and what is allowed.
ValidatedStudy ValidateStudyFile(const StudyRegistry& registry, const std::string& path);

/// Summary of a run.
struct RunReport {
  StudyStatus status;
  std::string results_json;  ///< path of results.json (written for complete runs)
  PlotReport plots;
  double wall_time_s{0};
};

/// Validates and runs `path` into options.output_dir.
RunReport RunStudyFile(const StudyRegistry& registry, const std::string& path,
                       const RunOptions& options, ProgressSink& progress,
                       const std::atomic<bool>* cancel = nullptr);

/// Joins the journals of shard output folders `shard_dirs` into options.output_dir and finishes
/// the study there without computing anything; fails if points are missing.
RunReport MergeShards(const StudyRegistry& registry, const std::string& path,
                      const std::vector<std::string>& shard_dirs, const RunOptions& options,
                      ProgressSink& progress);

}  // namespace design::study
