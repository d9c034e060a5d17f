#include "design/harmonic/harmonic_balance.h"

#include <umfpack.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "design/core/error.h"

namespace design::harmonic {
namespace {

static_assert(std::is_same_v<SuiteSparse_long, HarmonicBalance::Index>,
              "the sparse matrix's index type is UMFPACK's");

constexpr double kTwoPi = 6.283185307179586476925286766559;
using Complex = std::complex<double>;

// One complex Fourier coefficient of a matrix series in e^{i m ω t} (m may be negative):
// M̂_0 = M0, M̂_{±k} = (C_k ∓ i S_k) / 2 (module comment).
struct ComplexHarmonic {
  int order{0};  // m
  Eigen::MatrixXcd value;
};

std::vector<ComplexHarmonic> ComplexSeries(const floquet::FourierMatrix& m) {
  std::vector<ComplexHarmonic> out;
  out.push_back({0, m.mean.cast<Complex>()});
  const Eigen::Index n = m.mean.rows();
  for (const floquet::MatrixHarmonic& h : m.harmonics) {
    const Eigen::MatrixXd c = h.cosine.size() ? h.cosine : Eigen::MatrixXd::Zero(n, n);
    const Eigen::MatrixXd s = h.sine.size() ? h.sine : Eigen::MatrixXd::Zero(n, n);
    const Complex i(0.0, 1.0);
    out.push_back({h.order, 0.5 * (c.cast<Complex>() - i * s.cast<Complex>())});
    out.push_back({-h.order, 0.5 * (c.cast<Complex>() + i * s.cast<Complex>())});
  }
  return out;
}

const ComplexHarmonic* Find(const std::vector<ComplexHarmonic>& series, int order) {
  for (const ComplexHarmonic& h : series) {
    if (h.order == order) return &h;
  }
  return nullptr;
}

}  // namespace

bool HarmonicBalanceOptions::IsValid(std::string* error) const {
  if (num_harmonics < 0 || num_harmonics > 10000) {
    if (error) *error = "num_harmonics must be in [0, 10000]";
    return false;
  }
  if (system_order < 1 || system_order > 1000) {
    if (error) *error = "system_order must be in [1, 1000]";
    return false;
  }
  return true;
}

// The UMFPACK objects (complex entries, SuiteSparse_long indices) and the pattern the symbolic
// analysis was made for.
struct HarmonicBalance::Lu {
  void* symbolic{nullptr};
  void* numeric{nullptr};
  std::vector<SuiteSparse_long> outer, inner;  // the analysed pattern
  ~Lu() {
    if (numeric) umfpack_zl_free_numeric(&numeric);
    if (symbolic) umfpack_zl_free_symbolic(&symbolic);
  }
};

HarmonicBalance::HarmonicBalance(const HarmonicBalanceOptions& options)
    : options_(options), lu_(std::make_unique<Lu>()) {
  std::string why;
  DESIGN_THROW_UNLESS(options.IsValid(&why), "harmonic balance options: " + why);
}

HarmonicBalance::~HarmonicBalance() = default;
HarmonicBalance::HarmonicBalance(HarmonicBalance&&) noexcept = default;
HarmonicBalance& HarmonicBalance::operator=(HarmonicBalance&&) noexcept = default;

FactorizationStatus HarmonicBalance::Factorize(const floquet::PeriodicSystem& system) {
  std::string why;
  DESIGN_THROW_UNLESS(system.IsValid(&why), "harmonic balance: " + why);
  factorized_ = false;
  const int ns = system.num_states();
  const int N = options_.num_harmonics;
  const int q = options_.system_order;
  num_states_ = ns;
  omega_ = kTwoPi / (q * system.period_s);

  const std::vector<ComplexHarmonic> a = ComplexSeries(system.A);
  const std::vector<ComplexHarmonic> e =
      system.E ? ComplexSeries(*system.E)
               : std::vector<ComplexHarmonic>{{0, Eigen::MatrixXcd::Identity(ns, ns)}};
  std::vector<int> orders;
  for (const auto& h : a) orders.push_back(h.order);
  for (const auto& h : e) orders.push_back(h.order);
  std::sort(orders.begin(), orders.end());
  orders.erase(std::unique(orders.begin(), orders.end()), orders.end());

  // Block (n, n − q m) = i (n − q m) Ω Ê_m − Â_m over the union of both patterns (the mean's
  // diagonal always), so that the pattern does not depend on Ω or on which entries happen to
  // vanish at one operating point of a model whose matrices keep their structure.
  std::vector<Eigen::Triplet<Complex, SuiteSparse_long>> triplets;
  const Complex i(0.0, 1.0);
  for (int m : orders) {
    const ComplexHarmonic* am = Find(a, m);
    const ComplexHarmonic* em = Find(e, m);
    for (int n = -N; n <= N; ++n) {
      const int np = n - q * m;
      if (np < -N || np > N) continue;
      const SuiteSparse_long row0 = static_cast<SuiteSparse_long>(n + N) * ns;
      const SuiteSparse_long col0 = static_cast<SuiteSparse_long>(np + N) * ns;
      const Complex jw = i * (static_cast<double>(np) * omega_);
      for (int c = 0; c < ns; ++c) {
        for (int r = 0; r < ns; ++r) {  // column-major: rows fastest
          const Complex av = am ? am->value(r, c) : Complex(0.0);
          const Complex ev = em ? em->value(r, c) : Complex(0.0);
          if (av == Complex(0.0) && ev == Complex(0.0) && !(m == 0 && r == c)) continue;
          triplets.emplace_back(row0 + r, col0 + c, jw * ev - av);
        }
      }
    }
  }
  const SuiteSparse_long size = static_cast<SuiteSparse_long>(ns) * (2 * N + 1);
  Matrix& psi = psi_;
  psi = Matrix(size, size);
  psi.setFromTriplets(triplets.begin(), triplets.end());
  psi.makeCompressed();

  const SuiteSparse_long* outer = psi.outerIndexPtr();
  const SuiteSparse_long* inner = psi.innerIndexPtr();
  const double* values = reinterpret_cast<const double*>(psi.valuePtr());  // packed re, im
  const bool same_pattern = lu_->symbolic != nullptr &&
                            lu_->outer.size() == static_cast<std::size_t>(size + 1) &&
                            std::equal(lu_->outer.begin(), lu_->outer.end(), outer) &&
                            lu_->inner.size() == static_cast<std::size_t>(psi.nonZeros()) &&
                            std::equal(lu_->inner.begin(), lu_->inner.end(), inner);
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  umfpack_zl_defaults(control);
  FactorizationStatus status;
  if (!same_pattern) {
    if (lu_->symbolic) umfpack_zl_free_symbolic(&lu_->symbolic);
    const SuiteSparse_long rc = umfpack_zl_symbolic(size, size, outer, inner, values, nullptr,
                                                    &lu_->symbolic, control, info);
    if (rc != UMFPACK_OK) {
      lu_->symbolic = nullptr;
      status.message = "UMFPACK symbolic analysis failed (status " + std::to_string(rc) + ")";
      return status;
    }
    lu_->outer.assign(outer, outer + size + 1);
    lu_->inner.assign(inner, inner + psi.nonZeros());
    ++symbolic_count_;
  }
  if (lu_->numeric) umfpack_zl_free_numeric(&lu_->numeric);
  const SuiteSparse_long rc = umfpack_zl_numeric(outer, inner, values, nullptr, lu_->symbolic,
                                                 &lu_->numeric, control, info);
  status.reciprocal_condition = info[UMFPACK_RCOND];
  if (rc != UMFPACK_OK || !(status.reciprocal_condition > 0)) {
    status.reciprocal_condition = rc == UMFPACK_OK ? status.reciprocal_condition : 0.0;
    status.message =
        rc == UMFPACK_WARNING_singular_matrix || rc == UMFPACK_OK
            ? "the harmonic-balance matrix is singular at this speed: a Floquet "
              "exponent on the imaginary axis at a harmonic (no steady state)"
            : "UMFPACK numeric factorisation failed (status " + std::to_string(rc) + ")";
    return status;
  }
  factorized_ = true;
  status.ok = true;
  return status;
}

Eigen::MatrixXcd HarmonicBalance::Solve(const Eigen::MatrixXcd& forcing) const {
  DESIGN_THROW_UNLESS(factorized_, "harmonic balance: Solve needs a successful Factorize");
  const int ns = num_states_, N = options_.num_harmonics;
  DESIGN_THROW_UNLESS(forcing.rows() == ns && forcing.cols() >= 1 && forcing.cols() <= N + 1,
                      "harmonic balance: forcing must be " + std::to_string(ns) + " x (1.." +
                          std::to_string(N + 1) + ") (columns F_0..F_K)");
  DESIGN_THROW_UNLESS(forcing.allFinite(), "harmonic balance: forcing has a non-finite entry");
  DESIGN_THROW_UNLESS(forcing.col(0).imag().cwiseAbs().maxCoeff() <=
                          1e-14 * std::max(1.0, forcing.cwiseAbs().maxCoeff()),
                      "harmonic balance: F_0 (the mean forcing) must be real");
  const SuiteSparse_long size = static_cast<SuiteSparse_long>(ns) * (2 * N + 1);
  Eigen::VectorXcd b = Eigen::VectorXcd::Zero(size), x(size);
  for (Eigen::Index k = 0; k < forcing.cols(); ++k) {
    b.segment((N + k) * ns, ns) = forcing.col(k);
    if (k > 0) b.segment((N - k) * ns, ns) = forcing.col(k).conjugate();
  }
  b.segment(N * ns, ns) = forcing.col(0).real().cast<Complex>();
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  umfpack_zl_defaults(control);
  std::vector<SuiteSparse_long> wi(static_cast<std::size_t>(size));
  std::vector<double> w(static_cast<std::size_t>(10 * size));  // with iterative refinement
  const SuiteSparse_long rc = umfpack_zl_wsolve(
      UMFPACK_A, psi_.outerIndexPtr(), psi_.innerIndexPtr(),
      reinterpret_cast<const double*>(psi_.valuePtr()), nullptr,
      reinterpret_cast<double*>(x.data()), nullptr, reinterpret_cast<const double*>(b.data()),
      nullptr, lu_->numeric, control, info, wi.data(), w.data());
  DESIGN_DEMAND(rc == UMFPACK_OK || rc == UMFPACK_WARNING_singular_matrix);
  Eigen::MatrixXcd out(ns, N + 1);
  for (int k = 0; k <= N; ++k) out.col(k) = x.segment(static_cast<Eigen::Index>(N + k) * ns, ns);
  out.col(0) = out.col(0).real().cast<Complex>();  // exact for a real system; drops round-off
  return out;
}

Eigen::MatrixXcd ToComplex(const Eigen::VectorXd& mean, const Eigen::MatrixXd& sine,
                           const Eigen::MatrixXd& cosine) {
  DESIGN_THROW_UNLESS(
      sine.rows() == mean.size() && cosine.rows() == mean.size() && sine.cols() == cosine.cols(),
      "ToComplex: mean, sine and cosine must have the same rows, and sine and "
      "cosine the same columns");
  Eigen::MatrixXcd x(mean.size(), sine.cols() + 1);
  x.col(0) = mean.cast<Complex>();
  for (Eigen::Index n = 0; n < sine.cols(); ++n) {
    x.col(n + 1) =
        0.5 * (cosine.col(n).cast<Complex>() - Complex(0, 1) * sine.col(n).cast<Complex>());
  }
  return x;
}

void ToSineCosine(const Eigen::MatrixXcd& x, Eigen::VectorXd* mean, Eigen::MatrixXd* sine,
                  Eigen::MatrixXd* cosine) {
  DESIGN_THROW_UNLESS(x.cols() >= 1, "ToSineCosine: needs the column X_0");
  *mean = x.col(0).real();
  const Eigen::Index n = x.cols() - 1;
  *sine = -2.0 * x.rightCols(n).imag();
  *cosine = 2.0 * x.rightCols(n).real();
}

Eigen::VectorXd StackSineCosine(const Eigen::MatrixXcd& x, int k_max) {
  DESIGN_THROW_UNLESS(k_max >= 0 && x.cols() > k_max,
                      "StackSineCosine: needs the columns X_0..X_" + std::to_string(k_max));
  const Eigen::Index r = x.rows();
  Eigen::VectorXd out(r * (2 * k_max + 1));
  out.head(r) = x.col(0).real();
  for (int k = 1; k <= k_max; ++k) {
    out.segment((2 * k - 1) * r, r) = -2.0 * x.col(k).imag();
    out.segment(2 * k * r, r) = 2.0 * x.col(k).real();
  }
  return out;
}

Eigen::VectorXd EvaluateSeries(const Eigen::MatrixXcd& x, double omega, double t) {
  DESIGN_THROW_UNLESS(x.cols() >= 1, "EvaluateSeries: needs the column X_0");
  Eigen::VectorXd out = x.col(0).real();
  for (Eigen::Index n = 1; n < x.cols(); ++n) {
    const Complex e = std::polar(1.0, static_cast<double>(n) * omega * t);
    out += 2.0 * (x.col(n) * e).real();
  }
  return out;
}

ConvergedResponse SolveToConvergence(const floquet::PeriodicSystem& system, int system_order,
                                     const Eigen::MatrixXcd& forcing,
                                     const ConvergenceOptions& options) {
  DESIGN_THROW_UNLESS(options.min_harmonics >= 0 && options.max_harmonics >= options.min_harmonics,
                      "convergence options: need 0 <= min_harmonics <= max_harmonics");
  DESIGN_THROW_UNLESS(options.relative_tolerance > 0,
                      "convergence options: relative_tolerance must be > 0");
  DESIGN_THROW_UNLESS(forcing.cols() >= 1, "SolveToConvergence: forcing needs the column F_0");
  const int first = std::max(options.min_harmonics, static_cast<int>(forcing.cols()) - 1);
  DESIGN_THROW_UNLESS(first <= options.max_harmonics,
                      "SolveToConvergence: the forcing's highest harmonic " +
                          std::to_string(forcing.cols() - 1) + " exceeds max_harmonics " +
                          std::to_string(options.max_harmonics));
  ConvergedResponse out;
  Eigen::MatrixXcd previous;
  // Raised by q: harmonics couple only within a residue class mod q (the Mathieu oscillator's
  // odd and even ones), so a step of 1 can add a harmonic that nothing retained sees and
  // change nothing.
  for (int n = first; n <= options.max_harmonics; n += system_order) {
    HarmonicBalance hb({n, system_order});
    out.status = hb.Factorize(system);
    if (!out.status.ok) return out;
    Eigen::MatrixXcd x = hb.Solve(forcing);
    out.num_harmonics = n;
    if (previous.size() > 0) {
      const double scale = x.cwiseAbs().maxCoeff();
      const Eigen::Index keep = previous.cols();
      const double change = (x.leftCols(keep) - previous).cwiseAbs().maxCoeff();
      out.relative_change = scale > 0 ? change / scale : 0.0;
      if (out.relative_change <= options.relative_tolerance) {
        out.coefficients = std::move(x);
        out.converged = true;
        return out;
      }
    }
    previous = x;
    out.coefficients = std::move(x);
  }
  return out;
}

}  // namespace design::harmonic
