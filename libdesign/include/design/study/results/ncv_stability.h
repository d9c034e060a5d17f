#pragma once
// The typed result of an `ncv_stability` study (the non-dimensional two-segment driveline of
// thesis Ch. 3: nominal whirl speeds and Floquet stability maps) and its results.json form,
// written once. Speeds and frequencies are non-dimensional (units of the first pinned–pinned
// bending frequency, Eq. 3.22–3.25), as the model states them.

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "design/robust/two_segment_driveline.h"

namespace design::study {

/// The headline whirl onset at one damper value (Fig. 3.2, Eq. 3.27).
struct NcvWhirlOnset {
  double damper_cd{};          ///< c_d, the non-dimensional damper coefficient [-]
  double whirl_speed_mode1{};  ///< lowest N.D. speed with a positive real part, mode 1 [-]
  double closed_form_mode1{};  ///< sqrt(k/(r(m r - g))) for mode 1 [-]
  double thesis_eq3_27{};      ///< f1 (1 + c_d/(2 ζ)) as printed [-]
};

/// One unstable interval of one line of a map (speeds ascending).
struct NcvUnstableInterval {
  double first_unstable{};  ///< lowest unstable speed on the axis [N.D.]
  double last_unstable{};   ///< highest unstable speed of the run [N.D.]
  double lower_edge{};      ///< half-way to the stable point below (or the axis start) [N.D.]
  double upper_edge{};      ///< half-way to the stable point above (or the axis end) [N.D.]
  std::size_t points{};     ///< unstable speed points in the run [-]
};

/// One line of a slice: the y value it stands at (exactly one of the two is set) and its
/// unstable intervals over speed.
struct NcvMapLine {
  std::optional<double> misalignment_deg{};  ///< offset misalignment δ = −γ [deg]
  std::optional<double> torque_fraction{};   ///< τ / τ_max [-]
  std::vector<NcvUnstableInterval> unstable_intervals{};
};

/// One slice of a map: a damper value and the fixed value of the other axis (exactly one of the
/// two is set: the torque fraction when misalignment is the slice's y axis).
struct NcvMapSlice {
  std::string csv{};                         ///< the slice's CSV file name
  double damper_cd{};                        ///< c_d [-]
  std::optional<double> torque_fraction{};   ///< τ / τ_max [-]
  std::optional<double> misalignment_deg{};  ///< δ = −γ [deg]
  std::vector<NcvMapLine> lines{};
};

/// One Floquet stability map.
struct NcvMapResults {
  std::string title{};
  std::size_t speed_points{};  ///< points of the refined speed axis [-]
  /// The combination speeds of Eq. 3.31 the speed axis was refined around.
  std::vector<robust::CombinationSpeed> combination_speeds{};
  std::vector<NcvMapSlice> slices{};
};

/// What an `ncv_stability` study found (the parts done so far, for a resumed or sharded run).
struct NcvStabilityStudyResults {
  robust::TwoSegmentModalModel model{};  ///< the reference model (the study's damper)
  /// τ_max / k_φ, the static wind-up at the largest torque [rad].
  double static_windup_at_max_torque_rad{};
  /// Onsets without damper and at c_d = 0.003; empty until the whirl sweep is complete.
  std::vector<NcvWhirlOnset> whirl{};
  std::map<std::string, NcvMapResults> maps{};  ///< by map name, the complete ones
};

/// Shortest "%g" text of a number (names the whirl entries, files and labels).
std::string ShortestG(double x);

/// {model: {bending_frequency_1, bending_frequency_2, torsion_frequency, torsion_stiffness,
/// max_torque, static_windup_at_max_torque_rad, num_modes, coordinates, note}}, whirl:
/// {"cd_<c_d>": {whirl_speed_mode1, closed_form_mode1, thesis_eq3_27}} when done, and maps:
/// {name: {title, speed_points, combination_speeds [{speed, harmonic, sum, label}], slices [{csv,
/// damper_cd, torque_fraction | misalignment_deg, lines [{misalignment_deg | torque_fraction,
/// unstable_intervals [{first_unstable, last_unstable, lower_edge, upper_edge, points}]}]}]}}.
nlohmann::json ToJson(const NcvStabilityStudyResults& r);

}  // namespace design::study
