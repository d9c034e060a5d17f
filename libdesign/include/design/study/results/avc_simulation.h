#pragma once
// The typed result of an `avc_simulation` study (Configuration I under PID + sampled MHAVC in the
// time domain, Figs. 4.18–4.21) and its results.json form, written once. The time histories,
// orbits, harmonics and per-revolution/per-update tables go to CSV files, not here.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>

namespace design::study {

/// The simulation's last window against the harmonic-balance prediction of the converged MHAVC.
struct AvcSimulationPrediction {
  double spectral_radius_with_hold{};    ///< ρ(Λ) of the update with the zero-order hold [-]
  double spectral_radius_continuous{};   ///< ρ(Λ) with the continuous input [-]
  double converged_rms_vibration_m{};    ///< predicted converged RMS vibration (hold) [m]
  double converged_rms_current_A{};      ///< predicted converged RMS control current (hold) [A]
  double last_window_rms_vibration_m{};  ///< RMS vibration of the last update window [m]
  /// |Y_last − Y_c| / |Y_PID| over harmonics 1..n_h [-].
  double last_window_vs_prediction_relative_to_pid{};
  double last_input_vs_prediction_relative{};  ///< |U_last − U_c| / |U_c| [-]
  /// The continuous input's converged levels (what the avc kind and the avc_* evaluators
  /// compute) [m], [A].
  double converged_rms_vibration_continuous_m{};
  double converged_rms_current_continuous_A{};
};

/// What an `avc_simulation` study found.
struct AvcSimulationStudyResults {
  int states{};                        ///< states of the simulated loop [-]
  int steps_per_sample{};              ///< ETDRK4 steps per controller sample [-]
  double step_s{};                     ///< the integration step [s]
  double explicit_rate_bound_per_s{};  ///< bound on the explicit part's rate [1/s]
  double estimator_window_s{};         ///< the HFC estimator's window [s]
  int estimator_revolutions{};         ///< revolutions in that window [-]
  std::size_t updates{};               ///< MHAVC updates made [-]
  int saturated_samples{};             ///< samples with an axis at its current limit [-]
  int contact_samples{};               ///< samples with a journal beyond its backup gap [-]
  double peak_radius_m{};              ///< largest journal orbit radius [m]
  double peak_control_current_A{};     ///< largest control current [A]
  /// RMS vibration under the PID alone (harmonic balance), when that solve succeeded [m].
  std::optional<double> pid_alone_rms_vibration_m{};
  /// Set when a prediction was made and at least one update happened.
  std::optional<AvcSimulationPrediction> prediction{};
  /// ρ of the sampled-and-held feedback on the averaged loop, for a sampled feedback [-].
  std::optional<double> sampled_feedback_spectral_radius{};
};

/// {states, steps_per_sample, step_s, explicit_rate_bound_per_s, estimator_window_s,
/// estimator_revolutions, updates, saturated_samples, contact_samples, peak_radius_m,
/// peak_control_current_A} and, where set, pid_alone_rms_vibration_m, prediction {...} and
/// sampled_feedback_spectral_radius.
nlohmann::json ToJson(const AvcSimulationStudyResults& r);

}  // namespace design::study
