#include "design/study/runner.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>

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

constexpr const char* kLockFile = ".design.lock";

// An exclusive flock on the output folder for the whole run: a second run (or a --resume, or a
// merge) into the same folder is refused instead of interleaving journal lines. The kernel
// drops the lock when the process ends, however it ends.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    const std::string path = (fs::path(dir) / kLockFile).string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      ::close(fd_);
      if (e == EWOULDBLOCK) {
        throw InputError("output folder " + dir +
                         " is in use by another design run (it holds the lock " + path +
                         "): wait for it to end, or choose another --out");
      }
      throw std::runtime_error("cannot lock " + path + ": " + std::strerror(e));
    }
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() { ::close(fd_); }

 private:
  int fd_{-1};
};

// Everything about the folder is checked before anything is written to it, then checked again
// under the lock (another run may have written between the two).
std::unique_ptr<FolderLock> PrepareOutputFolder(const RunOptions& options,
                                                const std::string& study_hash) {
  CheckOutputFolder(options.output_dir, study_hash, options.resume, kLockFile);
  auto lock = std::make_unique<FolderLock>(options.output_dir);
  CheckOutputFolder(options.output_dir, study_hash, options.resume, kLockFile);
  return lock;
}

RunReport RunValidated(ValidatedStudy& study, const RunOptions& options, ProgressSink& progress,
                       const std::atomic<bool>* cancel, bool locked = false) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), error);
  std::unique_ptr<FolderLock> lock;
  if (!locked) lock = PrepareOutputFolder(options, study.input.Hash());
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
  j["warnings"] = context.warnings();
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
  RunOptions into = options;
  into.resume = true;  // journals of this study in the output folder are replaced by the merge
  const std::unique_ptr<FolderLock> lock = PrepareOutputFolder(into, study.input.Hash());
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
  return RunValidated(study, finish, progress, nullptr, /*locked=*/true);
}

}  // namespace design::study
