#pragma once
// The Configuration II temperature model of the shipped FMC driveline, built once per test
// program (tests/parametric: the H-infinity and the SAVC tests).

#include <string>

#include "design/parametric/config2_plant.h"
#include "design/study/amb_input.h"
#include "design/study/input.h"

namespace design::parametric::testing {

inline std::string Src(const std::string& rel) {
  return std::string(DESIGN_SOURCE_DIR) + "/" + rel;
}

inline const Config2TemperatureModel& Model() {
  static const Config2TemperatureModel model = [] {
    const study::StudyInput in =
        study::StudyInput::Load(Src("studies/drivelines/fmc_config2.toml"));
    const study::AmbDrivelineInput d = study::ReadAmbDriveline(in.Root().Subtable("driveline"));
    return Config2TemperatureModel(d.driveline.baseline);
  }();
  return model;
}

}  // namespace design::parametric::testing
