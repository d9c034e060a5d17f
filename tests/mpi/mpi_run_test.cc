// `mpirun --oversubscribe -n 3 design run` as a user runs it: the shipped multi-sweep smoke
// studies give every output file of a one-thread run, byte for byte (journals: the same lines,
// in completion order); a rank killed with SIGKILL (a worker, or rank 0, which writes the
// journals) fails the job, and `--resume` under mpirun recomputes only the points the journals
// lack and again gives the one-thread files; killed in the middle of a design of a full-box
// map, the resume computes only the box points the journal lacks.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "files_and_commands.h"
#include "robust/full_box_map_study.h"

namespace {

namespace fs = std::filesystem;

std::string Program() { return std::string(DESIGN_BINARY_DIR) + "/studies/design"; }
std::string Study(const std::string& name) {
  return std::string(DESIGN_SOURCE_DIR) + "/studies/" + name;
}
// OpenMPI refuses to start as root unless told; containers and CI runners are often root. In a
// container without ptrace rights its shared-memory transport's single-copy mode (CMA) fails
// on large messages (a sweep's finished table): copy through the shared buffer instead.
// `tmp`: the ranks' TMPDIR, where ranks other than 0 keep their scratch folders (a killed rank
// cannot remove its own).
std::string MpiRunPrefix(int ranks, const fs::path& tmp) {
  fs::create_directories(tmp);
  std::string env =
      geteuid() == 0 ? "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " : "";
  env += "OMPI_MCA_btl_vader_single_copy_mechanism=none TMPDIR=" + tmp.string() + " ";
  return env + DESIGN_MPIEXEC + " --oversubscribe -n " + std::to_string(ranks) + " ";
}

using Outcome = design::testing::CommandOutcome;
Outcome Shell(const std::string& cmd) { return design::testing::RunCommand(cmd); }

using design::testing::ReadFile;

std::multiset<std::string> LineSet(const fs::path& p) {
  std::ifstream is(p);
  std::multiset<std::string> lines;
  for (std::string line; std::getline(is, line);) lines.insert(line);
  return lines;
}

std::set<std::string> Files(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name != ".design.lock") names.insert(name);
  }
  return names;
}

using design::testing::ResultsWithoutRun;

// Every file of `b` equals `a`'s: byte for byte, journals as the same lines (their order is the
// order of completion, which no two parallel runs share), results.json but for its run part.
void ExpectSameOutput(const fs::path& a, const fs::path& b) {
  const std::set<std::string> files = Files(a);
  EXPECT_EQ(Files(b), files);
  for (const std::string& name : files) {
    if (name.rfind("journal-", 0) == 0) {
      EXPECT_EQ(LineSet(b / name), LineSet(a / name)) << name;
    } else if (name == "results.json") {
      EXPECT_EQ(ResultsWithoutRun(b).dump(1), ResultsWithoutRun(a).dump(1)) << name;
    } else {
      EXPECT_EQ(ReadFile(b / name), ReadFile(a / name)) << name;
    }
  }
}

class MpiRun : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(Program())) << Program();
    dir_ = design::testing::FreshDirForThisTest("design_mpi_test");
  }
  void TearDown() override { fs::remove_all(dir_); }
  // `study`: a shipped study ("robust/smoke.toml") or a file's full path.
  std::string Run(const std::string& study, const std::string& out, int threads) const {
    const std::string file = study[0] == '/' ? study : Study(study);
    return Program() + " run " + file + " --no-plots --threads " + std::to_string(threads) +
           " --out " + (dir_ / out).string();
  }
  fs::path dir_;
};

TEST_F(MpiRun, ShippedSmokeStudiesOnThreeRanksGiveTheOneThreadFiles) {
  for (const char* study : {"robust/smoke.toml", "ncv/smoke.toml"}) {
    const std::string tag = fs::path(study).parent_path().string();
    const Outcome one = Shell(Run(study, tag + "_one", 1));
    ASSERT_EQ(one.exit_code, 0) << one.output;
    const Outcome ranks = Shell(MpiRunPrefix(3, dir_ / "tmp") + Run(study, tag + "_ranks", 2));
    ASSERT_EQ(ranks.exit_code, 0) << ranks.output;
    EXPECT_NE(ranks.output.find("3 processes"), std::string::npos) << ranks.output;
    ExpectSameOutput(dir_ / (tag + "_one"), dir_ / (tag + "_ranks"));
    EXPECT_TRUE(fs::is_empty(dir_ / "tmp")) << "a rank left its scratch folder behind";
    const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / (tag + "_ranks/results.json")));
    EXPECT_EQ(j["run"]["processes"], 3) << study;
    // Work reached the other ranks (the root did not compute everything itself).
    std::size_t elsewhere = 0;
    for (const auto& s : j["run"]["schedule"]) {
      for (std::size_t r = 1; r < s["points"].size(); ++r)
        elsewhere += s["points"][r].get<std::size_t>();
    }
    EXPECT_GT(elsewhere, 0u) << study;
  }
}

