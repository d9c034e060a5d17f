#include "design/control/controller_blocks.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <vector>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/core/validation.h"

namespace design::control {
namespace {

template <typename Options>
void ThrowUnlessValid(const Options& options, const char* what) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), std::string(what) + ": " + error);
}

// First-order block a/(s + a)·gain_state + feedthrough, written out for readability.
SisoBlock FirstOrder(double pole_rad_s, double b, double c, double d) {
  SisoBlock g;
  g.A = Eigen::MatrixXd::Constant(1, 1, -pole_rad_s);
  g.B = Eigen::VectorXd::Constant(1, b);
  g.C = Eigen::RowVectorXd::Constant(1, c);
  g.D = d;
  return g;
}

// Coefficients d_k (k = 0..N) of the Padé denominator in p = sτ.
std::vector<double> PadeDenominator(int n) {
  std::vector<double> d(n + 1);
  // c_k = (2N−k)! N! / ((2N)! k! (N−k)!), built by the ratio c_{k+1}/c_k = (N−k)/((2N−k)(k+1)).
  d[0] = 1.0;
  for (int k = 0; k < n; ++k) {
    d[k + 1] = d[k] * static_cast<double>(n - k) / (static_cast<double>(2 * n - k) * (k + 1));
  }
  return d;
}

// Roots of the Padé denominator (all in the open left half plane), from the companion matrix.
Eigen::VectorXcd PadeDenominatorRoots(int n) {
  const std::vector<double> d = PadeDenominator(n);
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) companion(i + 1, i) = 1.0;
  for (int k = 0; k < n; ++k) companion(k, n - 1) = -d[k] / d[n];
  return Eigen::EigenSolver<Eigen::MatrixXd>(companion, false).eigenvalues();
}

// Unwrapped phase of the [N/N] Padé all-pass at ωτ = x: −2 Σ arg(jx − r_k). Each term is
// continuous because Re r_k < 0.
double PadePhase(const Eigen::VectorXcd& roots, double x) {
  double phase = 0.0;
  for (Eigen::Index k = 0; k < roots.size(); ++k) {
    phase -= 2.0 * std::arg(std::complex<double>(0.0, x) - roots(k));
  }
  return phase;
}
}  // namespace

bool PidOptions::IsValid(std::string* error) const {
  if (!std::isfinite(kp_A_m)) return Fail(error, "kp_A_m must be finite");
  if (!std::isfinite(kd_A_s_m)) return Fail(error, "kd_A_s_m must be finite");
  if (!std::isfinite(ki_A_m_s)) return Fail(error, "ki_A_m_s must be finite");
  if (!(std::isfinite(derivative_rolloff_hz) && derivative_rolloff_hz >= 0.0)) {
    return Fail(error, "derivative_rolloff_hz must be non-negative (0 = pure derivative)");
  }
  return true;
}

SisoBlock PidBlock(const PidOptions& options) {
  ThrowUnlessValid(options, "PidOptions");
  // out = −k_p y − k_I x_I − (derivative); x_I = ∫ y dt (the thesis's y_I state, Eq. 4.9).
  std::vector<double> diag;
  std::vector<double> b;
  std::vector<double> c;
  SisoBlock g;
  g.D = -options.kp_A_m;
  if (options.ki_A_m_s != 0.0) {
    diag.push_back(0.0);
    b.push_back(1.0);
    c.push_back(-options.ki_A_m_s);
  }
  if (options.kd_A_s_m != 0.0) {
    if (options.derivative_rolloff_hz == 0.0) {
      g.E = -options.kd_A_s_m;
    } else {
      // k_d s ω_d/(s + ω_d) = k_d ω_d (1 − x_d/y), x_d = ω_d/(s + ω_d) y.
      const double wd = units::kHzToRadPerS * options.derivative_rolloff_hz;
      diag.push_back(-wd);
      b.push_back(wd);
      c.push_back(options.kd_A_s_m * wd);
      g.D -= options.kd_A_s_m * wd;
    }
  }
  const int n = static_cast<int>(diag.size());
  g.A = Eigen::MatrixXd::Zero(n, n);
  g.B.resize(n);
  g.C.resize(n);
  for (int i = 0; i < n; ++i) {
    g.A(i, i) = diag[i];
    g.B(i) = b[i];
    g.C(i) = c[i];
  }
  return g;
}

bool FirstOrderLowPassOptions::IsValid(std::string* error) const {
  if (!Positive(bandwidth_hz)) return Fail(error, "bandwidth_hz must be positive");
  return true;
}

SisoBlock FirstOrderLowPassBlock(const FirstOrderLowPassOptions& options) {
  ThrowUnlessValid(options, "FirstOrderLowPassOptions");
  const double wc = units::kHzToRadPerS * options.bandwidth_hz;
  return FirstOrder(wc, wc, 1.0, 0.0);
}

bool LeadLagOptions::IsValid(std::string* error) const {
  if (!Positive(zero_hz)) return Fail(error, "zero_hz must be positive");
  if (!Positive(pole_hz)) return Fail(error, "pole_hz must be positive");
  return true;
}

