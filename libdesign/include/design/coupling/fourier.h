#pragma once
// Real Fourier series of matrices periodic in the input angle θ with period π (the NCV terms
// repeat twice per revolution), and the small real DFT that produces them.
//
// Convention used by every periodic NCV term:
//   A(θ) = A_0 + Σ_{k=1}^{K} [ C_k cos(2kθ) + S_k sin(2kθ) ],   θ = Ω0 t (+ θ0),
// i.e. in time the period is T = π/Ω0 and the base frequency is 2Ω0; harmonic k oscillates at
// 2kΩ0. At Ω0 = 0 the same series gives the frozen matrices at a standing angle θ0.

#include <Eigen/Dense>
#include <vector>

namespace design::coupling {

/// A matrix-valued real Fourier series in 2θ (period π in θ), harmonics k = 0 … K.
class PeriodicMatrix {
 public:
  /// An empty 0×0 series.
  PeriodicMatrix() = default;
  /// A zero series of `rows`×`cols` matrices with harmonics 0 … `num_harmonics`.
  PeriodicMatrix(int rows, int cols, int num_harmonics);
  /// The constant series A(θ) = `value` (harmonic 0 only).
  static PeriodicMatrix Constant(const Eigen::MatrixXd& value);

  /// Rows of every coefficient.
  int rows() const { return rows_; }
  /// Columns of every coefficient.
  int cols() const { return cols_; }
  /// Highest harmonic K held.
  int num_harmonics() const { return static_cast<int>(cos_.size()) - 1; }

  /// The mean A_0.
  const Eigen::MatrixXd& mean() const { return cos_[0]; }
  /// Coefficient C_k of cos(2kθ), k = 1 … K (k = 0 is the mean).
  const Eigen::MatrixXd& cos(int k) const { return cos_[static_cast<std::size_t>(k)]; }
  /// Coefficient S_k of sin(2kθ), k = 1 … K (k = 0 is zero).
  const Eigen::MatrixXd& sin(int k) const { return sin_[static_cast<std::size_t>(k)]; }
  /// Mutable C_k (k = 0: the mean).
  Eigen::MatrixXd& mutable_cos(int k) { return cos_[static_cast<std::size_t>(k)]; }
  /// Mutable S_k.
  Eigen::MatrixXd& mutable_sin(int k) { return sin_[static_cast<std::size_t>(k)]; }

  /// A(θ) summed from the coefficients.
  Eigen::MatrixXd Evaluate(double theta) const;
  /// d^order A / dθ^order at θ, differentiated term by term.
  Eigen::MatrixXd EvaluateDerivative(double theta, int order) const;
  /// Largest |entry| of harmonic k (both cos and sin parts).
  double MaxAbsCoefficient(int k) const;
  /// Largest |entry| over all harmonics.
  double MaxAbsCoefficient() const;
  /// Drops trailing harmonics whose entries are all ≤ tolerance · MaxAbsCoefficient().
  void Trim(double relative_tolerance);
  /// Sets every coefficient entry with |entry| ≤ absolute_threshold to zero (round-off of a
  /// term that vanishes), then drops trailing all-zero harmonics.
  void Chop(double absolute_threshold);
  /// The series of Lᵀ A R (e.g. Sᵀ A S to map coupling coordinates to model coordinates).
  PeriodicMatrix Congruence(const Eigen::MatrixXd& left, const Eigen::MatrixXd& right) const;
  /// The sum of two series of the same shape (harmonics padded to the longer).
  PeriodicMatrix operator+(const PeriodicMatrix& other) const;

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<Eigen::MatrixXd> cos_{Eigen::MatrixXd()};
  std::vector<Eigen::MatrixXd> sin_{Eigen::MatrixXd()};
};

/// Real DFT of π-periodic samples. `samples` is channels × M, column j the value at
/// θ_j = jπ/M. Returns in *cos_coefficients and *sin_coefficients (channels × (K+1)) the
/// coefficients a_k, b_k of a_0 + Σ a_k cos 2kθ + b_k sin 2kθ for k = 0 … K, K ≤ M/2
/// (the Nyquist term k = M/2 of an even M is returned as a cosine with weight 1/M).
/// Direct O(M·K) sums: the sizes here are small (M ≤ a few hundred).
void RealDft(const Eigen::MatrixXd& samples, int max_harmonic, Eigen::MatrixXd* cos_coefficients,
             Eigen::MatrixXd* sin_coefficients);

/// Inverse of RealDft: values at θ_j = jπ/M (channels × M) of the series with the given
/// coefficient columns k = 0 … K.
Eigen::MatrixXd InverseRealDft(const Eigen::MatrixXd& cos_coefficients,
                               const Eigen::MatrixXd& sin_coefficients, int num_samples);

/// Spectral θ-derivative of order `order` of a coefficient set (in place):
/// d/dθ [a cos 2kθ + b sin 2kθ] = 2k (b cos 2kθ − a sin 2kθ).
void DifferentiateSpectrum(int order, Eigen::MatrixXd* cos_coefficients,
                           Eigen::MatrixXd* sin_coefficients);

}  // namespace design::coupling
