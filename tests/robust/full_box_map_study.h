#pragma once
// A Configuration I study whose gain map judges every design over its whole box (S and the
// margin of every design, as studies/robust/config1_pid_fig43.toml), small enough for the test
// suite, and the check that a `design run` of it killed in the middle of a design resumes from
// the box points the journal saved: used by the threaded (tests/cli) and the mpirun
// (tests/mpi) tests of the `design` program.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "files_and_commands.h"

namespace design::testing {

/// 20 modes, a 5 x 2 x 3 box down to 100 RPM without refinement, a 2 x 2 map with S and the
/// margin of every design: each design evaluates its 30 box points (1-2 s on a loaded core),
/// so that a kill lands in the middle of one; ~8 s on one thread.
inline constexpr const char* kFullBoxMapStudyText = R"(kind = "amb_ncv_robust"
[driveline]
modes = 20
[controller]
kp_A_m = 15000
kd_A_s_m = 175
ki_A_m_s = 1000
[box]
speed_rpm = [100, 300, 1000, 2500, 4815]
load_torque_Nm = [0, 2500]
misalignment_deg = [0, 4, 8]
refine_speeds = false
[map]
kp_A_m = [8000, 30000]
kp_spacing = "linear"
kd_A_s_m = [50, 175]
verdict_only = false
[floquet]
multiplier_tolerance = 1e-6
)";

/// results.json without its "run" part (wall time, date, processes, schedule).
inline nlohmann::json ResultsWithoutRun(const std::filesystem::path& dir) {
  nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "results.json"));
  j.erase("run");
  return j;
}

/// Runs `command` (a `design run` of kFullBoxMapStudyText into `out`, started with
/// StartCommand) and SIGKILLs the process `victim(job)` finds (`job`: the started shell's pid)
/// once the map's journal holds a
/// design with at least 3 saved box points and no line of its own; checks that the job failed
/// and kept that design's points, then runs `command --resume` and checks that it computes only
/// the box points not saved and writes the files of the uninterrupted run in `reference`.
inline void KillInADesignAndResume(const std::string& command, const std::filesystem::path& out,
                                   const std::function<pid_t(pid_t job)>& victim,
                                   const std::filesystem::path& reference) {
  namespace fs = std::filesystem;
  const fs::path journal = out / "journal-gain_map.jsonl";
  const JournalTally whole = TallyJournal(reference / "journal-gain_map.jsonl");
  ASSERT_GT(whole.parts, 0u) << "the map's designs were not journalled box point by box point";
  const std::string log = out.string() + ".log";
  const pid_t job = StartCommand(command, log);
  ASSERT_GT(job, 0);
  pid_t target = -1;
  const bool half_saved = WaitUntil(
      [&] {
        const JournalTally t = TallyJournal(journal);
        for (const auto& [i, keys] : t.part_keys) {
          if (!t.finished.count(i) && keys.size() >= 3) return (target = victim(job)) > 0;
        }
        return false;
      },
      300);
  if (!half_saved) kill(job, SIGKILL);
  ASSERT_TRUE(half_saved) << "no design was caught half saved: " << ReadFile(log);
  ASSERT_EQ(kill(target, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(job, &status, 0), job);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "the job must fail when it is killed: " << ReadFile(log);
  EXPECT_FALSE(fs::exists(out / "results.json"));
  const JournalTally saved = TallyJournal(journal);
  ASSERT_GE(saved.Unfinished(), 1u) << "the killed design's box points were not kept";
  ASSERT_LT(saved.points, whole.points) << "the map finished before the kill";

  const CommandOutcome resumed = RunCommand(command + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const JournalTally all = TallyJournal(journal);
  EXPECT_FALSE(all.AnyPartTwice()) << "a saved box point was computed again";
  EXPECT_EQ(all.parts, whole.parts);
  EXPECT_EQ(all.points, whole.points);
  const nlohmann::json run = nlohmann::json::parse(ReadFile(out / "results.json"))["run"];
  std::size_t parts_computed = 0;
  for (const auto& s : run["schedule"]) {
    if (s["sweep"] == "gain_map") parts_computed = s.value("parts_computed", std::size_t{0});
  }
  EXPECT_EQ(parts_computed, whole.parts - saved.parts);
  for (const char* file : {"gain_map.csv", "design_point.csv", "table_4_6.csv"}) {
    EXPECT_EQ(ReadFile(out / file), ReadFile(reference / file)) << file;
  }
  EXPECT_EQ(ResultsWithoutRun(out).dump(1), ResultsWithoutRun(reference).dump(1));
}

}  // namespace design::testing
