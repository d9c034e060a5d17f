#pragma once
// Frequency responses of the closed loop: any input–output pair of a descriptor system, and the
// per-axis sensitivity function with the other loops closed, graded into the ISO 14839-3 zones.

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "design/control/closed_loop.h"

namespace design::control {

/// G(jω) = C (jωE − A)⁻¹ B + D for every ω [rad/s] of `omega_rad_s`, E nonsingular. The pencil is
/// reduced once to Hessenberg form (E⁻¹A = Q H Qᵀ, after Laub 1981), so each frequency costs
/// O(n_x²) per input instead of a dense O(n_x³) factorisation. `D` may be empty (zero).
std::vector<Eigen::MatrixXcd> DescriptorFrequencyResponse(
    const Eigen::MatrixXd& E, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
    const Eigen::MatrixXd& C, const Eigen::MatrixXd& D, const std::vector<double>& omega_rad_s);

/// The ISO 14839-3 evaluation zones of the peak sensitivity (|S|max, linear): A ≤ 3, B ≤ 4,
/// C ≤ 5, D above (newly commissioned machines are expected in zone A or B).
enum class IsoZone { kA, kB, kC, kD };

/// The zone of a peak sensitivity magnitude.
IsoZone IsoSensitivityZone(double peak_sensitivity);
/// 'A', 'B', 'C' or 'D'.
char IsoZoneLetter(IsoZone zone);

/// The sensitivity of one control axis with all other loops closed.
struct AxisSensitivity {
  /// S_j(jω) = ∂(c_j + u_j)/∂u_j: the total current command's response to a command injected at
  /// axis j; equals 1/(1 + L_j) with L_j that axis's loop gain broken at the command.
  std::vector<std::complex<double>> sensitivity{};
  /// L_j(jω) = 1/S_j − 1, the return ratio of axis j with the other loops closed (a pole of the
  /// loop shows as S_j = 0 and an infinite L_j).
  std::vector<std::complex<double>> loop_gain{};
  double peak_magnitude{};    ///< max |S_j| over the given frequencies [-]
  double peak_omega_rad_s{};  ///< where that maximum is [rad/s]
  IsoZone zone{IsoZone::kA};  ///< IsoSensitivityZone(peak_magnitude)
};

/// Sensitivities of every axis of a closed loop.
struct SensitivityResult {
  std::vector<double> omega_rad_s{};    ///< the evaluation frequencies [rad/s]
  std::vector<AxisSensitivity> axes{};  ///< one per control axis, in axis order
  int worst_axis{-1};                   ///< axis with the largest peak
  double worst_peak_magnitude{};        ///< that peak [-]
  IsoZone worst_zone{IsoZone::kA};      ///< its zone
  /// One line per axis: peak, frequency in Hz and zone. The peak is only as good as the
  /// frequency grid; the closed loop must be stable for S to mean anything (not checked here).
  std::string BriefReport() const;
};

/// S_j for every axis j of `loop` at the frequencies `omega_rad_s` (> 0, any order), from the
/// closed-loop state space: S(jω) = C_c (jωE − A)⁻¹ B_u + I, diagonal entries.
SensitivityResult AxisSensitivities(const ClosedLoop& loop, const std::vector<double>& omega_rad_s);

/// The sensitivity peak of `loop` found by refinement rather than read off a grid.
struct RefinedSensitivityPeak {
  double magnitude{};    ///< max |S_j| over the axes [-]
  double omega_rad_s{};  ///< where [rad/s]
  int axis{-1};          ///< which axis
  /// The maximum sits at an end of the grid: the true peak lies outside it (widen the grid),
  /// and `magnitude` is only a lower bound.
  bool at_grid_end{false};
};

/// The largest |S_j| of any axis of `loop` near `grid` (> 0, ascending): a lightly damped
/// mode's resonance is narrower than any practical log grid (2ζ relative), so the grid is
/// augmented with the damped frequencies of the loop's poles inside it, and the maximum of that
/// grid refined by golden-section search in log ω between its two neighbours (to 1e-6 in ln ω).
RefinedSensitivityPeak FindSensitivityPeak(const ClosedLoop& loop, const std::vector<double>& grid);

/// n log-spaced frequencies from `low` to `high` (both > 0, inclusive) [same unit as given].
std::vector<double> LogSpace(double low, double high, int n);

}  // namespace design::control