SisoBlock LeadLagBlock(const LeadLagOptions& options) {
  ThrowUnlessValid(options, "LeadLagOptions");
  const double wz = units::kHzToRadPerS * options.zero_hz;
  const double wp = units::kHzToRadPerS * options.pole_hz;
  // (ω_p/ω_z)(s + ω_z)/(s + ω_p) = ω_p/ω_z + ((ω_z − ω_p)/ω_z) · ω_p/(s + ω_p).
  return FirstOrder(wp, wp, (wz - wp) / wz, wp / wz);
}

bool SecondOrderLowPassOptions::IsValid(std::string* error) const {
  if (!Positive(natural_frequency_hz)) {
    return Fail(error, "natural_frequency_hz must be positive");
  }
  if (!Positive(damping_ratio)) return Fail(error, "damping_ratio must be positive");
  return true;
}

SisoBlock SecondOrderLowPassBlock(const SecondOrderLowPassOptions& options) {
  ThrowUnlessValid(options, "SecondOrderLowPassOptions");
  const double wn = units::kHzToRadPerS * options.natural_frequency_hz;
  const double z = options.damping_ratio;
  // States (y, ẏ/ω_n): both of the input's scale, so A has entries of size ω_n only.
  SisoBlock g;
  g.A.resize(2, 2);
  g.A << 0.0, wn, -wn, -2.0 * z * wn;
  g.B.resize(2);
  g.B << 0.0, wn;
  g.C.resize(2);
  g.C << 1.0, 0.0;
  return g;
}

bool PadeDelayOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(delay_s) && delay_s >= 0.0)) {
    return Fail(error, "delay_s must be non-negative");
  }
  if (order < 1 || order > 10) return Fail(error, "order must lie in [1, 10]");
  return true;
}

double PadeDelayOptions::DigitalControllerDelay(double sample_rate_hz, double computation_samples) {
  DESIGN_THROW_UNLESS(Positive(sample_rate_hz),
                      "DigitalControllerDelay: sample_rate_hz must be positive");
  DESIGN_THROW_UNLESS(std::isfinite(computation_samples) && computation_samples >= 0.0,
                      "DigitalControllerDelay: computation_samples must be non-negative");
  return (computation_samples + 0.5) / sample_rate_hz;
}

SisoBlock PadeDelayBlock(const PadeDelayOptions& options) {
  ThrowUnlessValid(options, "PadeDelayOptions");
  if (options.delay_s == 0.0) return StaticGain(1.0);
  const double tau = options.delay_s;
  // D(−p)/D(p) = Π (−p − r)/(p − r): a cascade of first-order all-pass sections for real roots,
  // second-order ones for conjugate pairs; much better conditioned than one companion form.
  // In time, p = sτ, so every section's A and B scale by 1/τ.
  const Eigen::VectorXcd roots = PadeDenominatorRoots(options.order);
  std::vector<SisoBlock> sections;
  std::vector<bool> used(roots.size(), false);
  for (Eigen::Index k = 0; k < roots.size(); ++k) {
    if (used[k]) continue;
    used[k] = true;
    const std::complex<double> r = roots(k);
    if (std::abs(r.imag()) <= 1e-9 * std::abs(r)) {
      // (−p − r)/(p − r) = −1 − 2r/(p − r).
      const double a = r.real();
      sections.push_back(FirstOrder(-a / tau, 1.0 / tau, -2.0 * a, -1.0));
      continue;
    }
    // Find the conjugate partner.
    Eigen::Index partner = -1;
    double best = 0.0;
    for (Eigen::Index m = 0; m < roots.size(); ++m) {
      if (used[m]) continue;
      const double dist = std::abs(roots(m) - std::conj(r));
      if (partner < 0 || dist < best) {
        partner = m;
        best = dist;
      }
    }
    DESIGN_DEMAND(partner >= 0);
    used[partner] = true;
    // (p + r)(p + r̄)/((p − r)(p − r̄)) = 1 + 4σ p / (p² − 2σ p + ρ²), σ = Re r, ρ = |r|.
    const double sigma = r.real();
    const double rho = std::abs(r);
    SisoBlock g;
    g.A.resize(2, 2);
    g.A << 0.0, rho / tau, -rho / tau, 2.0 * sigma / tau;
    g.B.resize(2);
    g.B << 0.0, rho / tau;
    g.C.resize(2);
    g.C << 0.0, 4.0 * sigma / rho;
    g.D = 1.0;
    sections.push_back(g);
  }
  return SeriesChain(sections);
}

double PadeValidityLimit(int order, double phase_tolerance_rad) {
  DESIGN_THROW_UNLESS(order >= 1 && order <= 10, "PadeValidityLimit: order must lie in [1, 10]");
  DESIGN_THROW_UNLESS(Positive(phase_tolerance_rad),
                      "PadeValidityLimit: phase_tolerance_rad must be positive");
  const Eigen::VectorXcd roots = PadeDenominatorRoots(order);
  auto error_at = [&](double x) { return std::abs(PadePhase(roots, x) + x); };
  // March out to the first exceedance, then bisect (the error is O(x^{2N+1}) near 0).
  double lo = 0.0;
  double hi = 1e-3;
  while (error_at(hi) <= phase_tolerance_rad) {
    lo = hi;
    hi *= 1.25;
    DESIGN_DEMAND(hi < 1e6);
  }
  for (int it = 0; it < 100 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (error_at(mid) <= phase_tolerance_rad ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace design::control
