#include "design/control/frequency_response.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "balance.h"
#include "design/control/closed_loop_modes.h"
#include "design/core/error.h"
#include "design/core/golden_section.h"
#include "design/core/units.h"

namespace design::control {
namespace {
using Complex = std::complex<double>;

// Solves (s I − H) Z = G in place for upper-Hessenberg H by Gaussian elimination with
// partial pivoting between adjacent rows, O(n²) per column of G.
void SolveShiftedHessenberg(const Eigen::MatrixXd& h, Complex s, Eigen::MatrixXcd* g) {
  const Eigen::Index n = h.rows();
  Eigen::MatrixXcd t = -h.cast<Complex>();
  t.diagonal().array() += s;
  Eigen::MatrixXcd& z = *g;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (std::abs(t(k + 1, k)) > std::abs(t(k, k))) {
      t.row(k).segment(k, n - k).swap(t.row(k + 1).segment(k, n - k));
      z.row(k).swap(z.row(k + 1));
    }
    if (t(k + 1, k) == Complex(0.0)) continue;
    DESIGN_DEMAND(t(k, k) != Complex(0.0));
    const Complex l = t(k + 1, k) / t(k, k);
    t.row(k + 1).segment(k, n - k) -= l * t.row(k).segment(k, n - k);
    z.row(k + 1) -= l * z.row(k);
  }
  t.triangularView<Eigen::Upper>().solveInPlace(z);
}
}  // namespace

