#pragma once
// Diagonal similarity balancing (Parlett & Reinsch 1969, as LAPACK's xGEBAL without permutations):
// B = D⁻¹ F D with D a diagonal of powers of two that makes row and column norms comparable. The
// AMB closed loop mixes metres, amperes and integrator states in m·s, so ‖E⁻¹A‖ reaches 1e9
// while its slow eigenvalues are ~0.1 s⁻¹; without balancing, eigenvalues and frequency
// responses lose six digits or more.

#include <Eigen/Core>

namespace design::control::internal {

/// Balances `f` in place (f ← D⁻¹ f D) and returns the diagonal of D.
Eigen::VectorXd BalanceInPlace(Eigen::MatrixXd* f);

}  // namespace design::control::internal
