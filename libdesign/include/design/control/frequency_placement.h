#pragma once
// Frequency placement of the closed-loop modes away from the running-speed orders: the smallest
// relative separation  min |f_mode − k f_run| / f_mode  over the lightly damped modes below a
// frequency cap, over the orders k of a list and over the speeds of an operating band — the
// quantity API 684 / API 617 separation margins bound (there as a speed margin of each critical
// speed from the operating range; here per order, from each mode's damped frequency at each speed
// of the band, which also covers the 2Ω forcing of NCV couplings).
//
// Why the orders 1 and 2 by default: 1× is the imbalance (thesis Eq. 4.5) and 2× the
// twice-per-revolution kinematic forcing of a U-joint under misalignment (Eq. 2.8–2.12, the
// terms of period π/Ω); 4× is the next NCV harmonic, of second order in the misalignment angle
// (add it to `orders` when the misalignment is large). Parametric (combination) resonances
// 2Ω = ω_i ± ω_j are not single-mode separations and are left to the Floquet analysis.

#include <string>
#include <vector>

#include "design/control/closed_loop_modes.h"
#include "design/control/synchronous_response.h"

namespace design::control {

/// Options of FrequencyPlacement.
struct FrequencyPlacementOptions {
  /// Nominal operating speed Ω_0 [rad/s], > 0 (Configuration I: 4815 RPM = 504.2 rad/s).
  double operating_speed_rad_s{504.2367828};
  /// Half-width of the operating band as a fraction of Ω_0: speeds in [Ω_0(1 − b), Ω_0(1 + b)]
  /// [-], in [0, 1).
  double band_fraction{0.05};
  /// Speeds sampled uniformly over the band, ends included (1: Ω_0 only) [-], ≥ 1.
  int band_points{5};
  /// Running-speed orders k [-], each ≥ 1, at least one.
  std::vector<int> orders{1, 2};
  /// Only modes with damped frequency |Im λ|/2π at or below this cap count [Hz], ≥ 0; 0 selects
  /// (max order + 1) × the top band speed in Hz (a mode that far above every order line is
  /// separated by more than 1/(k_max + 1) relative anyway).
  double max_frequency_hz{0.0};
  /// Modes with damping ratio above this are not resonant enough to need a separation (API 684:
  /// amplification factor AF ≈ 1/(2ζ) < 2.5, i.e. ζ > 0.2, is "critically damped") [-], [0, 1].
  double max_damping_ratio{0.2};

  /// Checks the numbers; names the bad field.
  bool IsValid(std::string* error) const;
};

/// The separation of one mode from one order line at one speed.
struct OrderSeparation {
  int order{0};                   ///< k
  double speed_rad_s{0.0};        ///< Ω at which it is smallest [rad/s]
  double mode_frequency_hz{0.0};  ///< the mode's damped frequency there [Hz]
  double damping_ratio{0.0};      ///< the mode's damping ratio [-]
  /// |f_mode − k Ω/2π| / f_mode [-]; 0 where the order line crosses the mode inside the band.
  double separation{0.0};
  /// The order line crosses this mode between two band samples (separation set to 0).
  bool crossing{false};
};

/// Result of FrequencyPlacement.
struct FrequencyPlacementResult {
  /// The smallest separation over modes, orders and band speeds [-]; +inf if no mode qualifies
  /// (every mode overdamped, above the cap, or none at all).
  double min_separation{0.0};
  OrderSeparation worst{};             ///< where it is (meaningless when none qualifies)
  int modes_considered{0};             ///< qualifying modes at the operating speed Ω_0's sample
  std::vector<double> speeds_rad_s{};  ///< the band samples [rad/s]
  double max_frequency_hz{0.0};        ///< the cap used [Hz]
  std::string message{};               ///< one-line summary
};

/// The separation from modes given at the band speeds: `modes_per_speed[s]` are the closed-loop
/// modes (ClosedLoopModes) at `speeds_rad_s[s]`, which must be the band samples of
/// BandSpeeds(options) (ascending). A crossing between consecutive samples is detected for modes
/// matched by rank (sorted by damped frequency) when both samples have the same number of
/// qualifying modes. Throws InputError on invalid options or mismatched sizes.
FrequencyPlacementResult FrequencyPlacement(
    const std::vector<double>& speeds_rad_s,
    const std::vector<std::vector<ClosedLoopMode>>& modes_per_speed,
    const FrequencyPlacementOptions& options);

/// The band samples of `options` [rad/s], ascending.
std::vector<double> BandSpeeds(const FrequencyPlacementOptions& options);

/// The separation of the modes of the LTI closed loop of `plant(Ω)` under `feedback` at the
/// band speeds (one eigenvalue problem per sample).
FrequencyPlacementResult EvaluateFrequencyPlacement(const PlantAtSpeed& plant,
                                                    const AmbFeedback& feedback,
                                                    const FrequencyPlacementOptions& options);

}  // namespace design::control
