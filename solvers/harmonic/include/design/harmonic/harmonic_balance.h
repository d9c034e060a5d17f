#pragma once
// Harmonic balance: the periodic steady state of a forced linear time-periodic system
//
//   E(t) x' = A(t) x + f(t),   E, A of period T (floquet::PeriodicSystem),
//
// with f and x sought as truncated Fourier series in harmonics of a base frequency Ω whose
// multiple q Ω is the system's fundamental 2π/T (thesis Eq. 4.14–4.21; for the NCV drivelines
// T = π/Ω, so q = 2: the U-joints' terms are at 2Ω, 4Ω and the imbalance at Ω).
//
// Complex (exponential) form, which this header uses throughout:
//
//   x(t) = Σ_{n=−N..N} X_n e^{i n Ω t},  X_{−n} = conj(X_n)   (x real),
//   E(t) = Σ_m Ê_m e^{i m q Ω t},  A(t) likewise,
//
// and balancing e^{i n Ω t} gives, for |n| ≤ N (terms with |n − q m| > N dropped),
//
//   Σ_m [ i (n − q m) Ω Ê_m − Â_m ] X_{n−qm} = F_n.
//
// Written as Ψ X = F with blocks Ψ_{n,n−qm} = i (n − q m) Ω Ê_m − Â_m, the block-banded matrix
// Ψ (n_s (2N+1) square) is assembled sparsely and factorised by UMFPACK (SuiteSparse), so one
// factorisation serves any number of forcings, and the symbolic analysis is reused while the
// sparsity pattern stays the same (other speeds and operating points of the same model).
// A sine/cosine series x = x_0 + Σ_n [x_sn sin nΩt + x_cn cos nΩt] (the thesis's Eq. 4.15) has
// X_0 = x_0 and X_n = (x_cn − i x_sn)/2: see ToComplex and ToSineCosine.
//
// The steady state exists (Ψ nonsingular for every N) when no Floquet exponent lies on the
// imaginary axis at a harmonic: for an asymptotically stable system it is the unique periodic
// response, and the truncation error falls as N grows (SolveToConvergence).

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <complex>
#include <memory>
#include <string>

#include "design/floquet/periodic_system.h"

namespace design::harmonic {

/// Truncation and frequency ratio.
struct HarmonicBalanceOptions {
  int num_harmonics{4};  ///< N: harmonics 0..N of Ω are retained, ≥ 0 (the thesis: 4)
  int system_order{2};   ///< q = (2π/T)/Ω, ≥ 1 (2 for the NCV drivelines: T = π/Ω)
  /// Checks the ranges, naming the bad field.
  bool IsValid(std::string* error) const;
};

/// Whether a factorisation succeeded.
struct FactorizationStatus {
  bool ok{false};
  /// Reciprocal condition estimate of Ψ from UMFPACK (0 when singular) [-].
  double reciprocal_condition{0.0};
  std::string message;  ///< why not, when !ok
};

/// A harmonic-balance operator Ψ of one system at one base frequency, factorised. Reuse one
/// object across speeds and operating points of a model: the symbolic factorisation is kept
/// while the sparsity pattern of the new Ψ equals the old one. Not safe for concurrent use
/// (one per thread).
class HarmonicBalance {
 public:
  using Index = long;  ///< UMFPACK's SuiteSparse_long on LP64 systems
  using Matrix = Eigen::SparseMatrix<std::complex<double>, Eigen::ColMajor, Index>;

  /// Throws InputError if `options` is invalid.
  explicit HarmonicBalance(const HarmonicBalanceOptions& options);
  ~HarmonicBalance();
  HarmonicBalance(HarmonicBalance&&) noexcept;
  HarmonicBalance& operator=(HarmonicBalance&&) noexcept;

  /// Assembles Ψ of `system` at Ω = 2π / (q T) and factorises it. A constant system (no
  /// harmonics) is allowed: its period then only sets Ω. Throws InputError if the system is
  /// invalid; a singular Ψ is reported in the status (no steady state at this Ω).
  FactorizationStatus Factorize(const floquet::PeriodicSystem& system);