// The pid of the `design` process that is rank `rank` of the job writing into `out`.
pid_t FindRank(int rank, const std::string& out) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = ReadFile(e.path() / "cmdline");
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    if (cmdline.find("run ") == std::string::npos || cmdline.find(out) == std::string::npos ||
        cmdline.find(" --oversubscribe") != std::string::npos) {
      continue;
    }
    const std::string env = ReadFile(e.path() / "environ");
    if (env.find("OMPI_COMM_WORLD_RANK=" + std::to_string(rank) + '\0') != std::string::npos) {
      return static_cast<pid_t>(std::stol(name));
    }
  }
  return -1;
}

// Points saved in the journals of `dir` whose name starts with `prefix` (not their parts).
std::size_t JournalPoints(const fs::path& dir, const std::string& prefix = "journal-") {
  std::size_t points = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0) points += design::testing::TallyJournal(e.path()).points;
  }
  return points;
}

TEST_F(MpiRun, AKilledRankFailsTheJobAndTheResumeRecomputesOnlyMissingPoints) {
  // The shipped smoke study with a 6 x 5 gain map (a few seconds), so that the kill lands
  // while the map is being computed.
  const std::string study = (dir_ / "slow.toml").string();
  std::ofstream(study) << "include = [\"" << Study("robust/smoke.toml") << "\"]\n"
                       << "[map]\nkp_A_m = [1000, 2000, 4000, 8000, 15000, 30000]\n"
                       << "kd_A_s_m = [1, 10, 50, 100, 175]\n";
  const Outcome one = Shell(Run(study, "one", 1));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const std::size_t total = JournalPoints(dir_ / "one");

  // Rank 1 (a worker) and rank 0 (the scheduler, which writes the journals) in turn.
  for (const int rank : {1, 0}) {
    SCOPED_TRACE("killing rank " + std::to_string(rank));
    const std::string name = "job" + std::to_string(rank);
    const fs::path out = dir_ / name;
    const std::string log = (dir_ / (name + ".log")).string();
    const pid_t job =
        design::testing::StartCommand(MpiRunPrefix(3, dir_ / "tmp") + Run(study, name, 1), log);
    ASSERT_GT(job, 0);
    // Kill the rank once a few designs of the map are saved.
    pid_t victim = -1;
    design::testing::WaitUntil(
        [&] {
          return JournalPoints(out, "journal-gain_map") >= 3 &&
                 (victim = FindRank(rank, out.string())) > 0;
        },
        60);
    ASSERT_GT(victim, 0) << "the rank was not found or no design journalled within 60 s: "
                         << ReadFile(log);
    ASSERT_EQ(kill(victim, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(job, &status, 0), job);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_NE(WEXITSTATUS(status), 0) << "the job must fail when a rank dies: " << ReadFile(log);
    const std::size_t saved = JournalPoints(out);
    ASSERT_GT(saved, 0u);
    ASSERT_LT(saved, total) << "the job finished before the kill: make the study longer";
    EXPECT_FALSE(fs::exists(out / "results.json"));

    const Outcome resumed =
        Shell(MpiRunPrefix(3, dir_ / "tmp") + Run(study, name, 1) + " --resume");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    ExpectSameOutput(dir_ / "one", out);
    const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "results.json"));
    std::size_t computed = 0;
    for (const auto& s : j["run"]["schedule"]) computed += s["computed"].get<std::size_t>();
    EXPECT_EQ(computed, total - saved) << "the resume recomputed saved points, or lost some";
  }
}

TEST_F(MpiRun, KilledInTheMiddleOfAFullBoxDesignTheResumeComputesOnlyTheMissingBoxPoints) {
  const std::string study = (dir_ / "map.toml").string();
  std::ofstream(study) << design::testing::kFullBoxMapStudyText;
  const Outcome one = Shell(Run(study, "one", 1));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  // A worker: its box points reach rank 0's journal as they are computed.
  const fs::path out = dir_ / "job";
  design::testing::KillInADesignAndResume(
      MpiRunPrefix(3, dir_ / "tmp") + Run(study, "job", 1), out,
      [&](pid_t) { return FindRank(1, out.string()); }, dir_ / "one");
}