std::vector<Eigen::MatrixXcd> DescriptorFrequencyResponse(
    const Eigen::MatrixXd& E, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
    const Eigen::MatrixXd& C, const Eigen::MatrixXd& D, const std::vector<double>& omega_rad_s) {
  const Eigen::Index n = A.rows();
  DESIGN_THROW_UNLESS(n > 0 && A.cols() == n && E.rows() == n && E.cols() == n,
                      "DescriptorFrequencyResponse: E and A must be square and of equal size");
  DESIGN_THROW_UNLESS(B.rows() == n, "DescriptorFrequencyResponse: B must have n_x rows");
  DESIGN_THROW_UNLESS(C.cols() == n, "DescriptorFrequencyResponse: C must have n_x columns");
  DESIGN_THROW_UNLESS(D.size() == 0 || (D.rows() == C.rows() && D.cols() == B.cols()),
                      "DescriptorFrequencyResponse: D must be n_out x n_in or empty");
  for (double w : omega_rad_s) {
    DESIGN_THROW_UNLESS(std::isfinite(w),
                        "DescriptorFrequencyResponse: frequencies must be finite");
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(E);
  // A zero pivot, not a zero determinant: the determinant of a large well-conditioned E with
  // small entries (a mass matrix in kg) underflows to 0.
  DESIGN_THROW_UNLESS((lu.matrixLU().diagonal().array() != 0.0).all(),
                      "DescriptorFrequencyResponse: E must be nonsingular");
  // F = E⁻¹A balanced as D⁻¹ F D, then F = Q H Qᵀ: C (jωI − F)⁻¹ G = (C D Q)(jωI − H)⁻¹(Qᵀ D⁻¹ G).
  Eigen::MatrixXd f = lu.solve(A);
  const Eigen::VectorXd d = internal::BalanceInPlace(&f);
  const Eigen::MatrixXd g = d.cwiseInverse().asDiagonal() * lu.solve(B);
  const Eigen::HessenbergDecomposition<Eigen::MatrixXd> hess(f);
  const Eigen::MatrixXd q = hess.matrixQ();
  const Eigen::MatrixXd h = hess.matrixH();
  const Eigen::MatrixXcd g_t = (q.transpose() * g).cast<Complex>();
  const Eigen::MatrixXcd c_t = (C * d.asDiagonal() * q).cast<Complex>();

  std::vector<Eigen::MatrixXcd> out;
  out.reserve(omega_rad_s.size());
  for (double w : omega_rad_s) {
    Eigen::MatrixXcd z = g_t;
    SolveShiftedHessenberg(h, Complex(0.0, w), &z);
    Eigen::MatrixXcd r = c_t * z;
    if (D.size() > 0) r += D.cast<Complex>();
    out.push_back(std::move(r));
  }
  return out;
}

IsoZone IsoSensitivityZone(double peak_sensitivity) {
  if (peak_sensitivity <= 3.0) return IsoZone::kA;
  if (peak_sensitivity <= 4.0) return IsoZone::kB;
  if (peak_sensitivity <= 5.0) return IsoZone::kC;
  return IsoZone::kD;
}

char IsoZoneLetter(IsoZone zone) {
  switch (zone) {
    case IsoZone::kA:
      return 'A';
    case IsoZone::kB:
      return 'B';
    case IsoZone::kC:
      return 'C';
    case IsoZone::kD:
      return 'D';
  }
  return '?';
}

std::string SensitivityResult::BriefReport() const {
  std::string out;
  char line[160];
  for (std::size_t j = 0; j < axes.size(); ++j) {
    std::snprintf(line, sizeof(line), "axis %zu: |S|max = %.3f at %.1f Hz, ISO 14839-3 zone %c\n",
                  j, axes[j].peak_magnitude, axes[j].peak_omega_rad_s / units::kHzToRadPerS,
                  IsoZoneLetter(axes[j].zone));
    out += line;
  }
  if (worst_axis >= 0) {
    std::snprintf(line, sizeof(line), "worst: axis %d, |S|max = %.3f, zone %c\n", worst_axis,
                  worst_peak_magnitude, IsoZoneLetter(worst_zone));
    out += line;
  }
  return out;
}

SensitivityResult AxisSensitivities(const ClosedLoop& loop,
                                    const std::vector<double>& omega_rad_s) {
  for (double w : omega_rad_s) {
    DESIGN_THROW_UNLESS(std::isfinite(w) && w > 0.0,
                        "AxisSensitivities: frequencies must be positive");
  }
  const int na = loop.layout.num_axes;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(na, na);
  const std::vector<Eigen::MatrixXcd> s_mat =
      DescriptorFrequencyResponse(loop.E, loop.A, loop.B_u, loop.C_c, identity, omega_rad_s);
  SensitivityResult result;
  result.omega_rad_s = omega_rad_s;
  result.axes.resize(na);
  for (int j = 0; j < na; ++j) {
    AxisSensitivity& ax = result.axes[j];
    ax.peak_magnitude = -1.0;
    for (std::size_t k = 0; k < omega_rad_s.size(); ++k) {
      const Complex s = s_mat[k](j, j);
      ax.sensitivity.push_back(s);
      ax.loop_gain.push_back(s == Complex(0.0)
                                 ? Complex(std::numeric_limits<double>::infinity(), 0.0)
                                 : 1.0 / s - 1.0);
      if (std::abs(s) > ax.peak_magnitude) {
        ax.peak_magnitude = std::abs(s);
        ax.peak_omega_rad_s = omega_rad_s[k];
      }
    }
    if (omega_rad_s.empty()) ax.peak_magnitude = 0.0;
    ax.zone = IsoSensitivityZone(ax.peak_magnitude);
    if (result.worst_axis < 0 || ax.peak_magnitude > result.worst_peak_magnitude) {
      result.worst_axis = j;
      result.worst_peak_magnitude = ax.peak_magnitude;
      result.worst_zone = ax.zone;
    }
  }
  return result;
}

RefinedSensitivityPeak FindSensitivityPeak(const ClosedLoop& loop,
                                           const std::vector<double>& grid) {
  DESIGN_THROW_UNLESS(!grid.empty(), "FindSensitivityPeak: the frequency grid is empty");
  std::vector<double> omegas = grid;
  for (const ClosedLoopMode& m : ClosedLoopModes(loop)) {
    const double w = units::kHzToRadPerS * m.frequency_hz;
    if (w > grid.front() && w < grid.back()) omegas.push_back(w);
  }
  std::sort(omegas.begin(), omegas.end());
  omegas.erase(std::unique(omegas.begin(), omegas.end()), omegas.end());
  const SensitivityResult r = AxisSensitivities(loop, omegas);
  RefinedSensitivityPeak out;
  out.axis = r.worst_axis;
  const AxisSensitivity& a = r.axes[static_cast<std::size_t>(out.axis)];
  std::size_t i = 0;
  while (i + 1 < omegas.size() && omegas[i] != a.peak_omega_rad_s) ++i;
  out.magnitude = a.peak_magnitude;
  out.omega_rad_s = a.peak_omega_rad_s;
  out.at_grid_end = i == 0 || i + 1 == omegas.size();
  if (!out.at_grid_end) {
    const auto axis = static_cast<std::size_t>(out.axis);
    auto magnitude = [&](double w) {
      return std::abs(AxisSensitivities(loop, {w}).axes[axis].sensitivity[0]);
    };
    const GoldenSectionResult g = GoldenSectionMaximize(
        [&](double x) { return magnitude(std::exp(x)); }, std::log(omegas[i - 1]),
        std::log(omegas[i + 1]), 200, [](double lo, double hi) { return hi - lo <= 1e-6; });
    if (g.value > out.magnitude) {
      out.magnitude = g.value;
      out.omega_rad_s = std::exp(g.x);
    }
  }
  return out;
}

std::vector<double> LogSpace(double low, double high, int n) {
  DESIGN_THROW_UNLESS(low > 0.0 && high >= low && std::isfinite(high),
                      "LogSpace: need 0 < low <= high");
  DESIGN_THROW_UNLESS(n >= 1, "LogSpace: n must be at least 1");
  std::vector<double> out(n);
  if (n == 1) {
    out[0] = low;
    return out;
  }
  const double a = std::log(low);
  const double b = std::log(high);
  for (int k = 0; k < n; ++k) out[k] = std::exp(a + (b - a) * k / (n - 1));
  out.back() = high;
  return out;
}

}  // namespace design::control
