#include "design/control/closed_loop_modes.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "balance.h"
#include "design/core/error.h"
#include "design/core/units.h"

namespace design::control {

Eigen::VectorXcd DescriptorEigenvalues(const Eigen::MatrixXd& E, const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  DESIGN_THROW_UNLESS(n > 0 && A.cols() == n && E.rows() == n && E.cols() == n,
                      "DescriptorEigenvalues: E and A must be square and of equal size");
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(E);
  // A zero pivot, not a zero determinant: the determinant of a large well-conditioned E with
  // small entries (a mass matrix in kg) underflows to 0.
  DESIGN_THROW_UNLESS((lu.matrixLU().diagonal().array() != 0.0).all(),
                      "DescriptorEigenvalues: E must be nonsingular");
  Eigen::MatrixXd f = lu.solve(A);
  internal::BalanceInPlace(&f);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(f, false);
  DESIGN_DEMAND(es.info() == Eigen::Success);
  return es.eigenvalues();
}

std::vector<ClosedLoopMode> ClosedLoopModes(const ClosedLoop& loop) {
  const Eigen::VectorXcd ev = DescriptorEigenvalues(loop.E, loop.A);
  std::vector<ClosedLoopMode> modes;
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    const std::complex<double> l = ev(k);
    if (l.imag() < 0.0) continue;
    ClosedLoopMode m;
    m.eigenvalue = l;
    m.frequency_hz = std::abs(l.imag()) / units::kHzToRadPerS;
    m.natural_frequency_hz = std::abs(l) / units::kHzToRadPerS;
    m.damping_ratio = std::abs(l) > 0.0 ? -l.real() / std::abs(l) : 0.0;
    modes.push_back(m);
  }
  std::sort(modes.begin(), modes.end(), [](const ClosedLoopMode& a, const ClosedLoopMode& b) {
    return a.natural_frequency_hz < b.natural_frequency_hz;
  });
  return modes;
}

double SpectralAbscissa(const ClosedLoop& loop) {
  const Eigen::VectorXcd ev = DescriptorEigenvalues(loop.E, loop.A);
  return ev.real().maxCoeff();
}

}  // namespace design::control
