#include "design/hinf/norm.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "design/core/error.h"
#include "slicot.h"

namespace design::hinf {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double MaxSingularValue(const Eigen::MatrixXcd& g) {
  if (g.size() == 0) return 0.0;
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(g);
  return svd.singularValues()(0);
}

double MaxSingularValue(const Eigen::MatrixXd& g) {
  if (g.size() == 0) return 0.0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(g);
  return svd.singularValues()(0);
}

void CheckInputs(const StateSpace& system, const HinfNormOptions& options, const char* who) {
  std::string error;
  DESIGN_THROW_UNLESS(system.IsValid(&error), std::string(who) + ": " + error);
  DESIGN_THROW_UNLESS(options.IsValid(&error), std::string(who) + ": " + error);
}

}  // namespace

bool HinfNormOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(relative_tolerance > 0 && relative_tolerance <= 0.1)) {
    return fail("relative_tolerance must be in (0, 0.1]");
  }
  if (!(imaginary_axis_tolerance > 0 && imaginary_axis_tolerance < 1e-2)) {
    return fail("imaginary_axis_tolerance must be in (0, 1e-2)");
  }
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  return true;
}

HinfNormResult HinfNorm(const StateSpace& system, const HinfNormOptions& options) {
  CheckInputs(system, options, "HinfNorm");
  HinfNormResult r;
  const int n = system.num_states(), m = system.num_inputs(), p = system.num_outputs();
  const double abscissa = SpectralAbscissa(system.A);
  if (n > 0 && !(abscissa < 0)) {
    r.status = NormStatus::kUnstable;
    r.norm = r.upper_bound = kInf;
    r.message =
        "the system is not asymptotically stable (max Re lambda = " + std::to_string(abscissa) +
        " 1/s): its H-infinity norm is infinite";
    return r;
  }
  if (std::min(m, p) == 0) {
    r.status = NormStatus::kOk;
    r.message = "empty system";
    return r;
  }
  // AB13DD may scale its arguments (EQUIL = 'S'): work on copies.
  Eigen::MatrixXd a = system.A, b = system.B, c = system.C, d = system.D;
  Eigen::MatrixXd e(1, 1);
  const int lda = std::max(1, n), ldb = std::max(1, n), ldc = std::max(1, p), ldd = std::max(1, p),
            lde = 1;
  if (n == 0) {
    a.resize(1, 1);
    b.resize(1, m);
    c.resize(p, 1);
  }
  // LDWORK: the documented "easily computable upper bound"; LCWORK: the documented minimum.
  const int minpm = std::min(p, m), maxpm = std::max(p, m);
  const int ldwork =
      14 * n * n + p * p + m * m + (6 * n + 4) * (p + m) + 3 * p * m + 22 * n + 5 * minpm + 23;
  const int lcwork = std::max(1, (n + m) * (n + p) + 2 * minpm + maxpm);
  std::vector<int> iwork(static_cast<std::size_t>(std::max(1, n)));
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<std::complex<double>> cwork(static_cast<std::size_t>(lcwork));
  std::vector<int> bwork(static_cast<std::size_t>(std::max(1, 2 * n)));
  double fpeak[2] = {0.0, 1.0};
  double gpeak[2] = {0.0, 0.0};
  const double tol = options.relative_tolerance;
  int info = 0;
  const char equil = options.equilibrate ? 'S' : 'N';
  ab13dd_("C", "I", &equil, "D", &n, &m, &p, fpeak, a.data(), &lda, e.data(), &lde, b.data(), &ldb,
          c.data(), &ldc, d.data(), &ldd, gpeak, &tol, iwork.data(), dwork.data(), &ldwork,
          cwork.data(), &lcwork, bwork.data(), &info, 1, 1, 1, 1);
  if (info != 0) {
    r.status = info == 4 ? NormStatus::kNotConverged : NormStatus::kFailed;
    r.message = "AB13DD failed (INFO = " + std::to_string(info) + ")" +
                (info == 4 ? ": raise relative_tolerance" : "");
    return r;
  }
  r.status = NormStatus::kOk;
  r.norm = r.upper_bound = gpeak[1] == 0.0 ? kInf : gpeak[0];
  r.peak_frequency_rad_s = fpeak[1] == 0.0 ? kInf : fpeak[0];
  r.message = "AB13DD";
  return r;
}

