#pragma once
// Steady unbalance response vs spin speed and the API 684 amplification factor of each peak.
//
// A point unbalance m e at phase alpha on a rotating node produces the synchronous forward force
//   f_v = m e Omega^2 cos(Omega t + alpha),  f_w = m e Omega^2 sin(Omega t + alpha),
// i.e. the complex amplitudes F_v = m e Omega^2 e^{i alpha}, F_w = -i F_v with q = Re(Q e^{i Omega
// t}). The response solves (K(Omega) - Omega^2 M + i Omega C(Omega)) Q = F at each speed.

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "design/analysis/modes.h"

namespace design::analysis {

/// A point unbalance.
struct PointUnbalance {
  model::Station at;           ///< rotating station
  double magnitude_kg_m{0.0};  ///< m e [kg m] (1 g mm = 1e-6 kg m)
  double phase_rad{0.0};       ///< angle from +y towards +z at t = 0 [rad]
};

/// A response output: one DOF at a station.
struct ResponseOutput {
  model::Station at;                      ///< where
  model::Dof dof{model::Dof::kLateralY};  ///< which DOF
};

/// Unbalance response: complex amplitude of every output at every speed.
struct UnbalanceResponseResult {
  Status status{Status::kFailure};
  std::string message;           ///< failure reason or summary
  Eigen::VectorXd speeds_rad_s;  ///< [rad/s]
  Eigen::MatrixXcd amplitude;    ///< outputs x speeds, Q_out with q = Re(Q e^{i Omega t}) [m, rad]
};

/// Unbalance response on a speed grid (any order). Fails (status) if the dynamic stiffness
/// is singular at a speed (an undamped resonance hit exactly).
UnbalanceResponseResult UnbalanceResponse(const model::RotorModel& model,
                                          const std::vector<PointUnbalance>& unbalances,
                                          const std::vector<ResponseOutput>& outputs,
                                          const Eigen::VectorXd& speeds_rad_s);

/// Synchronous force vector (reduced DOFs) of a set of point unbalances at a speed.
Eigen::VectorXcd UnbalanceForce(const model::RotorModel& model,
                                const std::vector<PointUnbalance>& unbalances, double speed_rad_s);

/// One resonance peak of a response magnitude curve (API 684 / API 617 half-power method).
struct ResponsePeak {
  double speed_rad_s{0.0};             ///< N_c, peak speed (parabolic refinement) [rad/s]
  double amplitude{0.0};               ///< peak magnitude (units of the curve)
  double lower_half_power_rad_s{0.0};  ///< N_1, where the magnitude falls to peak / sqrt(2)
  double upper_half_power_rad_s{0.0};  ///< N_2
  double amplification_factor{0.0};    ///< AF = N_c / (N_2 - N_1) [-]
  bool complete{false};                ///< false if a half-power point lies outside the grid
};

/// Options of FindResponsePeaks.
struct PeakOptions {
  /// A local maximum counts as a peak if it exceeds both neighbouring minima by this factor
  /// (the half-power level needs at least sqrt(2)) [-].
  double min_prominence{1.4142135623730951};
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// Peaks of |amplitude| on an increasing speed grid with their half-power points (linear
/// interpolation between samples) and the API 684 amplification factor.
std::vector<ResponsePeak> FindResponsePeaks(const Eigen::VectorXd& speeds_rad_s,
                                            const Eigen::VectorXd& magnitude,
                                            const PeakOptions& options = {});

/// API 617 / API 684 separation margin of a peak from the operating range [N_min, N_max]:
/// 100 (N_min - N_c) / N_min below the range, 100 (N_c - N_max) / N_max above it, and minus the
/// distance to the nearer limit (same normalisation) when the peak lies inside the range [%].
double SeparationMarginPercent(double peak_speed_rad_s, double min_operating_rad_s,
                               double max_operating_rad_s);

}  // namespace design::analysis
