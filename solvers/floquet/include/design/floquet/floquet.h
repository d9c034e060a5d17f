#pragma once
// Floquet stability of E(t) x' = A(t) x: multipliers, exponents, verdict and margin
// (thesis Ch. 3.3.2, Eq. 3.28-3.30, and Ch. 4.4.1, Eq. 4.27-4.28: stable iff rho(Phi(T)) < 1).

#include <Eigen/Dense>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "design/floquet/monodromy.h"
#include "design/floquet/periodic_system.h"

namespace design::floquet {

/// How AnalyzeFloquet obtains the multipliers from the monodromy operator.
enum class EigenSolver {
  /// The whole n x n monodromy, then a dense eigen-decomposition (every multiplier).
  kDense,
  /// Only the dominant multipliers, |mu| >= FloquetOptions::dominant_radius: subspace
  /// iteration with Rayleigh-Ritz extraction on the monodromy operator applied to a block of
  /// m << n vectors (Saad, Numerical Methods for Large Eigenvalue Problems, 2nd ed., SIAM
  /// 2011, Alg. 5.3), started from the nominal modes with |exp(lambda T)| >= dominant_radius x
  /// dominant_guard_ratio and carried from one step-count level to the next. The ETDRK4 step
  /// acts on the block through the low-rank factorisation P(t) = W Y(t) of the periodic part
  /// (rank rho, e.g. 16 coupling coordinates of an NCV chain), so a step costs
  /// 2 n^2 m + 11 n rho m instead of the dense step's ~10 n^2 r + n^3. The multipliers below the
  /// subspace are bounded (FloquetResult::bounded_radius), not computed; no monodromy matrix is
  /// formed. Needs a Fourier-series periodic part and ETDRK4.
  kDominantSubspace,
  /// kDominantSubspace where its cost model (per step and level, above) is below the dense
  /// method's and n >= dominant_min_states; kDense otherwise.
  kAutomatic,
};

/// Name of an eigen-solver ("dense", "dominant_subspace", "automatic").
const char* EigenSolverName(EigenSolver solver);

/// Options of AnalyzeFloquet. Defaults meet "every near-unit multiplier to 1e-8".
struct FloquetOptions {
  /// Integrator for the monodromy. kAutomatic: ETDRK4, or Gauss-Magnus where the periodic part
  /// is large over a period (automatic_magnus_norm_period).
  Method method{Method::kAutomatic};
  /// > 0: use exactly this many steps per base period and skip the N-vs-2N check.
  int fixed_steps{0};
  int min_steps{8};        ///< smallest step count tried per base period [-]
  int max_steps{1 << 16};  ///< give up (status kNotConverged) beyond this many steps [-]
  /// Convergence: the estimated error of every watched multiplier of the reported monodromy
  /// (absolute, on mu over the full period T) must be at most this [-]. Without extrapolation
  /// the estimate is |mu(N) - mu(2N)| (matched pairwise), divided by 15 once two successive
  /// doublings show 4th-order reduction, in full otherwise; with extrapolation see below.
  double multiplier_tolerance{1e-8};
  /// Report the Richardson extrapolation R_2N = (16 Phi_2N - Phi_N) / 15 of the last two
  /// fixed-step monodromies (all fixed-step methods here have order 4; Hairer, Norsett &
  /// Wanner, Solving ODEs I, Sec. II.9), which cancels the h^4 error term. The estimate is then
  /// |mu(R_2N) - mu(R_N)| (|mu(R_2N) - mu(Phi_N)| at the first doubling), divided by 8 once
  /// two successive R-differences fall by >= 16 (R has order >= 5, so the asymptotic reduction
  /// is >= 32; 8 leaves room for the irregular reductions seen before that), in full
  /// otherwise. The plain estimate is kept alongside; the analysis stops as soon as either meets
  /// multiplier_tolerance and reports the matrix that estimate belongs to (`extrapolated`
  /// says which), so extrapolation never costs more steps. Ignored by kDormandPrince54 and
  /// with fixed_steps.
  bool richardson_extrapolation{true};
  /// Multipliers with |mu| >= watch_radius are watched; the largest one always is [-].
  double watch_radius{0.05};
  /// Watched multipliers closer than this to each other are checked through their mean (a
  /// defective multiplier splits by the square root of the error; its mean does not) [-].
  double cluster_radius{1e-3};
  /// Lower bound on N for the exponential Runge-Kutta methods (kExponentialRK4, kLawson4, which
  /// treat P explicitly): h * max_t ||P(t)||_inf <= this [-].
  double max_step_times_periodic_norm{1.0};
  /// The same bound for kMagnus4, which exponentiates P with L and stays accurate far beyond
  /// h ||P|| = 1 (on Configuration I at 200-4090 RPM and 8 deg its error is in the asymptotic
  /// h^4 regime from h ||P|| <= 3-13); the bound keeps the first level out of the
  /// pre-asymptotic range where N and 2N can agree by accident [-].
  double magnus_max_step_times_periodic_norm{8.0};
  /// Method::kAutomatic uses kMagnus4 when (base period) * max_t ||P(t)||_inf is at least this,
  /// kExponentialRK4 otherwise [-]. The crossover was measured on Configuration I closed loops
  /// (46 states, 0-8 deg, 100-5000 RPM, tolerance 1e-6; docs/performance.md, round 4): below
  /// ~80 ETDRK4's cheaper step wins, above ~150 Magnus's 4-8x fewer steps do.
  double automatic_magnus_norm_period{100.0};
  /// Lower bound on N: h * (highest harmonic frequency) <= this [rad].
  double max_phase_per_step{1.0};
  /// Lower bound on N for kRungeKutta4: h * (rho(L) + ||P||) <= this (RK4 stability 2.78) [-].
  double rk4_max_step_times_spectral_radius{2.5};
  DormandPrinceOptions dopri;  ///< tolerances of the kDormandPrince54 reference
  /// Verdict band: |max Re lambda| below max(this, the estimated exponent error) is kMarginal
  /// [1/s].
  double stability_tolerance_per_s{1e-9};
  /// Associate each multiplier with a nominal mode (eigenvector of E0^-1 A0). Costs the
  /// eigenvectors of the monodromy.
  bool associate_nominal_modes{true};
  /// For callers that need only the verdict (verdict-only maps): stop refining as soon as the
  /// spectral radius over the base period is farther from 1 than verdict_certainty_factor x the
  /// estimated multiplier error (status kVerdictDecided), instead of at multiplier_tolerance.
  /// Each level saved halves the work. The estimate must have been formed from two levels
  /// (never from the first monodromy alone).
  bool decide_verdict_early{false};
  /// Safety factor of decide_verdict_early (>= 1) [-]. The estimate is not a bound (it has
  /// undersold the true error up to ~1.4x in the tests), hence a margin of 10.
  double verdict_certainty_factor{10.0};
  /// Dense monodromy or dominant multipliers only (see EigenSolver).
  EigenSolver eigen_solver{EigenSolver::kAutomatic};
  /// kDominantSubspace: multipliers with |mu| >= this (over the full period T) are computed and
  /// error-controlled like the dense analysis's watched ones; the others are bounded [-], in
  /// (0, 1).
  double dominant_radius{0.25};
  /// The start subspace holds the nominal modes with |exp(lambda T)| >= dominant_radius x this,
  /// so subspace iteration converges at a rate of about this per iteration [-], in (0, 1).
  double dominant_guard_ratio{0.05};
  /// kAutomatic never chooses kDominantSubspace below this many states (the shipped
  /// Configuration I models, 46 and 58 states, keep the dense analysis bit for bit) [-].
  int dominant_min_states{100};
  /// kDominantSubspace: singular values of the periodic coefficients below this x
  /// max(||P||, ||L||) are dropped from P(t) = W Y(t) [-], in [0, 1e-3). The Configuration I
  /// closed loops have ~14 coupling directions above 1e-9 and a floor of 1e-12..1e-10 left by the
  /// entries robust::ClosedLoopSystem drops (below 1e-10 of the mean stiffness), but 1e-9 is not
  /// safe: on the full FE model (334 states, ||L|| set by modes up to 99 kHz) it kept rank 105 and
  /// gave max Re lambda = -0.0596 against the dense -0.0416 1/s; 1e-13 (rank 137) and 0 (no
  /// truncation) give -0.0416067 (docs/validation/floquet.md). Hence 1e-13: the rank then mostly
  /// measures that floor, and the subspace saves the n^3 of the step, not the rank.
  double periodic_rank_tolerance{1e-13};
  /// Subspace iterations allowed per step-count level before the level counts as not
  /// converged [-], >= 1.
  int dominant_max_iterations{40};
  /// Checks every field, naming the bad one.
  bool IsValid(std::string* error) const;
};

/// Outcome of the computation (not of the stability question).
enum class FloquetStatus {
  kConverged,  ///< every watched multiplier met multiplier_tolerance (or fixed_steps used)
  /// decide_verdict_early: stopped before multiplier_tolerance because rho was farther from 1
  /// than verdict_certainty_factor x the estimated error; the verdict is settled, the
  /// multipliers are only as accurate as estimated_multiplier_error says.
  kVerdictDecided,
  kNotConverged,  ///< max_steps reached; the finest result is reported
  kFailed,        ///< non-finite monodromy or the DOPRI reference gave up
};

/// The stability verdict (thesis Eq. 4.28).
enum class Verdict { kStable, kUnstable, kMarginal };

/// One Floquet multiplier and what it belongs to.
struct FloquetMultiplier {
  std::complex<double> multiplier;  ///< mu, eigenvalue of Phi(T) [-]
  /// lambda = ln(mu_b) / (T/g), principal branch of the log of the base-period multiplier
  /// mu_b (mu = mu_b^g). Re lambda = ln|mu| / T is unique; Im lambda is only defined modulo
  /// 2 pi g / T (the branch issue). [1/s]
  std::complex<double> exponent_per_s;
  /// Im lambda moved by a multiple of 2 pi g / T to lie nearest the frequency of the associated
  /// nominal mode: the physical whirl/vibration frequency when the periodic part is a small
  /// perturbation. Equals Im exponent_per_s if no association was made. [rad/s]
  double frequency_rad_s{0.0};
  int nominal_mode{-1};  ///< index into FloquetResult::nominal_eigenvalues, -1 if not associated
  /// Share of the Floquet eigenvector on that nominal mode, sum_j |c_j| normalised (1 = pure).
  double participation{0.0};
  /// |mu(N) - mu(2N)| for watched multipliers, NaN for the others or without the check.
  double convergence_error{0.0};
};

/// Result of AnalyzeFloquet (a value: status + message + data).
struct FloquetResult {
  FloquetStatus status{FloquetStatus::kFailed};
  std::string message;  ///< human-readable account of what was done
  Method method{Method::kExponentialRK4};
  Eigen::MatrixXd monodromy;  ///< Phi(T), user state order (empty for kDominantSubspace)
  /// All n (kDense) or the m of the dominant subspace (kDominantSubspace), by |mu| descending.
  std::vector<FloquetMultiplier> multipliers;
  double spectral_radius{0.0};  ///< max |mu| [-]
  /// The margin: max Re lambda [1/s] (< 0 stable). Continuous in the data and piecewise
  /// smooth, so it suits optimisers as a constraint.
  double max_real_exponent_per_s{0.0};
  Verdict verdict{Verdict::kMarginal};
  int steps{0};  ///< steps per base period of the finest monodromy computed
  /// The reported monodromy is the Richardson extrapolation of the N- and 2N-step ones.
  bool extrapolated{false};
  int period_multiplicity{1};  ///< g: Phi(T) = Phi(T/g)^g
  /// Estimated max error of the watched multipliers (see multiplier_tolerance; NaN unchecked).
  double estimated_multiplier_error{0.0};
  int monodromies_computed{0};  ///< monodromy evaluations spent (N, 2N, ...)
  bool reused_factors{false};   ///< the exponential factors came from the workspace cache
  std::vector<std::complex<double>> nominal_eigenvalues;    ///< eig(E0^-1 A0) [1/s]
  EigenSolver eigen_solver_given{EigenSolver::kAutomatic};  ///< as asked in the options
  EigenSolver eigen_solver_used{EigenSolver::kDense};       ///< as resolved
  /// kDominantSubspace: every multiplier not in `multipliers` has |mu| below this (the smallest
  /// Ritz value of the converged subspace over T; subspace iteration keeps the m largest);
  /// 0 for the dense analysis, which computes all n [-].
  double bounded_radius{0.0};
  int subspace_dimension{0};   ///< kDominantSubspace: m, the block size [-]
  int subspace_iterations{0};  ///< kDominantSubspace: block monodromy applications, all levels
  int periodic_rank{0};        ///< kDominantSubspace: rho of P(t) = W Y(t) [-]
  /// One line: verdict, margin, radius, steps, error.
  std::string BriefReport() const;
};

/// Per-thread workspace for AnalyzeFloquet. It also caches, for the last constant part and base
/// period it saw, the exponential factors of every step count tried and the nominal eigen-
/// decomposition, so repeated calls at one operating point (same E0, A0, T; different periodic
/// parts) skip every matrix exponential. The cache is checked by exact comparison of L.
class FloquetWorkspace {
 public:
  /// Sized for `system` (and for any system of the same n and active-row count).
  explicit FloquetWorkspace(const PreparedSystem& system);
  ~FloquetWorkspace();
  FloquetWorkspace(FloquetWorkspace&&) noexcept;
  FloquetWorkspace& operator=(FloquetWorkspace&&) noexcept;
  /// True if the sizes fit `system`.
  bool Fits(const PreparedSystem& system) const;
  /// Drops the cached factors.
  void ClearCache();

