#pragma once
// Frequency response functions of second-order systems M q'' + C q' + K q = B u, y = C_out q:
//
//   H(i w) = (i w)^k C_out (K - w^2 M + i w C)^-1 B     (k = 0, 1, 2: displacement, velocity,
//                                                        acceleration)
//
// with u = Re(U e^{i w t}), y = Re(Y e^{i w t}), Y = H U. The generic form takes any (M, C, K)
// and input / output matrices, so a closed AMB loop written in second-order form (another
// area adds its position stiffness and damping) reuses it; the rotor form builds them from a
// design::model::RotorModel at a spin speed (C(Omega), K(Omega) with gyroscopics and
// rotating-frame damping), so w is the excitation frequency, independent of the spin.
//
// Direct solution at each frequency (dense LU, O(n^3) per frequency): exact also for massless
// DOFs and non-proportional, gyroscopic damping. Mass, damping and stiffness need not be
// symmetric.

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "design/analysis/unbalance.h"

namespace design::analysis {

/// Which derivative of the output the FRF gives.
enum class ResponseQuantity {
  kDisplacement,  ///< receptance [m/N]
  kVelocity,      ///< mobility [m/(N s)]
  kAcceleration,  ///< accelerance [m/(N s^2)]
};

/// Options of the frequency-response functions.
struct FrequencyResponseOptions {
  ResponseQuantity quantity{ResponseQuantity::kDisplacement};  ///< see ResponseQuantity
  /// A frequency where |Z Q - B| > singular_tolerance |B| (Z = K - w^2 M + i w C) fails the
  /// evaluation (an undamped resonance hit exactly) [-].
  double singular_tolerance{1e-6};
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// FRFs at a list of frequencies.
struct FrequencyResponse {
  Status status{Status::kFailure};
  std::string message;              ///< failure reason or summary
  std::vector<double> omega_rad_s;  ///< the excitation frequencies [rad/s]
  /// One outputs x inputs matrix per frequency (same order as omega_rad_s).
  std::vector<Eigen::MatrixXcd> response;
  /// H_oi at every frequency.
  Eigen::VectorXcd Entry(int output, int input) const;
  /// |H_oi| at every frequency.
  Eigen::VectorXd Magnitude(int output, int input) const;
  /// arg H_oi in (-pi, pi] at every frequency [rad].
  Eigen::VectorXd PhaseRad(int output, int input) const;
};

/// FRFs of M q'' + C q' + K q = B u, y = C_out q (B: n x inputs, C_out: outputs x n), at the
/// frequencies `omega_rad_s` (>= 0, any order). Throws InputError for inconsistent sizes.
FrequencyResponse SecondOrderFrequencyResponse(
    const Eigen::MatrixXd& mass, const Eigen::MatrixXd& damping, const Eigen::MatrixXd& stiffness,
    const Eigen::MatrixXd& input_matrix, const Eigen::MatrixXd& output_matrix,
    const std::vector<double>& omega_rad_s, const FrequencyResponseOptions& options = {});

/// A force (or, on a rotation DOF, a moment) input on one DOF at a station.
struct ForceInput {
  model::Station at;                      ///< where
  model::Dof dof{model::Dof::kLateralY};  ///< which DOF it acts on
};

/// FRFs of the rotor at spin speed `speed_rad_s` between force inputs and displacement (or
/// velocity, acceleration) outputs, from model.MatricesAt(speed).
FrequencyResponse RotorFrequencyResponse(const model::RotorModel& model, double speed_rad_s,
                                         const std::vector<ForceInput>& inputs,
                                         const std::vector<ResponseOutput>& outputs,
                                         const std::vector<double>& omega_rad_s,
                                         const FrequencyResponseOptions& options = {});

}  // namespace design::analysis
