#include "design/control/levitation.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "design/core/error.h"

namespace design::control {
namespace {
// Relative rank tolerance of the null-space deflation (on matrices scaled to unit norm).
constexpr double kNullTolerance = 1e-10;

// Orthonormal basis of the orthogonal complement of the null space of `m` (its row space), and
// the dimension of the null space.
Eigen::MatrixXd RowSpaceBasis(const Eigen::MatrixXd& m, int* null_dim) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  const double smax = sv.size() > 0 ? sv(0) : 0.0;
  int rank = 0;
  for (Eigen::Index k = 0; k < sv.size(); ++k) {
    if (sv(k) > kNullTolerance * smax) ++rank;
  }
  *null_dim = static_cast<int>(m.cols()) - rank;
  return svd.matrixV().leftCols(rank);
}

bool AllEigenvaluesInRightHalfPlane(const Eigen::MatrixXd& k) {
  if (k.rows() == 0) return true;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(k, false).eigenvalues();
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (!(ev(i).real() > 0.0)) return false;
  }
  return true;
}

void CheckSizes(const Eigen::MatrixXd& k, const char* where) {
  DESIGN_THROW_UNLESS(k.rows() > 0 && k.rows() == k.cols() && k.allFinite(),
                      std::string(where) + ": structural_stiffness must be square and finite");
}
}  // namespace

Eigen::MatrixXd StaticStiffness(const Eigen::MatrixXd& structural_stiffness,
                                const std::vector<AmbPlacement>& ambs, double kp_A_m) {
  CheckSizes(structural_stiffness, "StaticStiffness");
  DESIGN_THROW_UNLESS(std::isfinite(kp_A_m), "StaticStiffness: kp_A_m must be finite");
  const int n = static_cast<int>(structural_stiffness.rows());
  return structural_stiffness + AmbNegativeStiffness(ambs, n) +
         kp_A_m * AmbInputMatrix(ambs, n) * AmbSensorMatrix(ambs, n);
}

LevitationLimit FindLevitationLimit(const Eigen::MatrixXd& structural_stiffness,
                                    const std::vector<AmbPlacement>& ambs) {
  CheckSizes(structural_stiffness, "FindLevitationLimit");
  const int n = static_cast<int>(structural_stiffness.rows());
  const Eigen::MatrixXd k0 = structural_stiffness + AmbNegativeStiffness(ambs, n);
  const Eigen::MatrixXd k1 = AmbInputMatrix(ambs, n) * AmbSensorMatrix(ambs, n);
  LevitationLimit result;

  // Deflate the directions singular for every k_p: right null space of [K0; K1], left null space
  // of [K0 K1], each matrix scaled to unit norm so the rank decision does not depend on units.
  const double s0 = std::max(k0.norm(), 1e-300);
  const double s1 = std::max(k1.norm(), 1e-300);
  Eigen::MatrixXd stacked(2 * n, n);
  stacked << k0 / s0, k1 / s1;
  Eigen::MatrixXd stacked_t(2 * n, n);
  stacked_t << k0.transpose() / s0, k1.transpose() / s1;
  int right_null = 0;
  int left_null = 0;
  const Eigen::MatrixXd v = RowSpaceBasis(stacked, &right_null);
  Eigen::MatrixXd w = RowSpaceBasis(stacked_t, &left_null);
  result.num_unrestrained_directions = right_null;
  if (right_null != left_null) {
    result.status = LevitationLimit::Status::kNotReachable;
    result.message =
        "the common right and left null spaces of K + K_AMB and Q_AMB P_AMB differ in "
        "dimension; K_s is singular for every k_p";
    return result;
  }
  // Same subspace on both sides when it is (the usual case: symmetric structure, sensors and
  // actuators on the same DOF types), so the reduced matrix is a true restriction.
  if ((w * (w.transpose() * v) - v).norm() <= 1e-8 * std::sqrt(static_cast<double>(v.cols()))) {
    w = v;
  }
  const Eigen::MatrixXd k0r = w.transpose() * k0 * v;
  const Eigen::MatrixXd k1r = w.transpose() * k1 * v;
  auto positive_at = [&](double kp) { return AllEigenvaluesInRightHalfPlane(k0r + kp * k1r); };

  // Singular gains: K0r x = k_p (−K1r) x, real, finite and positive.
  std::vector<double>& gains = result.singular_gains_A_m;
  if (k0r.rows() > 0) {
    Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(k0r, -k1r, false);
    const Eigen::VectorXcd alphas = ges.alphas();
    const Eigen::VectorXd betas = ges.betas();
    for (Eigen::Index i = 0; i < alphas.size(); ++i) {
      if (std::abs(betas(i)) <= 1e-12 * std::abs(alphas(i))) continue;  // infinite
      const std::complex<double> lambda = alphas(i) / betas(i);
      if (std::abs(lambda.imag()) > 1e-8 * std::abs(lambda)) continue;
      if (lambda.real() > 0.0) gains.push_back(lambda.real());
    }
  }
  std::sort(gains.begin(), gains.end());

  std::ostringstream msg;
  if (result.num_unrestrained_directions > 0) {
    msg << result.num_unrestrained_directions
        << " direction(s) restrained neither by the structure nor by the AMBs were removed; ";
  }
  // Test points: below the first singular gain, between consecutive ones, beyond the last.
  std::vector<double> probes;
  if (gains.empty()) {
    probes = {0.0, 1.0};
  } else {
    probes.push_back(0.0);
    for (std::size_t i = 0; i + 1 < gains.size(); ++i) {
      probes.push_back(std::sqrt(gains[i] * gains[i + 1]));
    }
    probes.push_back(2.0 * gains.back());
  }
  std::vector<bool> positive(probes.size());
  for (std::size_t i = 0; i < probes.size(); ++i) positive[i] = positive_at(probes[i]);
  // The limit: the smallest boundary beyond which every probe is positive.
  std::size_t first = probes.size();
  while (first > 0 && positive[first - 1]) --first;
  if (first == probes.size()) {
    result.status = LevitationLimit::Status::kNotReachable;
    msg << "K_s is not positive for large k_p (an unstable direction the AMBs do not control)";
  } else if (first == 0) {
    result.status = LevitationLimit::Status::kPositiveAtZero;
    result.kp_A_m = 0.0;
    msg << "K + K_AMB is positive without feedback";
  } else {
    result.status = LevitationLimit::Status::kFound;
    // With no singular gain the probes are {0, 1}: K_s singular at 0 only, positive beyond.
    result.kp_A_m = gains.empty() ? 0.0 : gains[first - 1];
    msg << "levitation limit k_p = " << result.kp_A_m << " A/m";
  }
  result.message = msg.str();
  return result;
}

}  // namespace design::control
