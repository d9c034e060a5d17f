#include "design/hinf/zeros.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <vector>

#include "design/core/error.h"
#include "slicot.h"

namespace design::hinf {

bool ZerosOptions::IsValid(std::string* error) const {
  if (!(rank_tolerance >= 0 && rank_tolerance < 1)) {
    if (error) *error = "rank_tolerance must be in [0, 1)";
    return false;
  }
  return true;
}

ZerosResult TransmissionZeros(const StateSpace& system, const ZerosOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(system.IsValid(&error), "TransmissionZeros: " + error);
  DESIGN_THROW_UNLESS(options.IsValid(&error), "TransmissionZeros: " + error);
  ZerosResult r;
  const int n = system.num_states(), m = system.num_inputs(), p = system.num_outputs();
  const int lda = std::max(1, n), ldb = std::max(1, n), ldc = std::max(1, p), ldd = std::max(1, p);
  const int ldaf = std::max(1, n + std::max(m, p)), ldbf = std::max(1, n + p);
  // AB08ND's EQUIL = 'S' scales A, B, C in place: copies, padded to at least 1 x 1.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(lda, std::max(1, n));
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(ldb, std::max(1, m));
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(ldc, std::max(1, n));
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(ldd, std::max(1, m));
  a.topLeftCorner(n, n) = system.A;
  b.topLeftCorner(n, m) = system.B;
  c.topLeftCorner(p, n) = system.C;
  d.topLeftCorner(p, m) = system.D;
  Eigen::MatrixXd af = Eigen::MatrixXd::Zero(ldaf, std::max(1, n + p));
  Eigen::MatrixXd bf = Eigen::MatrixXd::Zero(ldbf, std::max(1, n + m));
  // The documented minimum LDWORK, and integer arrays sized generously (KRONR/KRONL are
  // written up to N + 1 entries).
  const int ldwork = std::max({std::min(p + 1, m) + std::max(3 * m, n),
                               std::min(p + 1, n) + std::max(3 * (p + 1), n + m),
                               std::min(m + 1, p) + std::max(3 * p, n),
                               std::min(m + 1, n) + std::max(3 * (m + 1), n + p), 1});
  const std::size_t big = static_cast<std::size_t>(std::max({n, m, p}) + 2);
  std::vector<int> infz(big), kronr(big), kronl(big), iwork(big);
  std::vector<double> dwork(static_cast<std::size_t>(ldwork) * 4);  // "prefer larger"
  const int lwork = static_cast<int>(dwork.size());
  int nu = 0, rank = 0, dinfz = 0, nkror = 0, nkrol = 0, info = 0;
  const double tol = options.rank_tolerance;
  const char equil = options.balance ? 'S' : 'N';
  ab08nd_(&equil, &n, &m, &p, a.data(), &lda, b.data(), &ldb, c.data(), &ldc, d.data(), &ldd, &nu,
          &rank, &dinfz, &nkror, &nkrol, infz.data(), kronr.data(), kronl.data(), af.data(), &ldaf,
          bf.data(), &ldbf, &tol, iwork.data(), dwork.data(), &lwork, &info, 1);
  if (info != 0) {
    r.message = "AB08ND failed (INFO = " + std::to_string(info) + ")";
    return r;
  }
  r.ok = true;
  r.normal_rank = rank;
  for (int i = 0; i < dinfz; ++i) r.infinite_zeros += (i + 1) * infz[static_cast<std::size_t>(i)];
  if (nu > 0) {
    const Eigen::MatrixXd Af = af.topLeftCorner(nu, nu), Bf = bf.topLeftCorner(nu, nu);
    Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(Af, Bf, false);
    const Eigen::VectorXcd alpha = ges.alphas();
    const Eigen::VectorXd beta = ges.betas();
    for (Eigen::Index i = 0; i < alpha.size(); ++i) r.zeros.push_back(alpha(i) / beta(i));
  }
  std::sort(r.zeros.begin(), r.zeros.end(),
            [](const std::complex<double>& x, const std::complex<double>& y) {
              return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
            });
  r.message = std::to_string(nu) + " finite zeros, normal rank " + std::to_string(rank);
  return r;
}

}  // namespace design::hinf
