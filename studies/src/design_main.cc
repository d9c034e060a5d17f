// The `design` command: run, validate, list and merge studies.
//
//   design run STUDY.toml [--out DIR] [--threads N] [--resume] [--shard i/N] [--no-plots]
//              [--plot-format svg|pdf] [--order cost|index]
//   design validate STUDY.toml
//   design list
//   design keys [KIND] [--studies DIR]
//   design merge STUDY.toml SHARD_DIR... --out DIR
//
// Under an MPI launcher (`mpirun -n N design run ...`, srun) `design run` finds the launcher
// in its environment and runs the study on all N processes: every sweep's points are shared
// out dynamically, rank 0 writes the output folder. No flag: the launcher is the switch.
//
// Exit codes: 0 done, 1 bad input (the message names file, line, key and what is allowed),
// 2 command-line error, 3 interrupted or partial (journals are kept; finish with --resume or
// merge), 4 internal or I/O failure.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "design/core/version.h"
#include "design/parallel/process_group.h"
#include "design/study/runner.h"
#include "terminal_progress.h"

namespace {

// The one piece of process state: a signal handler can only talk through a static flag.
std::atomic<bool> g_interrupted{false};
// True while a sweep runs: it watches g_interrupted and stops at the next point by itself.
std::atomic<bool> g_in_sweep{false};

void OnInterrupt(int) {
  g_interrupted.store(true);
  // A second Ctrl-C ends the program at once; the journals are consistent at every line.
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

// How long a phase that does not watch the flag (validation, a modal analysis, writing
// results) may run on after SIGINT/SIGTERM before the program ends itself. Long enough for an
// optimiser, which watches the flag between evaluations, to stop and say so.
constexpr auto kInterruptGrace = std::chrono::seconds(2);

// SIGTERM and SIGINT stop every phase, not only sweeps: a sweep stops itself (and says what is
// saved); any other phase is ended with exit code 3 after kInterruptGrace. Ending there is safe:
// journals are consistent at every line and results.json is written by rename.
void WatchForInterrupt() {
  std::thread([] {
    while (!g_interrupted.load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    auto outside_since = std::chrono::steady_clock::now();
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      if (g_in_sweep.load()) {
        outside_since = now;
      } else if (now - outside_since >= kInterruptGrace) {
        std::fputs(
            "\ndesign: interrupted; journals in the output folder are kept: run again "
            "with --resume to finish\n",
            stderr);
        std::fflush(stderr);
        std::_Exit(3);
      }
    }
  }).detach();
}

// Tells the watcher when a sweep (which stops itself) is running; passes everything on.
class SweepAwareProgress final : public design::study::ProgressSink {
 public:
  explicit SweepAwareProgress(design::study::ProgressSink* sink) : sink_(sink) {}
  void Start(const std::string& label, std::size_t total, std::size_t already_done) override {
    g_in_sweep.store(true);
    sink_->Start(label, total, already_done);
  }
  void Update(std::size_t done) override { sink_->Update(done); }
  void Finish() override {
    sink_->Finish();
    g_in_sweep.store(false);
  }
  void Note(const std::string& message) override { sink_->Note(message); }

 private:
  design::study::ProgressSink* sink_;
};

// Accepts decimal digits only: CLI11 alone would read "0x10" as 16 and "1e1" as 10.
const CLI::Validator kDecimal(
    [](std::string& s) -> std::string {
      if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
        return "expected a decimal integer, not '" + s + "'";
      }
      return {};
    },
    "DECIMAL");

const CLI::Validator kNonEmpty(
    [](std::string& s) -> std::string { return s.empty() ? "must not be empty" : ""; }, "NONEMPTY");

// The shipped studies `design keys` reads: installed beside the program
// (<prefix>/share/design/studies), else the source tree the program was built from.
std::string ShippedStudiesFolder() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path() / "../share/design/studies";
    if (fs::is_directory(installed, ec)) return installed.lexically_normal().string();
  }
  return std::string(DESIGN_SOURCE_DIR) + "/studies";
}

