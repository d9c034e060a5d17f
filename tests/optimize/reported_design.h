#pragma once
// A design as a pid_optimization results.json reports it, re-evaluated with the library: its
// controller, and its robust stability over a box by robust::EvaluateRobustStability (the
// library's box loop, not the study's journalled sweep) at the studies' multiplier tolerance.

#include <nlohmann/json.hpp>

#include "design/robust/robust_stability.h"

namespace design::testing {

inline control::AxisControllerOptions ReportedController(const nlohmann::json& design) {
  control::AxisControllerOptions c;
  c.pid.kp_A_m = design["kp_A_m"];
  c.pid.kd_A_s_m = design["kd_A_s_m"];
  c.pid.ki_A_m_s = design["ki_A_m_s"];
  return c;
}

inline robust::RobustStabilityResult ReportedFullBox(const robust::NcvAmbDriveline& d,
                                                     const robust::OperatingBoxKinematics& kin,
                                                     const nlohmann::json& design) {
  robust::RobustStabilityOptions ro;
  ro.floquet.multiplier_tolerance = 1e-6;
  robust::StabilityWorkspace ws;
  return robust::EvaluateRobustStability(
      d, kin, control::UniformFeedback(d.ambs(), ReportedController(design)), ro, &ws);
}

}  // namespace design::testing
