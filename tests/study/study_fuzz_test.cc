// A few hundred seeded mutants of the shipped study files through validate, in well under a
// minute (the long variant is study_fuzz_long_test.cc, label `long`).

#include "study/study_fuzz.h"

namespace design::study {
namespace {

TEST(StudyFuzz, ShippedStudyMutantsAreAcceptedOrRefusedWithALocation) {
  testing::FuzzShippedStudies(/*seed=*/16, /*count=*/300, /*max_seconds_per_mutant=*/5.0);
}

// Every key of the AH-64 Configuration I driveline (an included file: the structure, the three
// AMBs and their chain), and every entry of its inline tables, given values of the wrong type or
// out of range: each refused with file:line or accepted with the change reaching the model.
// `amb_pd = nan` (a bearing silently dropped) was one of these mutants when the file still
// described the AMBs as PD bearings; its own regression test is in driveline_input_test.cc.
TEST(StudyFuzz, EveryKeyOfTheAh64DrivelineIsRefusedOrReachesTheModel) {
  const int mutants = testing::EveryValueOfEveryKey(
      "drivelines/ah64_config1.toml", "rotordynamics/ah64_config1.toml",
      {"nan", "\"\"", "[]", "{}", "-1"}, /*max_seconds=*/5.0);
  EXPECT_GT(mutants, 300);
}

}  // namespace
}  // namespace design::study
