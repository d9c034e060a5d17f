#pragma once
// Running a study file end to end: load and validate it (before any computation), run its kind,
// render plots, and write results.json. This is what `design run|validate|merge|keys` call.

#include <atomic>
#include <string>
#include <vector>

#include "design/study/key_recorder.h"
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
/// Throws StudyFileError / InputError with file, line, key and what is allowed. A `recorder`
/// hears every key the reader asks for (key_recorder.h).
ValidatedStudy ValidateStudyFile(const StudyRegistry& registry, const std::string& path,
                                 KeyRecorder* recorder = nullptr);

/// The keys a study kind reads, heard from its reader validating study files of that kind.
struct KindKeys {
  std::string kind;
  std::string folder;               ///< the folder searched
  std::vector<std::string> files;   ///< the studies read, relative to `folder`
  std::vector<std::string> failed;  ///< "message" of each study of the kind that did not validate
  std::vector<KeyEntry> keys;       ///< tables in path order, keys in the order first read
  /// What `design keys KIND` prints: one group per table, a row per key (type, unit, default or
  /// "required", allowed range or choices, how many of the files set it), and what may be missing.
  std::string Report() const;
};

/// Runs the reader of `kind` over every study file of that kind (`kind = "..."`, includes
/// merged) under `studies_dir` and returns the union of the keys it read. A key the reader reads
/// only on a path none of the files takes is missing (the report says so). Throws InputError for
/// a kind not in `registry` (the message lists the kinds) or a folder without a study of it.
KindKeys ReadKindKeys(const StudyRegistry& registry, const std::string& kind,
                      const std::string& studies_dir);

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