  struct Impl;  ///< internal storage (defined in floquet.cc)

 private:
  friend struct FloquetWorkspaceAccess;
  std::unique_ptr<Impl> impl_;
};

/// Floquet analysis: monodromy over T, multipliers, exponents, verdict and margin. Step count:
/// from the lower bounds in `options`, doubled until every watched multiplier agrees between
/// successive levels (matched pairwise); the Richardson extrapolation of the last two levels
/// (or, with richardson_extrapolation off, the 2N result) is reported. A constant system is taken
/// exactly: exponents are eig(E0^-1 A0), Phi = exp(L T). Throws InputError for invalid
/// options or a workspace of the wrong size.
FloquetResult AnalyzeFloquet(const PreparedSystem& system, const FloquetOptions& options,
                             FloquetWorkspace* workspace);

/// Convenience: prepares `system` and a workspace, then analyses.
FloquetResult AnalyzeFloquet(const PeriodicSystem& system, const FloquetOptions& options = {});

/// How far a computed set of multipliers is from a reference analysis: the largest distance from
/// a reference multiplier with |mu| >= watch_radius to the nearest of `multipliers` [-]. For
/// checking one method against another (tests, benchmarks, method studies).
double MaxMultiplierDistance(const FloquetResult& reference, const Eigen::VectorXcd& multipliers,
                             double watch_radius);
/// The same with the multipliers of `result`.
double MaxMultiplierDistance(const FloquetResult& reference, const FloquetResult& result,
                             double watch_radius);

/// Options of AnalyzeFrozenPhase.
struct FrozenPhaseOptions {
  int num_phases{90};                      ///< uniform samples of psi in [0, 2 pi) [-]
  int refinement_iterations{40};           ///< golden-section steps around the worst sample [-]
  double stability_tolerance_per_s{1e-9};  ///< |margin| below this is kMarginal [1/s]
  /// Checks every field, naming the bad one.
  bool IsValid(std::string* error) const;
};

/// Result of AnalyzeFrozenPhase.
struct FrozenPhaseResult {
  std::string message;                  ///< what was done
  double worst_phase_rad{0.0};          ///< psi* = w t at the worst frozen system [rad]
  double max_real_exponent_per_s{0.0};  ///< max over psi of max Re eig [1/s] (the margin)
  Verdict verdict{Verdict::kMarginal};
  std::vector<std::complex<double>> eigenvalues;  ///< of the worst frozen system [1/s]
};

/// Zero shaft speed when the periodic terms do not scale with speed (e.g. misalignment-induced
/// NCV stiffness under load torque): the shaft rests at a frozen angle and the system is the
/// constant E(psi)^-1 A(psi) with psi = w t frozen. The verdict is the worst case over psi in
/// [0, 2 pi); for the drivelines (T = pi / Omega, w = 2 Omega) the shaft angle is
/// theta0 = psi / 2 in [0, pi). `system.period_s()` only fixes the meaning of the harmonics.
FrozenPhaseResult AnalyzeFrozenPhase(const PreparedSystem& system,
                                     const FrozenPhaseOptions& options = {});

}  // namespace design::floquet
