#pragma once
// Private to design::analysis: the synchronous steady-state solve shared by the unbalance and
// the general synchronous-excitation responses.

#include <Eigen/Dense>
#include <algorithm>
#include <complex>
#include <sstream>
#include <string>

#include "design/model/rotor_model.h"

namespace design::analysis::internal {

/// Solves the synchronous response (K(Ω) − Ω² M + iΩ C(Ω)) Q = F at spin speed Ω (the
/// excitation turns with the shaft). Returns false, with a message, when the dynamic stiffness
/// is singular there (an undamped resonance hit exactly).
inline bool SolveSynchronous(const model::RotorModel& model, double speed_rad_s,
                             const Eigen::VectorXcd& force, Eigen::VectorXcd* response,
                             std::string* message) {
  using cd = std::complex<double>;
  const double w = speed_rad_s;
  const model::SystemMatrices m = model.MatricesAt(w);
  const Eigen::MatrixXcd Z =
      (m.stiffness - w * w * m.mass).cast<cd>() + cd(0.0, 1.0) * w * m.damping.cast<cd>();
  *response = Eigen::PartialPivLU<Eigen::MatrixXcd>(Z).solve(force);
  const double residual = (Z * *response - force).norm();
  if (!response->allFinite() || residual > 1e-6 * std::max(force.norm(), 1e-300)) {
    std::ostringstream os;
    os << "dynamic stiffness singular at " << w << " rad/s (undamped resonance?)";
    *message = os.str();
    return false;
  }
  return true;
}

}  // namespace design::analysis::internal
