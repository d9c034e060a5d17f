#pragma once
// The built-in Configuration I (thesis Ch. 4): the shipped driveline files compiled into the
// library (design/study/embedded_files.h) and read by the study readers, so that the files are
// its only definition. Used by the Configuration I study kinds when a study gives no
// [driveline] segments, by the examples and by the tests.

#include <string_view>

#include "design/control/axis_controller.h"
#include "design/robust/ncv_amb_driveline.h"

namespace design::study {

/// The compiled-in path of the built-in Configuration I (the driveline and its U-joint chain).
inline constexpr std::string_view kConfigurationOneFile =
    "studies/drivelines/ah64_config1_ncv.toml";

/// The AH-64 Configuration I driveline of thesis Ch. 4 (Tables 4.1–4.3) as the reduced-model
/// specification of the AMB–NCV closed loop: kConfigurationOneFile read as a study reads it
/// (structure, AMBs of Table 4.2, the U-joint chain, 20 modes), with the AMBs as sites that the
/// builder adds to the structure (robust::AddAmbsToSpec). Deterministic; throws only if the
/// compiled-in file is broken (a defect caught by the tests).
robust::NcvAmbDrivelineSpec ConfigurationOneSpec();

/// The decentralised PID of the same file's [driveline.controller] (Table 4.5: kp = 15000 A/m,
/// kd = 175 A·s/m, ki = 1000 A/(m·s), ideal amplifier).
control::AxisControllerOptions ConfigurationOneController();

}  // namespace design::study
