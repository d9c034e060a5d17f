#pragma once
// Eigenvalues of the LTI closed loop E ẋ = A x (the zero-speed, zero-torque, aligned case, or any
// fixed operating point): the modal summary of thesis Table 4.6 and the LTI stability test that
// the Floquet analysis must reduce to without periodic terms.

#include <Eigen/Core>
#include <complex>
#include <vector>

#include "design/control/closed_loop.h"

namespace design::control {

/// Eigenvalues of E ẋ = A x, E nonsingular, as eig(D⁻¹ E⁻¹A D) with D a diagonal balancing
/// (Parlett–Reinsch). The balancing matters: the AMB closed loop mixes metres, amperes and
/// integrator states, ‖E⁻¹A‖ reaches 1e9 while slow integrator poles sit near 0.1 s⁻¹.
Eigen::VectorXcd DescriptorEigenvalues(const Eigen::MatrixXd& E, const Eigen::MatrixXd& A);

/// One closed-loop mode.
struct ClosedLoopMode {
  std::complex<double> eigenvalue{};  ///< λ [1/s]
  double frequency_hz{};              ///< |Im λ| / 2π (damped natural frequency) [Hz]
  double natural_frequency_hz{};      ///< |λ| / 2π [Hz]
  double damping_ratio{};             ///< −Re λ / |λ| [-] (1 for a real negative pole)
};

/// The modes of `loop`, one per eigenvalue with Im λ ≥ 0 (complex pairs listed once), sorted by
/// natural frequency.
std::vector<ClosedLoopMode> ClosedLoopModes(const ClosedLoop& loop);

/// One oscillating closed-loop mode with its shape.
struct ClosedLoopModeShape {
  std::complex<double> eigenvalue{};  ///< λ, Im λ > 0 [1/s]
  /// The q block of the eigenvector (rows [0, n) of the state: the plant's coordinates, modal
  /// ones for a reduced plant), unit Euclidean norm; its phase is arbitrary.
  Eigen::VectorXcd plant_shape{};
};

/// The eigenvalues of `loop` with Im λ > 0 and their eigenvectors' q blocks, from the same
/// balanced eigenproblem as ClosedLoopModes (the same eigenvalues, bit for bit), in the eigen
/// solver's order. With a shape, a mode's whirl direction can be told (analysis::ClassifyWhirl
/// on the physical coordinates).
std::vector<ClosedLoopModeShape> ClosedLoopModeShapes(const ClosedLoop& loop);

/// max Re λ over the eigenvalues of `loop` [1/s]: < 0 means asymptotically stable.
double SpectralAbscissa(const ClosedLoop& loop);

}  // namespace design::control
