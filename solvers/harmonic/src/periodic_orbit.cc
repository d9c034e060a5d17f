#include "design/harmonic/periodic_orbit.h"

#include <algorithm>
#include <map>
#include <string>

#include "design/core/error.h"

namespace design::harmonic {

IntegratedOrbit PeriodicOrbitByIntegration(const floquet::PeriodicSystem& system, int q,
                                           const Eigen::MatrixXcd& forcing,
                                           const Eigen::MatrixXd& c, int h,
                                           const floquet::DormandPrinceOptions& options) {
  std::string why;
  DESIGN_THROW_UNLESS(system.IsValid(&why), "periodic orbit: " + why);
  DESIGN_THROW_UNLESS(q >= 1 && h >= 0, "periodic orbit: need system_order >= 1, harmonics >= 0");
  const int n = system.num_states();
  DESIGN_THROW_UNLESS(forcing.rows() == n && forcing.cols() >= 1 && c.cols() == n,
                      "periodic orbit: forcing must have " + std::to_string(n) +
                          " rows and the output matrix " + std::to_string(n) + " columns");
  const int K = static_cast<int>(forcing.cols()) - 1, r = static_cast<int>(c.rows());
  const int nz = 1 + 2 * K, nw = r * (1 + 2 * h), na = n + nz + nw;
  const double omega = 2 * 3.14159265358979323846 / (q * system.period_s);

  floquet::PeriodicSystem s;
  s.period_s = q * system.period_s;  // 2π/Ω: the system's order j becomes q j
  s.A.mean = Eigen::MatrixXd::Zero(na, na);
  s.A.mean.topLeftCorner(n, n) = system.A.mean;
  s.A.mean.block(0, n, n, 1) = forcing.col(0).real();
  for (int k = 1; k <= K; ++k) {
    const int ck = n + 2 * k - 1, sk = n + 2 * k;
    s.A.mean.block(0, ck, n, 1) = 2 * forcing.col(k).real();   // cos kΩt
    s.A.mean.block(0, sk, n, 1) = -2 * forcing.col(k).imag();  // sin kΩt
    s.A.mean(ck, sk) = -k * omega;
    s.A.mean(sk, ck) = k * omega;
  }
  s.A.mean.block(n + nz, 0, r, n) = c;  // w_0' = y
  Eigen::MatrixXd e0 = Eigen::MatrixXd::Identity(na, na);
  if (system.E) e0.topLeftCorner(n, n) = system.E->mean;
  floquet::FourierMatrix e{e0, {}};

  // Harmonics by order at Ω: the system's (scaled by q) and the accumulators' (1..h).
  std::map<int, floquet::MatrixHarmonic> a_h, e_h;
  auto slot = [&](std::map<int, floquet::MatrixHarmonic>& m,
                  int order) -> floquet::MatrixHarmonic& {
    auto it = m.find(order);
    if (it == m.end()) {
      it = m.emplace(order, floquet::MatrixHarmonic{order, Eigen::MatrixXd::Zero(na, na),
                                                    Eigen::MatrixXd::Zero(na, na)})
               .first;
    }
    return it->second;
  };
  auto place = [&](std::map<int, floquet::MatrixHarmonic>& m, const floquet::MatrixHarmonic& src) {
    floquet::MatrixHarmonic& dst = slot(m, q * src.order);
    if (src.sine.size()) dst.sine.topLeftCorner(n, n) += src.sine;
    if (src.cosine.size()) dst.cosine.topLeftCorner(n, n) += src.cosine;
  };
  for (const auto& m : system.A.harmonics) place(a_h, m);
  if (system.E) {
    for (const auto& m : system.E->harmonics) place(e_h, m);
  }
  for (int k = 1; k <= h; ++k) {
    floquet::MatrixHarmonic& m = slot(a_h, k);
    m.sine.block(n + nz + r * (2 * k - 1), 0, r, n) += c;  // w_sk' = y sin kΩt
    m.cosine.block(n + nz + r * (2 * k), 0, r, n) += c;    // w_ck' = y cos kΩt
  }
  for (auto& [order, m] : a_h) s.A.harmonics.push_back(std::move(m));
  for (auto& [order, m] : e_h) e.harmonics.push_back(std::move(m));
  s.E = std::move(e);

  const floquet::PreparedSystem prepared(s);
  floquet::MonodromyWorkspace workspace(prepared);
  Eigen::MatrixXd phi(na, na);
  const floquet::MonodromyInfo info =
      floquet::ComputeMonodromyDormandPrince(prepared, options, &workspace, phi);
  IntegratedOrbit out;
  out.ok = info.ok;
  out.steps = info.steps;
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(nz);
  z0(0) = 1;
  for (int k = 1; k <= K; ++k) z0(2 * k - 1) = 1;  // cos 0 = 1, sin 0 = 0
  const Eigen::VectorXd x0 = (Eigen::MatrixXd::Identity(n, n) - phi.topLeftCorner(n, n))
                                 .partialPivLu()
                                 .solve(phi.block(0, n, n, nz) * z0);
  const Eigen::VectorXd w = phi.block(n + nz, 0, nw, n) * x0 + phi.block(n + nz, n, nw, nz) * z0;
  out.coefficients = w / s.period_s;
  out.coefficients.tail(nw - r) *= 2.0;
  return out;
}

}  // namespace design::harmonic
