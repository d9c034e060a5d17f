#include "design/study/runner.h"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "design/core/version.h"
#include "design/study/sweep.h"
#include "replicated.h"

namespace design::study {

namespace fs = std::filesystem;

ValidatedStudy ValidateStudyFile(const StudyRegistry& registry, const std::string& path,
                                 KeyRecorder* recorder) {
  ValidatedStudy v{StudyInput::Load(path), path, "", "", nullptr};
  v.input.AttachRecorder(recorder);
  const Table root = v.input.Root();
  v.kind = root.Choice("kind", registry.names());
  v.title = root.String("title", "");
  root.String("description", "");
  v.prepared = registry.Find(v.kind)->Prepare(root);
  v.input.CheckAllKnown();
  v.input.AttachRecorder(nullptr);  // the recorder need not outlive the study
  return v;
}

KindKeys ReadKindKeys(const StudyRegistry& registry, const std::string& kind,
                      const std::string& studies_dir) {
  if (registry.Find(kind) == nullptr) {
    std::string kinds;
    for (const auto& name : registry.names()) kinds += (kinds.empty() ? "" : ", ") + name;
    throw InputError("unknown study kind \"" + kind + "\"; the kinds are: " + kinds);
  }
  std::error_code ec;
  if (!fs::is_directory(studies_dir, ec)) {
    throw InputError("cannot find the shipped studies: " + studies_dir + " is not a folder");
  }
  std::vector<fs::path> candidates;
  for (auto it = fs::recursive_directory_iterator(studies_dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    // Driveline parameter files (drivelines/, driveline_*.toml) are included by studies, not
    // studies themselves, even where they state the kind (as ShippedStudies skips them).
    const fs::path& p = it->path();
    if (p.extension() != ".toml" || !it->is_regular_file(ec)) continue;
    if (p.parent_path().filename() == "drivelines") continue;
    if (p.filename().string().rfind("driveline_", 0) == 0) continue;
    candidates.push_back(p);
  }
  std::sort(candidates.begin(), candidates.end());
  KindKeys out;
  out.kind = kind;
  out.folder = studies_dir;
  KeyRecorder recorder;
  for (const fs::path& file : candidates) {
    // The kind as the merged file states it (an included file may state it); a file that does
    // not parse, or states no kind (a driveline file), is not a study of this kind.
    try {
      const nlohmann::json given = StudyInput::Load(file.string()).AsGiven();
      const auto k = given.find("kind");
      if (k == given.end() || !k->is_string() || k->get<std::string>() != kind) continue;
    } catch (const InputError&) {
      continue;
    }
    recorder.StartFile();
    try {
      ValidateStudyFile(registry, file.string(), &recorder);
      out.files.push_back(fs::relative(file, studies_dir, ec).generic_string());
    } catch (const InputError& e) {
      out.failed.push_back(e.what());
    }
  }
  if (out.files.empty() && out.failed.empty()) {
    throw InputError("no study of kind \"" + kind + "\" under " + studies_dir);
  }
  out.keys = recorder.Keys();
  return out;
}

namespace {

// "driveline.ambs[]" -> "[[driveline.ambs]]", "grid" -> "[grid]", "" -> "(top level)".
std::string TableHeading(const std::string& path) {
  if (path.empty()) return "(top level)";
  const std::string tail = "[]";
  if (path.size() > tail.size() &&
      path.compare(path.size() - tail.size(), tail.size(), tail) == 0) {
    return "[[" + path.substr(0, path.size() - tail.size()) + "]]";
  }
  return "[" + path + "]";
}

std::string Appended(const std::string& text, const std::string& note) {
  return text.empty() ? note : text + "; " + note;
}

std::string Padded(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + "  " : s + std::string(width - s.size() + 2, ' ');
}

}  // namespace

std::string KindKeys::Report() const {
  const int total = static_cast<int>(files.size() + failed.size());
  std::ostringstream os;
  os << "Keys of a study of kind \"" << kind << "\", as its reader reads them in the "
     << files.size() << " " << (files.size() == 1 ? "study" : "studies") << " of this kind in "
     << folder << ":\n";
  for (const auto& f : files) os << "  " << f << "\n";
  for (const auto& f : failed) os << "  (not read: " << f << ")\n";
  os << "A key the reader reads only on a path none of them takes (another branch of a choice,\n"
        "an optional table none of them has) is missing here. A range or a choice that follows\n"
        "from other values (a segment's length, the names of the segments) is the first study's.\n"
        "Every study may also start with include = [\"FILE.toml\", ...], merged first. A key's\n"
        "last _ suffix names its unit (speed_rpm); \"files\" counts the studies that set it.\n\n";
  // Column widths from the rows (the key column indented under its table's heading).
  std::size_t w_key = 3, w_type = 4, w_unit = 4, w_default = 7;
  for (const auto& k : keys) {
    w_key = std::max(w_key, k.key.size() + 2);
    w_type = std::max(w_type, k.type.size());
    w_unit = std::max(w_unit, k.unit.size());
    w_default = std::max(w_default, std::min<std::size_t>(k.default_value.size(), 24));
  }
  os << Padded("key", w_key) << Padded("type", w_type) << Padded("unit", w_unit)
     << Padded("default", w_default) << Padded("files", 5) << "allowed\n";
  std::string table = "\x01";  // no path
  for (const auto& k : keys) {
    if (k.table != table) {
      table = k.table;
      os << TableHeading(table) << "\n";
    }
    std::string allowed = k.allowed;
    const bool is_table = k.type == "table" || k.type == "array of tables";
    if (is_table && k.files_with_key == 0) {
      allowed = Appended(allowed, "in none of the studies: its keys are not listed");
    }
    if (k.depends_on_file) allowed = Appended(allowed, "depends on the file");
    os << Padded("  " + k.key, w_key) << Padded(k.type, w_type) << Padded(k.unit, w_unit)
       << Padded(k.default_value, w_default)
       << Padded(std::to_string(k.files_with_key) + "/" + std::to_string(total), 5) << allowed
       << "\n";
  }
  std::string out = os.str();
  // No trailing blanks on a row whose last columns are empty.
  std::string trimmed;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    line.erase(line.find_last_not_of(' ') + 1);
    trimmed += line + "\n";
  }
  return trimmed;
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

// A private output folder for a rank other than 0: it runs the whole study like rank 0 (so it
// reaches every sweep with the same input) but what it writes is thrown away. Node-local
// (TMPDIR), so that ranks on other nodes need no view of the output folder.
class ScratchFolder {
 public:
  explicit ScratchFolder(int rank) {
    std::string templ =
        (fs::temp_directory_path() / ("design-rank" + std::to_string(rank) + "-XXXXXX")).string();
    if (::mkdtemp(templ.data()) == nullptr) {
      throw std::runtime_error("cannot create a scratch folder " + templ + ": " +
                               std::strerror(errno));
    }
    path_ = templ;
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

RunReport RunValidated(ValidatedStudy& study, const RunOptions& options, ProgressSink& progress,
                       const std::atomic<bool>* cancel, bool locked = false) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), error);
  parallel::ProcessGroup* group =
      options.processes != nullptr && options.processes->size() > 1 ? options.processes : nullptr;
  const bool root = group == nullptr || group->rank() == 0;
  DESIGN_THROW_UNLESS(group == nullptr || !options.no_compute,
                      "merge runs in one process: start `design merge` without mpirun");
  // Rank 0 checks and locks the output folder; every rank learns whether it may go on.
  std::unique_ptr<FolderLock> lock;
  internal::OnRootForAll(group, [&]() -> std::string {
    if (!locked) lock = PrepareOutputFolder(options, study.input.Hash());
    return {};
  });
  std::unique_ptr<ScratchFolder> scratch;
  RunOptions used = options;
  if (!root) {
    scratch = std::make_unique<ScratchFolder>(group->rank());
    used.output_dir = scratch->path();
    used.plots.enabled = false;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (root) {
    for (const std::string& n : study.input.IncludeNotes()) progress.Note("note: " + n);
  }
  RunContext context(used, study.input.Hash(), &progress, cancel);
  RunReport report;
  report.status = study.prepared->Run(context);
  // Every rank ran the same sweeps, or one of them ends the job saying where they diverged.
  if (group) internal::AgreeOnStep(*group, "end of study");
  if (!root) return report;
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
              {"processes", group ? group->size() : 1},
              {"cost_order", options.cost_order},
              {"schedule", context.schedule()},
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
