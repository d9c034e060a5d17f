// A few hundred seeded mutants of the shipped study files through validate, in well under a
// minute (the long variant is study_fuzz_long_test.cc, label `long`).

#include "study/study_fuzz.h"

namespace design::study {
namespace {

TEST(StudyFuzz, ShippedStudyMutantsAreAcceptedOrRefusedWithALocation) {
  testing::FuzzShippedStudies(/*seed=*/16, /*count=*/300, /*max_seconds_per_mutant=*/5.0);
}

}  // namespace
}  // namespace design::study
