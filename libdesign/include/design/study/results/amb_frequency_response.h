#pragma once
// The typed results of the `amb_frequency_response` study and their results.json form.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "design/control/closed_loop_modes.h"
#include "design/control/frequency_response.h"

namespace design::study {

/// What an `amb_frequency_response` study reports: the AMB closed loop at one speed, its modes,
/// the refined sensitivity peak per axis and, optionally, the modal-reduction convergence.
struct AmbFrequencyResponseStudyResults {
  /// The model the closed loop was assembled on.
  struct Model {
    int dofs{};                 ///< DOFs of the FE model [-]
    int closed_loop_states{};   ///< states of the closed loop [-]
    std::string description{};  ///< the FE model or the modal reduction, in words
    double speed_rad_s{};       ///< the study speed [rad/s] (written as speed_rpm)
    bool modal{false};          ///< a modal reduction: the two frequencies below are written
    double highest_retained_frequency_Hz{};  ///< highest retained basis mode [Hz] (modal only)
    double first_truncated_frequency_Hz{};   ///< first truncated basis mode [Hz] (modal only)
  };
  /// The refined |S| peak of one AMB axis (the other loops closed).
  struct AxisPeak {
    std::string axis{};                           ///< "<amb>_b2" or "<amb>_b3"
    double peak_magnitude{};                      ///< refined peak of |S_j| [-]
    double peak_frequency_rad_s{};                ///< where it lies [rad/s] (written in Hz)
    double coarse_grid_peak_magnitude{};          ///< the maximum of |S_j| on the study's grid [-]
    control::IsoZone zone{control::IsoZone::kA};  ///< ISO 14839-3 zone of the refined peak
  };
  /// The per-axis sensitivity summary.
  struct Sensitivity {
    std::vector<AxisPeak> axes{};  ///< one per closed-loop axis, in axis order
    std::size_t worst_axis{};      ///< index into axes of the largest refined peak
    std::string note{};            ///< how to read the zones (or that the loop is unstable)
  };
  /// One row of the modal-reduction convergence study (num_modes 0: the FE reference).
  struct ConvergenceRow {
    int num_modes{};                         ///< retained modes [-] (0: FE closed loop)
    double highest_retained_frequency_Hz{};  ///< [Hz] (0 for the FE reference)
    bool stable{false};                      ///< its spectral abscissa is negative
    double
        worst_relative_eigenvalue_error{};  ///< max |λ_red − λ_FE| / |λ_FE| over tracked modes [-]
  };
  /// The modal-reduction convergence study.
  struct ModalConvergence {
    std::vector<ConvergenceRow> rows{};  ///< one per [convergence] num_modes, then the FE row
    int tracked_fe_modes{};              ///< lightly damped FE closed-loop modes tracked [-]
  };

  Model model{};                                             ///< the closed loop's model
  double spectral_abscissa_1_s{};                            ///< max Re λ of the closed loop [1/s]
  std::vector<control::ClosedLoopMode> closed_loop_modes{};  ///< the first [modes] count modes
  Sensitivity sensitivity{};                                 ///< per-axis sensitivity peaks
  std::optional<ModalConvergence> modal_convergence{};       ///< when [convergence] is given
};

/// {model, stability, closed_loop_modes, sensitivity, modal_convergence (when present)}; a loop
/// is "stable" when its spectral abscissa is negative.
nlohmann::json ToJson(const AmbFrequencyResponseStudyResults& r);

}  // namespace design::study
