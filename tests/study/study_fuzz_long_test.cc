// The long fuzz of the shipped study files (label `long`): more seeds, many more mutants.

#include "study/study_fuzz.h"

namespace design::study {
namespace {

TEST(StudyFuzzLong, ShippedStudyMutantsAreAcceptedOrRefusedWithALocation) {
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    testing::FuzzShippedStudies(seed, /*count=*/2500, /*max_seconds_per_mutant=*/10.0);
  }
}

}  // namespace
}  // namespace design::study
