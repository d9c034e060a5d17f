#pragma once
// The typed result of an `hinf` study (H∞ synthesis of a user's generalised plant) and its
// results.json form, written once.

#include <nlohmann/json.hpp>
#include <optional>

#include "design/hinf/norm.h"
#include "design/hinf/synthesis.h"
#include "design/hinf/zeros.h"

namespace design::study {

/// The synthesised loop's H∞ norm checked by two independent methods.
struct HinfClosedLoopNormCheck {
  hinf::HinfNormResult ab13dd{};  ///< SLICOT AB13DD on the loop as synthesised
  /// The Eigen Hamiltonian bisection on the same loop (the independent check).
  hinf::HinfNormResult hamiltonian_bisection{};
  /// AB13DD on the closed loop of the plant as given (without regularising channels).
  hinf::HinfNormResult plant_as_given{};
  double relative_difference{};  ///< |ab13dd - bisection| / ab13dd [-]
  bool within_gamma_bracket{};   ///< gamma_lower (1 - 1e-9) <= ab13dd <= gamma (1 + 1e-9)
};

/// What an `hinf` study found.
struct HinfStudyResults {
  int states{};                           ///< n, states of the generalised plant [-]
  int disturbances{};                     ///< m1, inputs w [-]
  int controls{};                         ///< m2, inputs u [-]
  int performance_outputs{};              ///< p1, outputs z [-]
  int measurements{};                     ///< p2, outputs y [-]
  hinf::HinfSynthesisResult synthesis{};  ///< γ, the controller, the closed loop
  /// Transmission zeros of the control path u -> y (G22): what feedback cannot move [1/s].
  hinf::ZerosResult control_path_zeros{};
  double relative_tolerance{};  ///< the γ-iteration's tolerance as asked [-]
  /// Set when the synthesis gave a controller (status ok or not converged).
  std::optional<HinfClosedLoopNormCheck> closed_loop_norm{};
};

/// True when the synthesis gave a controller worth reporting (ok or not converged).
bool HasController(const hinf::HinfSynthesisResult& r);

/// {states, disturbances, controls, performance_outputs, measurements, status, message, summary,
/// control_path_zeros_per_s: [[re, im]...]} and, with a controller, {gamma, gamma_lower,
/// cheap_lower_bound, initial_gamma_given, initial_gamma_used, sb10fd_calls, relative_tolerance,
/// rcond [4], regularization {control_weight_used, measurement_noise_weight_used,
/// gamma_at_tenth_weights (null when not computed)}, controller {A, B, C, D} (arrays of rows),
/// closed_loop_spectral_abscissa_per_s} and, with the check, closed_loop_norm {ab13dd,
/// hamiltonian_bisection, relative_difference, peak_frequency_rad_s, plant_as_given_ab13dd,
/// within_gamma_bracket}.
nlohmann::json ToJson(const HinfStudyResults& r);

}  // namespace design::study
