// A long study says what it is doing: the rotordynamics kind announces each analysis (with its
// size) before running it, so that a fine mesh's Campbell diagram does not leave the terminal
// silent for tens of seconds.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "design/study/kinds.h"
#include "design/study/progress.h"
#include "design/study/runner.h"

namespace design::study {
namespace {

class RecordingProgress final : public ProgressSink {
 public:
  void Start(const std::string&, std::size_t, std::size_t) override {}
  void Update(std::size_t) override {}
  void Finish() override {}
  void Note(const std::string& message) override { notes.push_back(message); }
  std::vector<std::string> notes;
};

TEST(ProgressNotes, TheRotordynamicsStudyAnnouncesEachAnalysisBeforeRunningIt) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() /
      ("design_progress_notes_" +
       std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(out);
  RunOptions options;
  options.output_dir = out.string();
  options.plots.enabled = false;
  RecordingProgress progress;
  const RunReport r =
      RunStudyFile(BuiltinStudies(),
                   std::string(DESIGN_SOURCE_DIR) + "/studies/rotordynamics/rig_conventional.toml",
                   options, progress);
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  std::vector<std::string> phases;
  for (const std::string& n : progress.notes) {
    for (const char* p : {"modes:", "Campbell diagram:", "unbalance response:"}) {
      if (n.rfind(p, 0) == 0) phases.push_back(p);
    }
  }
  EXPECT_EQ(phases,
            (std::vector<std::string>{"modes:", "Campbell diagram:", "unbalance response:"}));
  for (const std::string& n : progress.notes) {
    if (n.rfind("Campbell diagram:", 0) == 0) {
      EXPECT_NE(n.find("60 speeds"), std::string::npos) << n;  // the study's speed count
    }
  }
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace design::study
