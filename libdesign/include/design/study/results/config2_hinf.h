#pragma once
// The typed result of a `config2_hinf` study (the Configuration II H∞ feedback of thesis Ch. 5.4
// and, with a `[savc]` table, the SAVC of Ch. 5.5–5.6 on that loop) and its results.json form,
// written once. Speeds are held in rad/s and written in RPM, vibration held in m and written in
// µm, as results.json has always printed them.

#include <Eigen/Dense>
#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "design/parametric/config2_hinf.h"
#include "design/parametric/config2_savc.h"

namespace design::study {

/// One listed SAVC effort weight judged over every evaluated speed.
struct Config2SavcWeightSummary {
  double effort_weight_m2_A2{};  ///< w_eff [m²/A²]
  /// The smallest δT_max = min(δT_stab, δT_conv) over the speeds [°F] (+∞: never limited).
  double min_dT_max_degF{std::numeric_limits<double>::infinity()};
  bool meets_required_margin{};  ///< min_dT_max_degF ≥ the required margin
};

/// The SAVC part of a `config2_hinf` study.
struct Config2SavcStudyResults {
  /// The options the SAVC was judged with (the weights, the imbalance, the temperature band).
  parametric::Config2SavcOptions options{};
  double required_margin_degF{};  ///< the δT_max the smallest w_eff must reach everywhere [°F]
  /// The speeds evaluated: the listed ones and the critical speeds, ascending [rad/s].
  std::vector<double> speeds_rad_s{};
  /// The SAVC analysis at each of speeds_rad_s (only the nominal loop where it is unstable).
  std::vector<parametric::Config2SavcPoint> points{};
  std::vector<Config2SavcWeightSummary> per_weight{};  ///< in the options' order
  /// The smallest listed w_eff meeting the required margin at every speed [m²/A²].
  std::optional<double> smallest_listed_weight_m2_A2{};
  /// The bisected threshold w_eff* below the smallest listed passing weight; set when the search
  /// ran without an error (its `found` says whether a failing end was found).
  std::optional<parametric::EffortWeightThreshold> threshold{};
  double threshold_relative_tolerance{};  ///< the bisection's tolerance on w_eff* [-]
  std::string threshold_error{};          ///< why the search stopped, when it threw
  /// Transmission-zero critical speeds of the control path u_SAVC → y.
  std::vector<parametric::TransmissionZeroSpeed> critical_speeds{};
  /// Distance of the nearest critical speed from the design speed (+∞: none) [rad/s].
  double nearest_critical_speed_distance_rad_s{std::numeric_limits<double>::infinity()};
  bool all_confirmed{};  ///< every speed's margins confirmed (and every loop nominally stable)
};

/// What a `config2_hinf` study found.
struct Config2HinfStudyResults {
  int lateral_modes{};                        ///< modes of the temperature model (2x as states) [-]
  Eigen::VectorXd modal_frequencies_rad_s{};  ///< the model's modal frequencies [rad/s]
  double law_lower_degF{};                    ///< the temperature law's range, lower end [°F]
  double law_upper_degF{};                    ///< the temperature law's range, upper end [°F]
  double design_speed_rad_s{};                ///< the speed the controller is designed at [rad/s]
  double measurement_unit_m{};                ///< the synthesis' unit of y [m]
  /// The design: synthesis (γ [1/°F]), plant, margins at the design speed, controller in SI.
  parametric::Config2HinfDesign design{};
  /// The design-speed controller's margins at each listed speed (empty when synthesis failed).
  std::vector<parametric::Config2Margins> vs_speed{};
  bool all_confirmed{};  ///< the design's and every listed speed's margins confirmed
  std::optional<Config2SavcStudyResults> savc{};  ///< set with a `[savc]` table
};

/// {model, design_speed_rpm, synthesis, thesis} and, when the synthesis gave a controller,
/// {design, controller_si, vs_speed, all_confirmed} and, with SAVC, {savc: {speeds_rpm_evaluated,
/// imbalance, temperature_band_degF, ..., per_weight, smallest_*,
/// transmission_zero_critical_speeds, vs_speed, all_confirmed, thesis}}. Non-finite numbers are
/// written as null.
nlohmann::json ToJson(const Config2HinfStudyResults& r);

}  // namespace design::study
