#include "design/coupling/fourier.h"

#include <algorithm>
#include <cmath>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::coupling {

PeriodicMatrix::PeriodicMatrix(int rows, int cols, int num_harmonics)
    : rows_(rows),
      cols_(cols),
      cos_(static_cast<std::size_t>(num_harmonics + 1), Eigen::MatrixXd::Zero(rows, cols)),
      sin_(static_cast<std::size_t>(num_harmonics + 1), Eigen::MatrixXd::Zero(rows, cols)) {
  DESIGN_THROW_UNLESS(rows >= 0 && cols >= 0 && num_harmonics >= 0,
                      "PeriodicMatrix: rows, cols and num_harmonics must be >= 0");
}

PeriodicMatrix PeriodicMatrix::Constant(const Eigen::MatrixXd& value) {
  PeriodicMatrix p(static_cast<int>(value.rows()), static_cast<int>(value.cols()), 0);
  p.cos_[0] = value;
  return p;
}

Eigen::MatrixXd PeriodicMatrix::Evaluate(double theta) const {
  return EvaluateDerivative(theta, 0);
}

Eigen::MatrixXd PeriodicMatrix::EvaluateDerivative(double theta, int order) const {
  DESIGN_THROW_UNLESS(order >= 0, "PeriodicMatrix::EvaluateDerivative: order must be >= 0");
  Eigen::MatrixXd a = order == 0 ? cos_[0] : Eigen::MatrixXd::Zero(rows_, cols_);
  for (int k = 1; k <= num_harmonics(); ++k) {
    const double w = 2.0 * k;
    // d^order/dθ^order of cos(wθ) = w^order cos(wθ + order π/2), likewise for sin.
    const double phase = w * theta + order * 0.5 * units::kPi;
    const double scale = std::pow(w, order);
    a += scale * (std::cos(phase) * cos(k) + std::sin(phase) * sin(k));
  }
  return a;
}

double PeriodicMatrix::MaxAbsCoefficient(int k) const {
  if (rows_ == 0 || cols_ == 0) return 0.0;
  return std::max(cos(k).cwiseAbs().maxCoeff(), sin(k).cwiseAbs().maxCoeff());
}

double PeriodicMatrix::MaxAbsCoefficient() const {
  double m = 0.0;
  for (int k = 0; k <= num_harmonics(); ++k) m = std::max(m, MaxAbsCoefficient(k));
  return m;
}

void PeriodicMatrix::Trim(double relative_tolerance) {
  const double threshold = relative_tolerance * MaxAbsCoefficient();
  int keep = num_harmonics();
  while (keep > 0 && MaxAbsCoefficient(keep) <= threshold) --keep;
  cos_.resize(static_cast<std::size_t>(keep + 1));
  sin_.resize(static_cast<std::size_t>(keep + 1));
}

void PeriodicMatrix::Chop(double absolute_threshold) {
  for (int k = 0; k <= num_harmonics(); ++k) {
    for (Eigen::MatrixXd* c :
         {&cos_[static_cast<std::size_t>(k)], &sin_[static_cast<std::size_t>(k)]}) {
      *c = (c->array().abs() <= absolute_threshold).select(0.0, *c);
    }
  }
  int keep = num_harmonics();
  while (keep > 0 && MaxAbsCoefficient(keep) == 0.0) --keep;
  cos_.resize(static_cast<std::size_t>(keep + 1));
  sin_.resize(static_cast<std::size_t>(keep + 1));
}

PeriodicMatrix PeriodicMatrix::Congruence(const Eigen::MatrixXd& left,
                                          const Eigen::MatrixXd& right) const {
  DESIGN_THROW_UNLESS(left.rows() == rows_ && right.rows() == cols_,
                      "PeriodicMatrix::Congruence: left.rows() must equal rows() and "
                      "right.rows() must equal cols()");
  PeriodicMatrix out(static_cast<int>(left.cols()), static_cast<int>(right.cols()),
                     num_harmonics());
  for (int k = 0; k <= num_harmonics(); ++k) {
    out.mutable_cos(k) = left.transpose() * cos(k) * right;
    out.mutable_sin(k) = left.transpose() * sin(k) * right;
  }
  return out;
}

