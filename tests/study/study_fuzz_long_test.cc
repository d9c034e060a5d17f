// The long fuzz of the shipped study files (label `long`): more seeds, many more mutants, and
// every key of every shipped driveline given every hostile value.

#include "study/study_fuzz.h"

namespace design::study {
namespace {

TEST(StudyFuzzLong, ShippedStudyMutantsAreAcceptedOrRefusedWithALocation) {
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    testing::FuzzShippedStudies(seed, /*count=*/2500, /*max_seconds_per_mutant=*/10.0);
  }
}

TEST(StudyFuzzLong, EveryKeyOfEveryDrivelineIsRefusedOrReachesTheModel) {
  std::vector<std::string> values;
  for (const auto& v : testing::fuzz::HostileValues()) {
    if (v.size() < 100) values.push_back(v);  // the long strings are the random fuzz's business
  }
  for (const char* d :
       {"ah64_config1", "fmc_config2", "rig_config1", "rig_config2", "rig_conventional"}) {
    testing::EveryValueOfEveryKey(std::string("drivelines/") + d + ".toml",
                                  std::string("rotordynamics/") + d + ".toml", values,
                                  /*max_seconds=*/10.0);
  }
  testing::EveryValueOfEveryKey("drivelines/ah64_config1_ncv.toml", "robust/config1_from_file.toml",
                                values, /*max_seconds=*/10.0);
  testing::EveryValueOfEveryKey("drivelines/rig_shafts.toml", "rotordynamics/rig_conventional.toml",
                                values, /*max_seconds=*/10.0);
}

}  // namespace
}  // namespace design::study
