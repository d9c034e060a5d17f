// `design run --threads 2` of a full-box map killed with SIGKILL in the middle of a design: the
// journal keeps the design's box points, and `--resume` computes only the others and writes
// the files of an uninterrupted one-thread run, byte for byte.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "files_and_commands.h"
#include "robust/full_box_map_study.h"

namespace {

namespace fs = std::filesystem;

TEST(FullBoxMapResume, AKilledRunResumesInTheMiddleOfADesign) {
  const std::string program = std::string(DESIGN_BINARY_DIR) + "/studies/design";
  ASSERT_TRUE(fs::exists(program)) << program;
  const fs::path dir = design::testing::FreshDirForThisTest("design_full_box_resume_test");
  const std::string study = (dir / "map.toml").string();
  std::ofstream(study) << design::testing::kFullBoxMapStudyText;
  auto command = [&](const std::string& out, int threads) {
    return program + " run " + study + " --no-plots --threads " + std::to_string(threads) +
           " --out " + (dir / out).string();
  };
  const design::testing::CommandOutcome one = design::testing::RunCommand(command("one", 1));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  // `exec`: the shell becomes the program, so the started pid is the one to kill.
  design::testing::KillInADesignAndResume(
      "exec " + command("job", 2), dir / "job", [](pid_t job) { return job; }, dir / "one");
  fs::remove_all(dir);
}

}  // namespace