PeriodicMatrix PeriodicMatrix::operator+(const PeriodicMatrix& other) const {
  DESIGN_THROW_UNLESS(other.rows_ == rows_ && other.cols_ == cols_,
                      "PeriodicMatrix::operator+: shapes differ");
  const int kmax = std::max(num_harmonics(), other.num_harmonics());
  PeriodicMatrix out(rows_, cols_, kmax);
  for (int k = 0; k <= kmax; ++k) {
    if (k <= num_harmonics()) {
      out.mutable_cos(k) += cos(k);
      out.mutable_sin(k) += sin(k);
    }
    if (k <= other.num_harmonics()) {
      out.mutable_cos(k) += other.cos(k);
      out.mutable_sin(k) += other.sin(k);
    }
  }
  return out;
}

void RealDft(const Eigen::MatrixXd& samples, int max_harmonic, Eigen::MatrixXd* cos_coefficients,
             Eigen::MatrixXd* sin_coefficients) {
  const int m = static_cast<int>(samples.cols());
  DESIGN_THROW_UNLESS(m >= 1, "RealDft: need at least one sample");
  DESIGN_THROW_UNLESS(max_harmonic >= 0 && 2 * max_harmonic <= m,
                      "RealDft: max_harmonic must lie in [0, M/2]");
  // Twiddle table cos/sin(2π k j / M) computed from the exact index k·j mod M (no drift).
  Eigen::MatrixXd c(m, max_harmonic + 1);
  Eigen::MatrixXd s(m, max_harmonic + 1);
  for (int k = 0; k <= max_harmonic; ++k) {
    const bool nyquist = (2 * k == m);
    const double weight = (k == 0 || nyquist) ? 1.0 / m : 2.0 / m;
    for (int j = 0; j < m; ++j) {
      const double arg = 2.0 * units::kPi * static_cast<double>((static_cast<long>(k) * j) % m) / m;
      c(j, k) = weight * std::cos(arg);
      s(j, k) = (k == 0 || nyquist) ? 0.0 : weight * std::sin(arg);
    }
  }
  *cos_coefficients = samples * c;
  *sin_coefficients = samples * s;
}

Eigen::MatrixXd InverseRealDft(const Eigen::MatrixXd& cos_coefficients,
                               const Eigen::MatrixXd& sin_coefficients, int num_samples) {
  DESIGN_THROW_UNLESS(cos_coefficients.rows() == sin_coefficients.rows() &&
                          cos_coefficients.cols() == sin_coefficients.cols(),
                      "InverseRealDft: cos and sin coefficient shapes differ");
  const int kmax = static_cast<int>(cos_coefficients.cols()) - 1;
  const int m = num_samples;
  Eigen::MatrixXd c(kmax + 1, m);
  Eigen::MatrixXd s(kmax + 1, m);
  for (int k = 0; k <= kmax; ++k) {
    for (int j = 0; j < m; ++j) {
      const double arg = 2.0 * units::kPi * static_cast<double>((static_cast<long>(k) * j) % m) / m;
      c(k, j) = std::cos(arg);
      s(k, j) = std::sin(arg);
    }
  }
  return cos_coefficients * c + sin_coefficients * s;
}

void DifferentiateSpectrum(int order, Eigen::MatrixXd* cos_coefficients,
                           Eigen::MatrixXd* sin_coefficients) {
  DESIGN_THROW_UNLESS(order >= 0, "DifferentiateSpectrum: order must be >= 0");
  for (int o = 0; o < order; ++o) {
    for (int k = 0; k < cos_coefficients->cols(); ++k) {
      const double w = 2.0 * k;
      const Eigen::VectorXd a = cos_coefficients->col(k);
      cos_coefficients->col(k) = w * sin_coefficients->col(k);
      sin_coefficients->col(k) = -w * a;
    }
  }
}

}  // namespace design::coupling
