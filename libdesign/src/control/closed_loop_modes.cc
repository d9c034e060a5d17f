#include "design/control/closed_loop_modes.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "balance.h"
#include "design/core/error.h"
#include "design/core/units.h"

namespace design::control {

namespace {

// E⁻¹A balanced, D⁻¹ E⁻¹A D; D into `*scaling` when given.
Eigen::MatrixXd BalancedStateMatrix(const Eigen::MatrixXd& E, const Eigen::MatrixXd& A,
                                    Eigen::VectorXd* scaling) {
  const Eigen::Index n = A.rows();
  DESIGN_THROW_UNLESS(n > 0 && A.cols() == n && E.rows() == n && E.cols() == n,
                      "DescriptorEigenvalues: E and A must be square and of equal size");
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(E);
  // A zero pivot, not a zero determinant: the determinant of a large well-conditioned E with
  // small entries (a mass matrix in kg) underflows to 0.
  DESIGN_THROW_UNLESS((lu.matrixLU().diagonal().array() != 0.0).all(),
                      "DescriptorEigenvalues: E must be nonsingular");
  Eigen::MatrixXd f = lu.solve(A);
  const Eigen::VectorXd d = internal::BalanceInPlace(&f);
  if (scaling != nullptr) *scaling = d;
  return f;
}

}  // namespace

Eigen::VectorXcd DescriptorEigenvalues(const Eigen::MatrixXd& E, const Eigen::MatrixXd& A) {
  Eigen::MatrixXd f = BalancedStateMatrix(E, A, nullptr);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(f, false);
  DESIGN_DEMAND(es.info() == Eigen::Success);
  return es.eigenvalues();
}

std::vector<ClosedLoopModeShape> ClosedLoopModeShapes(const ClosedLoop& loop) {
  Eigen::VectorXd d;
  const Eigen::MatrixXd f = BalancedStateMatrix(loop.E, loop.A, &d);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(f, true);
  DESIGN_DEMAND(es.info() == Eigen::Success);
  const Eigen::Index n = loop.layout.num_dofs;
  std::vector<ClosedLoopModeShape> modes;
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) {
    if (!(es.eigenvalues()(k).imag() > 0.0)) continue;
    ClosedLoopModeShape m;
    m.eigenvalue = es.eigenvalues()(k);
    // x = D x_b: the balancing is a similarity, so D maps its eigenvectors back.
    m.plant_shape =
        d.head(n).cast<std::complex<double>>().cwiseProduct(es.eigenvectors().col(k).head(n));
    const double norm = m.plant_shape.norm();
    if (norm > 0.0) m.plant_shape /= norm;
    modes.push_back(std::move(m));
  }
  return modes;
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
