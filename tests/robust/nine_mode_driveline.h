#pragma once
// Configuration I with 9 retained modes (the smallest count that keeps the bending pairs
// whole): the model the robust tests integrate in time, built once per test program.

#include "design/robust/ncv_amb_driveline.h"
#include "design/study/configuration_one.h"

namespace design::robust::test_support {

inline const NcvAmbDriveline& NineModeConfigurationOne() {
  static const NcvAmbDriveline d([] {
    NcvAmbDrivelineSpec s = study::ConfigurationOneSpec();
    s.num_modes = 9;
    return s;
  }());
  return d;
}

}  // namespace design::robust::test_support
