#pragma once
// The typed result of a `floquet` study (the Floquet stability of a user's periodic system) and
// its results.json form, written once.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "design/floquet/floquet.h"

namespace design::study {

/// What a `floquet` study found: the system's size and period, and either the Floquet analysis
/// or, for `frozen = true`, the frozen-phase worst case (exactly one of the two is set).
struct FloquetStudyResults {
  int states{};       ///< n, states of E(t) x' = A(t) x [-]
  double period_s{};  ///< T, the base period of the coefficients [s]
  /// The Floquet analysis (multipliers, exponents, verdict); unset for a frozen-phase study.
  std::optional<floquet::FloquetResult> floquet{};
  /// The zero-speed worst case over the frozen phase; set only for a frozen-phase study.
  std::optional<floquet::FrozenPhaseResult> frozen_phase{};
};

/// "stable", "unstable" or "marginal".
std::string FloquetVerdictName(floquet::Verdict v);

/// {states, period_s} and, for the Floquet analysis, {status, message, summary, verdict,
/// max_real_exponent_per_s, spectral_radius, steps_per_base_period, period_multiplicity,
/// estimated_multiplier_error, multipliers: [{multiplier [re, im], abs, exponent_per_s [re, im],
/// frequency_rad_s, nominal_mode, participation, convergence_error}]}; for the frozen phase
/// {frozen_phase: {message, worst_phase_rad, max_real_exponent_per_s, verdict}}.
nlohmann::json ToJson(const FloquetStudyResults& r);

}  // namespace design::study
