#pragma once
// The typed result of an `avc` study (Configuration I under PID + MHAVC over the operating box,
// thesis Ch. 4.3: ρ(Λ) per point and weight, σ per weight, the converged levels and the coil
// drive they ask for) and its results.json form, written once. The per-point table goes to
// avc_points.csv, not here.

#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "design/robust/avc_box.h"
#include "design/robust/harmonic_response.h"

namespace design::study {

/// What an `avc` study found.
struct AvcStudyResults {
  int num_harmonics{};  ///< n_h, harmonics the MHAVC acts on [-]
  robust::AvcEstimate estimate{robust::AvcEstimate::kStandstillPlant};  ///< where T̂ comes from
  std::size_t points{};                       ///< operating points of the box [-]
  int truncation_not_settled_points{};        ///< points whose state truncation did not settle [-]
  std::vector<robust::AvcWeights> weights{};  ///< the weights judged, in the study's order
  /// Over the box: the unsteady points, σ and the worst converged levels per weight (in the
  /// order of `weights`), and the PID-alone worst levels. Its `points` (the per-point levels)
  /// are in avc_points.csv, not in results.json.
  robust::AvcBoxResult summary{};
  /// The smallest w_eff with σ < 1, NaN when none [m²/A²].
  double smallest_robust_effort_weight_m2_A2{std::numeric_limits<double>::quiet_NaN()};
};

/// {num_harmonics, estimate, points, unsteady_points, truncation_not_settled_points, pid_alone
/// {worst_rms_vibration_m, worst_peak_vibration_m, worst_rms_current_A, worst_peak_current_A,
/// worst_peak_coil_voltage_V, worst_peak_slew_rate_A_per_s, worst_peak_coil_power_W,
/// worst_amplifier_limit_ratio, worst_peak_motional_voltage_V}, weights [{performance_weight,
/// effort_weight_m2_A2, sigma ("inf" when infinite), robustly_convergent (σ < 1), and the same
/// nine worst levels}], smallest_robust_effort_weight_m2_A2 (null when none)}. The coil levels
/// are the summary's worst coil drive (robust/coil_drive.h: coil voltage with the motional
/// term [V], slew rate [A/s], coil power [W], the largest ratio to the AMBs' stated amplifier
/// limits [-], and the motional voltage's own peak max |c dx/dt| [V]: how much of the coil
/// voltage the rotor's motion at the coil planes accounts for).
nlohmann::json ToJson(const AvcStudyResults& r);

}  // namespace design::study