// `j` without the keys that time a run (they differ between any two runs).
nlohmann::json WithoutTimes(nlohmann::json j) {
  if (j.is_object()) {
    for (const char* key : {"run", "wall_seconds", "optimise_seconds"}) j.erase(key);
    for (auto& [key, value] : j.items()) value = WithoutTimes(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = WithoutTimes(value);
  }
  return j;
}

// An optimiser's history as a set of lines without their timings.
std::multiset<std::string> HistoryWithoutTimes(const fs::path& p) {
  std::multiset<std::string> lines;
  for (std::string line : LineSet(p)) {
    const std::size_t at = line.find(",\"seconds\":");
    if (at != std::string::npos) line.erase(at, line.find_first_of(",}", at + 1) - at);
    lines.insert(line);
  }
  return lines;
}

// The optimisers under mpirun: the pid_optimization smoke study (COBYLA multistart rounds,
// full-box verifications, a map) on 3 ranks x 2 threads, the design_optimization smoke study
// with Ipopt (3 starts, which run concurrently on the ranks where one process runs them one
// after another) on 3 ranks, and a design_optimization critical-set study (its verifications
// journalled sweeps of the grid's points) on 3 x 2: the tables, the results but for timings, the
// journals and the histories (every evaluation of every rank, in rank 0's file) are the one-thread
// run's. Not history.csv and convergence.csv: their rows are the evaluations in the order they
// finished (which differs between thread counts in one process too).
TEST_F(MpiRun, OptimisationsOnThreeRanksGiveTheOneThreadResults) {
  const std::string ipopt = (dir_ / "ipopt.toml").string();
  std::ofstream(ipopt) << "include = [\"" << Study("design/smoke.toml") << "\"]\n"
                       << "[driver]\nalgorithm = \"ipopt\"\nstarts = 3\n";
  // The critical-set scheme of design_optimization (9 modes, 2 starts, rounds of 8 evaluations):
  // its full-grid verifications are sweeps over the grid's points.
  const std::string critical_set = (dir_ / "critical_set.toml").string();
  std::ofstream(critical_set) << "include = [\"" << Study("design/config1_floquet_pid.toml")
                              << "\"]\n[ncv]\nmodes = 9\n[driver]\nmax_evaluations = 8\n"
                              << "scheme = \"critical_set\"\n[driver.critical_set]\n"
                              << "initial_points = 4\npoints_added = 4\nmax_rounds = 2\n";
  for (const auto& [study, threads] : std::vector<std::pair<std::string, int>>{
           {Study("optimize/smoke.toml"), 2}, {ipopt, 1}, {critical_set, 2}}) {
    SCOPED_TRACE(study);
    const Outcome one = Shell(Run(study, "one", 1));
    ASSERT_EQ(one.exit_code, 0) << one.output;
    const Outcome ranks = Shell(MpiRunPrefix(3, dir_ / "tmp") + Run(study, "ranks", threads));
    ASSERT_EQ(ranks.exit_code, 0) << ranks.output;
    const std::set<std::string> files = Files(dir_ / "one");
    EXPECT_EQ(Files(dir_ / "ranks"), files);
    for (const std::string& name : files) {
      const fs::path a = dir_ / "one" / name, b = dir_ / "ranks" / name;
      if (name == "history.csv" || name == "convergence.csv") continue;
      if (name.rfind("journal-", 0) == 0) {
        EXPECT_EQ(LineSet(b), LineSet(a)) << name;
      } else if (name.rfind("history", 0) == 0) {
        EXPECT_EQ(HistoryWithoutTimes(b), HistoryWithoutTimes(a)) << name;
      } else if (name == "results.json") {
        EXPECT_EQ(WithoutTimes(nlohmann::json::parse(ReadFile(b))).dump(1),
                  WithoutTimes(nlohmann::json::parse(ReadFile(a))).dump(1));
      } else {
        EXPECT_EQ(ReadFile(b), ReadFile(a)) << name;
      }
    }
    // The sweeps (verifications, maps) reached the other ranks.
    const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / "ranks" / "results.json"));
    std::size_t elsewhere = 0;
    for (const auto& sweep : j["run"]["schedule"]) {
      for (std::size_t r = 1; r < sweep["points"].size(); ++r) {
        elsewhere += sweep["points"][r].get<std::size_t>();
      }
    }
    EXPECT_GT(elsewhere, 0u);
    fs::remove_all(dir_ / "one");
    fs::remove_all(dir_ / "ranks");
  }
}

}  // namespace
