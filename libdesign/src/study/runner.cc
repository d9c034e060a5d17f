#include "design/study/runner.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <set>

#include "design/core/version.h"
#include "design/study/sweep.h"

namespace design::study {

namespace fs = std::filesystem;

ValidatedStudy ValidateStudyFile(const StudyRegistry& registry, const std::string& path) {
  ValidatedStudy v{StudyInput::Load(path), path, "", "", nullptr};
  const Table root = v.input.Root();
  v.kind = root.Choice("kind", registry.names());
  v.title = root.String("title", "");
  root.String("description", "");
  v.prepared = registry.Find(v.kind)->Prepare(root);
  v.input.CheckAllKnown();
  return v;
}

namespace {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

RunReport RunValidated(ValidatedStudy& study, const RunOptions& options, ProgressSink& progress,
                       const std::atomic<bool>* cancel) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), error);
  const auto t0 = std::chrono::steady_clock::now();
  RunContext context(options, study.input.Hash(), &progress, cancel);
  RunReport report;
  report.status = study.prepared->Run(context);
  if (report.status.code == StudyStatus::Code::kComplete) {
    report.plots = RenderPlots(context.output(), options.plots);
    if (!report.plots.rendered) progress.Note(report.plots.message);
  }
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report.status.code != StudyStatus::Code::kComplete) return report;

  nlohmann::json j;
  j["program"] = {{"name", "design"},
                  {"version", Version()},
                  {"git_revision", GitRevision()},
                  {"instruction_sets", InstructionSets()}};
  j["study"] = {{"file", study.file},
                {"files", study.input.Files()},
                {"kind", study.kind},
                {"title", study.title},
                {"inputs_hash", study.input.Hash()}};
  j["inputs"] = {{"as_given", study.input.AsGiven()}, {"si", study.input.AsSI()}};
  j["run"] = {{"threads", options.parallelism.num_threads},
              {"resumed", options.resume},
              {"merged", options.no_compute},
              {"finished_utc", UtcNow()},
              {"wall_time_s", report.wall_time_s},
              {"status", report.status.message}};
  j["results"] = context.results();
  j["tables"] = context.output().tables();
  j["plots"] = {{"rendered", report.plots.rendered},
                {"files", report.plots.files},
                {"message", report.plots.message}};
  context.output().WriteJson("results.json", j);
  report.results_json = context.output().File("results.json");
  return report;
}

}  // namespace

RunReport RunStudyFile(const StudyRegistry& registry, const std::string& path,
                       const RunOptions& options, ProgressSink& progress,
                       const std::atomic<bool>* cancel) {
  ValidatedStudy study = ValidateStudyFile(registry, path);
  return RunValidated(study, options, progress, cancel);
}

RunReport MergeShards(const StudyRegistry& registry, const std::string& path,
                      const std::vector<std::string>& shard_dirs, const RunOptions& options,
                      ProgressSink& progress) {
  DESIGN_THROW_UNLESS(!shard_dirs.empty(), "merge: give the shard output folders to join");
  ValidatedStudy study = ValidateStudyFile(registry, path);
  std::set<std::string> names;
  for (const auto& dir : shard_dirs) {
    DESIGN_THROW_UNLESS(fs::is_directory(dir), "merge: " + dir + " is not a folder");
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("journal-", 0) == 0 && e.path().extension() == ".jsonl") names.insert(name);
    }
  }
  DESIGN_THROW_UNLESS(!names.empty(), "merge: the shard folders hold no journals");
  fs::create_directories(options.output_dir);
  for (const auto& name : names) {
    std::vector<std::string> files;
    for (const auto& dir : shard_dirs) {
      const fs::path p = fs::path(dir) / name;
      if (fs::exists(p)) files.push_back(p.string());
    }
    MergeJournals(files, study.input.Hash(), (fs::path(options.output_dir) / name).string());
  }
  RunOptions finish = options;
  finish.resume = true;
  finish.no_compute = true;
  finish.shard_index = 0;
  finish.shard_count = 1;
  return RunValidated(study, finish, progress, nullptr);
}

}  // namespace design::study