HinfNormResult HinfNormByHamiltonianBisection(const StateSpace& s, const HinfNormOptions& options) {
  CheckInputs(s, options, "HinfNormByHamiltonianBisection");
  HinfNormResult r;
  const int n = s.num_states(), m = s.num_inputs(), p = s.num_outputs();
  const double abscissa = SpectralAbscissa(s.A);
  if (n > 0 && !(abscissa < 0)) {
    r.status = NormStatus::kUnstable;
    r.norm = r.upper_bound = kInf;
    r.message = "the system is not asymptotically stable: its H-infinity norm is infinite";
    return r;
  }
  // Certified lower bound: evaluations of sigma_max(G(j w)).
  double lower = MaxSingularValue(s.D);
  double peak_w = kInf;
  auto evaluate = [&](double w) {
    const double g = MaxSingularValue(FrequencyResponse(s, w));
    if (g > lower) {
      lower = g;
      peak_w = w;
    }
    return g;
  };
  if (n == 0 || std::min(m, p) == 0) {
    r.status = NormStatus::kOk;
    r.norm = r.upper_bound = lower;
    return r;
  }
  evaluate(0.0);
  const Eigen::EigenSolver<Eigen::MatrixXd> modes(s.A, false);
  for (Eigen::Index i = 0; i < modes.eigenvalues().size(); ++i) {
    evaluate(std::abs(modes.eigenvalues()(i)));
    evaluate(std::abs(modes.eigenvalues()(i).imag()));
  }
  // Upper bound from the Hamiltonian test: start from a generous multiple of the lower bound.
  double upper = std::max(2.0 * lower, 1e-300);
  const Eigen::MatrixXd I_p = Eigen::MatrixXd::Identity(p, p);
  // Returns true when H(gamma) has no (confirmed) imaginary eigenvalue, i.e. ||G|| < gamma;
  // raises `lower` by evaluating the candidate crossings and their midpoints.
  auto below = [&](double gamma) {
    const Eigen::MatrixXd R =
        gamma * gamma * Eigen::MatrixXd::Identity(m, m) - s.D.transpose() * s.D;
    const Eigen::LLT<Eigen::MatrixXd> llt(R);
    if (llt.info() != Eigen::Success) return false;  // gamma <= sigma_max(D)
    const Eigen::MatrixXd RiDt = llt.solve(s.D.transpose());
    const Eigen::MatrixXd Ah = s.A + s.B * RiDt * s.C;
    Eigen::MatrixXd H(2 * n, 2 * n);
    H << Ah, s.B * llt.solve(s.B.transpose()), -s.C.transpose() * (I_p + s.D * RiDt) * s.C,
        -Ah.transpose();
    const Eigen::EigenSolver<Eigen::MatrixXd> es(H, false);
    const double scale = H.cwiseAbs().colwise().sum().maxCoeff();
    std::vector<double> crossings;
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
      const auto lam = es.eigenvalues()(i);
      if (std::abs(lam.real()) <= options.imaginary_axis_tolerance * scale && lam.imag() >= 0) {
        crossings.push_back(lam.imag());
      }
    }
    if (crossings.empty()) return true;
    std::sort(crossings.begin(), crossings.end());
    double best = 0.0;
    for (std::size_t i = 0; i < crossings.size(); ++i) {
      best = std::max(best, evaluate(crossings[i]));
      if (i + 1 < crossings.size()) {
        best = std::max(best, evaluate(0.5 * (crossings[i] + crossings[i + 1])));
      }
    }
    // sigma_max(G(jw)) - gamma keeps its sign between consecutive crossing frequencies (every
    // w where sigma_max = gamma is one), so if ||G|| > gamma some midpoint (or crossing)
    // evaluates above gamma. If none does, the candidates were eigenvalues a rounding away from
    // the axis (or ||G|| is within rounding of gamma) and gamma is taken as an upper bound.
    return !(best >= gamma);
  };
  int it = 0;
  while (!below(upper)) {
    upper = std::max(2.0 * upper, 2.0 * lower);
    if (++it > options.max_iterations) break;
  }
  while (it < options.max_iterations && upper / lower - 1.0 > options.relative_tolerance) {
    ++it;
    const double gamma =
        std::max(std::sqrt(lower * upper), lower * (1.0 + 0.5 * options.relative_tolerance));
    if (below(gamma)) {
      upper = gamma;
    }
  }
  r.iterations = it;
  r.norm = lower;
  r.upper_bound = upper;
  r.peak_frequency_rad_s = peak_w;
  r.status = upper / lower - 1.0 <= options.relative_tolerance ? NormStatus::kOk
                                                               : NormStatus::kNotConverged;
  r.message = "Hamiltonian bisection: [" + std::to_string(lower) + ", " + std::to_string(upper) +
              "] after " + std::to_string(it) + " steps";
  return r;
}

}  // namespace design::hinf