bool ParseShard(const std::string& text, int* index, int* count) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    *index = std::stoi(text.substr(0, slash), &a);
    *count = std::stoi(text.substr(slash + 1), &b);
    return a == slash && b == text.size() - slash - 1 && *count >= 1 && *index >= 0 &&
           *index < *count;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using design::study::RunOptions;
  CLI::App app{"design: robust design of actively controlled drivelines on magnetic bearings"};
  app.set_version_flag("--version",
                       "design " + design::Version() + " (git " + design::GitRevision() + ")");
  app.require_subcommand(1);
  // --help shows every option's default (the thread count, the output folder, ...).
  app.option_defaults()->always_capture_default();

  std::string study_file, out_dir = "out", shard = "0/1", plot_format, order = "cost";
  int threads = 1;
  bool resume = false, no_plots = false;
  std::vector<std::string> shard_dirs;

  auto* run = app.add_subcommand("run", "validate a study file, then run it");
  run->add_option("study", study_file, "study file (TOML)")->required()->check(CLI::ExistingFile);
  run->add_option("--out,-o", out_dir, "output folder (results.json, CSV, PNG, journals)")
      ->check(kNonEmpty);
  run->add_option("--threads,-j", threads, "worker threads for grid evaluations")
      ->check(kDecimal)
      ->check(CLI::Range(1, 1024));
  run->add_flag("--resume", resume, "continue the journals in the output folder");
  run->add_option("--shard", shard, "compute slice i of N (0-based), e.g. 2/8; join with merge");
  run->add_flag("--no-plots", no_plots, "do not render PNG plots");
  run->add_option("--order", order,
                  "order of a sweep's points: largest estimated cost first (where the study "
                  "has a cost model) or grid index; the results are the same")
      ->check(CLI::IsMember({"cost", "index"}));
  run->add_option("--plot-format", plot_format, "also write each plot as a vector file")
      ->check(CLI::IsMember({"svg", "pdf"}));

  auto* validate = app.add_subcommand("validate", "check a study file without computing");
  validate->add_option("study", study_file, "study file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);

  app.add_subcommand("list", "list the study kinds and what each needs");

  std::string keys_kind, studies_folder = ShippedStudiesFolder();
  auto* keys = app.add_subcommand(
      "keys", "list every key a study kind reads: table, type, unit, default, allowed range");
  keys->add_option("kind", keys_kind, "study kind (without it: the kinds)");
  keys->add_option("--studies", studies_folder, "folder of the studies whose reading is listed")
      ->check(CLI::ExistingDirectory);

  auto* merge = app.add_subcommand("merge", "join the output folders of --shard runs");
  merge->add_option("study", study_file, "the study file the shards ran")
      ->required()
      ->check(CLI::ExistingFile);
  merge->add_option("shards", shard_dirs, "shard output folders")->required();
  merge->add_option("--out,-o", out_dir, "output folder of the joined study")
      ->required()
      ->check(kNonEmpty);
  merge->add_flag("--no-plots", no_plots, "do not render PNG plots");
  merge->add_option("--plot-format", plot_format, "also write each plot as a vector file")
      ->check(CLI::IsMember({"svg", "pdf"}));

  // An unknown verb: say so and list the verbs (CLI11 would only say one is required).
  if (argc >= 2 && argv[1][0] != '-') {
    bool known = false;
    std::string verbs;
    for (const auto* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      verbs += (verbs.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "design: unknown command '" << argv[1] << "'; the commands are: " << verbs
                << " (see design --help)\n";
      return 2;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every real command-line error exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  }

  // From here on SIGINT and SIGTERM stop any phase with exit code 3 (validation included: a
  // study file can be slow to read).
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  WatchForInterrupt();

  // Started by an MPI launcher: `run` joins the job; the other commands run in one process.
  const int launched = design::parallel::LaunchedProcesses();
  std::unique_ptr<design::parallel::ProcessGroup> world;
  if (launched > 1) {
    if (!app.got_subcommand("run")) {
      std::cerr << "design: only `design run` runs on several processes; start the other "
                   "commands without mpirun\n";
      return 2;
    }
    std::string error;
    world = design::parallel::OpenMpiWorld(&argc, &argv, &error);
    if (!world) {
      std::cerr << "design: started by an MPI launcher with " << launched << " processes, but "
                << error << "\n";
      return 2;
    }
  }
  const bool root = !world || world->rank() == 0;
  // The ranks other than 0 compute in silence: rank 0 reports progress and results.
  const design::study::StudyRegistry registry = design::study::BuiltinStudies();
  design::cli::TerminalProgress terminal(stderr);
  design::study::SilentProgress silent;
  SweepAwareProgress progress(root ? static_cast<design::study::ProgressSink*>(&terminal)
                                   : &silent);
  // A failure on one rank must end the whole job: the others would wait for it forever. Rank 0
  // reports; another rank reports what rank 0 cannot know (anything but an input error, which
  // every rank meets alike), and waits a moment so that rank 0's message comes out first.
  auto fail = [&](int code, const std::string& message, bool input_error) {
    if (root) {
      std::cerr << message << "\n";
    } else if (!input_error) {
      std::cerr << "design (rank " << world->rank() << "): " << message << "\n";
    }
    if (world && world->size() > 1) {
      std::cerr.flush();
      if (!root) std::this_thread::sleep_for(std::chrono::seconds(1));
      world->Abort(code);
    }
    return code;
  };
  try {
    if (app.got_subcommand("list")) {
      for (const auto* kind : registry.kinds()) {
        std::cout << kind->name() << "\n  " << kind->summary() << "\n";
        std::string needs = kind->needs();
        std::string line;
        for (char c : needs + "\n") {
          if (c == '\n') {
            std::cout << "    " << line << "\n";
            line.clear();
          } else {
            line += c;
          }
        }
      }
      return 0;
    }
    if (app.got_subcommand("keys")) {
      if (keys_kind.empty()) {
        std::cout << "design keys KIND lists the keys of a study kind; the kinds:\n";
        std::size_t width = 0;
        for (const auto& name : registry.names()) width = std::max(width, name.size());
        for (const auto* kind : registry.kinds()) {
          std::cout << "  " << kind->name() << std::string(width + 2 - kind->name().size(), ' ')
                    << kind->summary() << "\n";
        }
        return 0;
      }
      try {
        std::cout << design::study::ReadKindKeys(registry, keys_kind, studies_folder).Report();
      } catch (const design::InputError& e) {
        // An unknown kind or a folder without its studies: a command-line error.
        std::cerr << "design keys: " << e.what() << "\n";
        return 2;
      }
      return 0;
    }
    if (app.got_subcommand("validate")) {
      const auto v = design::study::ValidateStudyFile(registry, study_file);
      std::cout << study_file << ": valid " << v.kind << " study";
      if (!v.title.empty()) std::cout << " (" << v.title << ")";
      std::cout << ", inputs hash " << v.input.Hash() << "\n";
      for (const std::string& n : v.input.IncludeNotes()) std::cout << "note: " << n << "\n";
      return 0;
    }
    RunOptions options;
    options.output_dir = out_dir;
    options.parallelism.num_threads = threads;
    options.resume = resume;
    options.plots.enabled = !no_plots;
    options.plots.vector_format = plot_format;
    options.processes = world.get();
    options.cost_order = order == "cost";
    if (!ParseShard(shard, &options.shard_index, &options.shard_count)) {
      std::cerr << "design: --shard " << shard << ": expected i/N with 0 <= i < N\n";
      return 2;
    }
    design::study::RunReport report;
    if (app.got_subcommand("merge")) {
      report = design::study::MergeShards(registry, study_file, shard_dirs, options, progress);
    } else {
      report = design::study::RunStudyFile(registry, study_file, options, progress, &g_interrupted);
    }
    if (report.status.code != design::study::StudyStatus::Code::kComplete) {
      if (root) std::cerr << "design: " << report.status.message << "\n";
      return 3;
    }
    if (root) {
      std::cerr << "design: " << report.status.message << "; results in " << report.results_json
                << " (" << report.wall_time_s << " s";
      if (world) std::cerr << ", " << world->size() << " processes";
      std::cerr << ")\n";
    }
    return 0;
  } catch (const design::InputError& e) {
    return fail(1, e.what(), true);
  } catch (const std::exception& e) {
    return fail(4, std::string("design: failed: ") + e.what(), false);
  }
}