  /// The steady-state Fourier coefficients of x for the forcing f: `forcing` is n_s × (K + 1)
  /// with column k = F_k (k = 0..K, K ≤ N; F_0 must be real), the result n_s × (N + 1) with
  /// column k = X_k. Requires a successful Factorize.
  Eigen::MatrixXcd Solve(const Eigen::MatrixXcd& forcing) const;

  const HarmonicBalanceOptions& options() const { return options_; }
  /// Base frequency Ω of the last Factorize [rad/s].
  double base_frequency_rad_s() const { return omega_; }
  int num_states() const { return num_states_; }
  /// Ψ as last assembled (n_s (2N + 1) square; block row/column n + N holds harmonic n).
  const Matrix& matrix() const { return psi_; }
  /// How many symbolic factorisations have been computed (1 while the pattern is unchanged).
  int symbolic_factorizations() const { return symbolic_count_; }

 private:
  struct Lu;
  HarmonicBalanceOptions options_;
  double omega_{0.0};
  int num_states_{0};
  Matrix psi_;
  std::unique_ptr<Lu> lu_;
  bool factorized_{false};
  int symbolic_count_{0};
};

/// Complex coefficients X_0..X_N (columns) from sine/cosine ones: x_0 = `mean`, and columns
/// n − 1 of `sine`, `cosine` (n = 1..N) the coefficients of sin nΩt, cos nΩt.
Eigen::MatrixXcd ToComplex(const Eigen::VectorXd& mean, const Eigen::MatrixXd& sine,
                           const Eigen::MatrixXd& cosine);

/// The inverse of ToComplex: writes x_0 and the N sine and cosine columns.
void ToSineCosine(const Eigen::MatrixXcd& coefficients, Eigen::VectorXd* mean,
                  Eigen::MatrixXd* sine, Eigen::MatrixXd* cosine);

/// The real stacking [x_0; x_s1; x_c1; …; x_sK; x_cK] (blocks of the rows of X) of the
/// one-sided coefficients X_0..X_K (columns; K ≤ X.cols() − 1): x_sk = −2 Im X_k, x_ck = 2 Re X_k.
/// The order of IntegratedOrbit::coefficients and of the thesis's Eq. 4.18.
Eigen::VectorXd StackSineCosine(const Eigen::MatrixXcd& coefficients, int num_harmonics);

/// x(t) = Σ_{n=−N..N} X_n e^{inΩt} of one-sided coefficients X_0..X_N (real by construction).
Eigen::VectorXd EvaluateSeries(const Eigen::MatrixXcd& coefficients, double base_frequency_rad_s,
                               double t_s);

/// Options of SolveToConvergence.
struct ConvergenceOptions {
  int min_harmonics{1};   ///< first N tried (raised to the forcing's highest harmonic), ≥ 0
  int max_harmonics{32};  ///< last N tried, ≥ min_harmonics
  /// Stop when raising N by q (every residue class of harmonics mod q gains one) changes no
  /// retained coefficient by more than this fraction of the largest coefficient [-], > 0.
  double relative_tolerance{1e-8};
};

/// A truncation-converged steady state.
struct ConvergedResponse {
  Eigen::MatrixXcd coefficients;  ///< X_0..X_N at the final N (n_s × (N + 1))
  int num_harmonics{0};           ///< the final N
  /// max_k |X_k(N) − X_k(N − q)| / max |X(N)| over the harmonics both keep [-].
  double relative_change{0.0};
  bool converged{false};       ///< relative_change ≤ the tolerance before max_harmonics
  FactorizationStatus status;  ///< of the last factorisation
};

/// Solves with N = min_harmonics, min + q, … until the retained coefficients settle (or N
/// passes max_harmonics, reported as not converged). `system_order` as in HarmonicBalanceOptions.
ConvergedResponse SolveToConvergence(const floquet::PeriodicSystem& system, int system_order,
                                     const Eigen::MatrixXcd& forcing,
                                     const ConvergenceOptions& options = {});

}  // namespace design::harmonic
