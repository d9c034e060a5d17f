#pragma once
// The typed results of the `rotordynamics` study and their results.json form.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "design/analysis/campbell.h"
#include "design/analysis/misalignment.h"
#include "design/analysis/unbalance.h"

namespace design::study {

/// What a `rotordynamics` study reports: the model, and each analysis that the study file asks
/// for (absent when not asked for). An analysis that failed carries its message and nothing else.
struct RotordynamicsStudyResults {
  /// The FE model.
  struct Model {
    int dofs{};                           ///< DOFs [-]
    std::size_t nodes{};                  ///< nodes [-]
    std::vector<std::string> segments{};  ///< segment names, in order
    std::string ambs{};  ///< how [[driveline.ambs]] entered the model (empty: none, not written)
  };
  /// Undamped and damped modes.
  struct Modes {
    std::string undamped_message{};  ///< the undamped solve's message
    /// The undamped solve succeeded: the frequencies and the damped part below are written.
    bool undamped_success{false};
    std::vector<double> undamped_frequencies_rad_s{};  ///< [rad/s] (written in Hz)
    double damped_speed_rad_s{};                       ///< [rad/s] (written in RPM)
    std::string damped_message{};                      ///< the damped solve's message
  };
  /// A critical speed of the Campbell diagram with its separation margin.
  struct CriticalSpeed {
    analysis::CriticalSpeed speed{};     ///< the crossing (branch 0-based; written 1-based)
    double separation_margin_percent{};  ///< from the operating range [%] (NaN: none given)
  };
  /// The Campbell diagram's summary.
  struct Campbell {
    std::string message{};  ///< the diagram's message
    bool success{false};    ///< the diagram succeeded: the fields below are written
    std::vector<CriticalSpeed> critical_speeds{};    ///< those of branches with ζ < 0.7
    int crossings_of_overdamped_branches_omitted{};  ///< crossings of branches with ζ >= 0.7
  };
  /// A peak of an unbalance response with the API 617 check.
  struct Peak {
    analysis::ResponsePeak peak{};  ///< the peak (amplitude [m])
    bool has_margin{false};         ///< an operating range was given: the margins below are written
    double separation_margin_percent{};        ///< [%]
    double api_617_required_margin_percent{};  ///< [%]; met when the margin is at least this
  };
  /// The unbalance response's summary.
  struct Unbalance {
    std::string message{};  ///< the response's message
    bool success{false};    ///< the response succeeded: the peaks are written
    /// The peaks of each output, by output name in output order.
    std::vector<std::pair<std::string, std::vector<Peak>>> peaks{};
  };
  /// One static load case.
  struct LoadCase {
    std::string name{};          ///< the load case
    std::string message{};       ///< the solve's message
    bool success{false};         ///< the solve succeeded: the fields below are written
    double max_abs_v_m{};        ///< largest |v| along the rotating shaft [m]
    double max_abs_w_m{};        ///< largest |w| along the rotating shaft [m]
    double relative_residual{};  ///< of the static solve [-]
  };
  /// The coupling-misalignment influence coefficients.
  struct Influence {
    analysis::MisalignmentInfluence coefficients{};  ///< resolved (when error is empty)
    bool computed{false};  ///< computed from the model (not given in the study file)
    std::string error{};   ///< why they could not be resolved (empty: they were)
  };
  /// Static equilibrium and influence coefficients.
  struct Static {
    double speed_rad_s{};                               ///< [rad/s] (written in RPM)
    std::vector<LoadCase> load_cases{};                 ///< in study-file order
    std::optional<Influence> influence_coefficients{};  ///< when asked for
  };

  Model model{};                         ///< the FE model
  std::optional<Modes> modes{};          ///< [modes]
  std::optional<Campbell> campbell{};    ///< [campbell]
  std::optional<Unbalance> unbalance{};  ///< [unbalance]
  std::optional<Static> statics{};       ///< [static] (written as "static")
};

/// {model, modes, campbell, unbalance, static}, each analysis present when asked for; a
/// separation margin without an operating range is written as null.
nlohmann::json ToJson(const RotordynamicsStudyResults& r);

}  // namespace design::study
