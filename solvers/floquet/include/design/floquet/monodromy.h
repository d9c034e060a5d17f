#pragma once
// Monodromy matrix Phi(T) of x' = (L + P(t)) x by fixed-step exponential integrators and two
// classical references (thesis Eq. 3.29-3.30: Phi(0) = I, columns are the n solutions at T).

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "design/floquet/expm.h"
#include "design/floquet/periodic_system.h"

namespace design::floquet {

namespace internal {
class LowRankBlockStepper;
}  // namespace internal

/// Integrators for the monodromy.
enum class Method {
  /// Krogstad's exponential Runge-Kutta method ETDRK4-B (Krogstad, J. Comput. Phys. 203 (2005)
  /// 72-88; Hochbruck & Ostermann, Acta Numerica 2010, Table 5.2): L is integrated exactly via
  /// exp(Lh/2), exp(Lh) and phi_1..phi_3, P(t) x by 4th-order exponential quadrature. The stiff
  /// constant part is exact, and the phi-weights integrate e^{L(h-s)} exactly against
  /// polynomials, so the step does not have to resolve the AMB poles. kAutomatic's choice for
  /// small periodic parts.
  kExponentialRK4,
  /// Lawson's integrating-factor RK4 (Lawson, SIAM J. Numer. Anal. 4 (1967) 372-380): classical
  /// RK4 in the interaction picture, using only exp(Lh/2), exp(Lh). Cheaper per step, but its
  /// error constant grows with |L| h on stiff coupled modes (order reduction).
  kLawson4,
  /// Classical fixed-step RK4 on L + P(t): a reference; stability needs h rho(L) < 2.78.
  kRungeKutta4,
  /// Adaptive Dormand-Prince 5(4) (Hairer, Norsett & Wanner, Solving ODEs I, Table 5.2) on the
  /// whole matrix with tight tolerances: the tight reference. Its step count is not fixed.
  kDormandPrince54,
  /// Fourth-order Gauss–Magnus integrator (Iserles & Nørsett, Phil. Trans. R. Soc. A 357 (1999)
  /// 983-1019; Blanes, Casas, Oteo & Ros, Phys. Rep. 470 (2009) 151-238, Eq. 253): per step
  /// Φ ← exp(Ω) Φ with Ω = h/2 (A₁ + A₂) + √3 h²/12 [A₂, A₁], A_i = L + P(t + c_i h) at the two
  /// Gauss nodes c = 1/2 ∓ √3/6. The whole A(t) is exponentiated, so the step does not have to
  /// resolve a large but slowly varying periodic part (h‖P‖ ≫ 1 is allowed, unlike the
  /// exponential Runge–Kutta methods, which treat P explicitly): at low shaft speed with large
  /// misalignment (‖P‖T in the hundreds) it needs 10–25× fewer steps than ETDRK4 for the same
  /// multiplier accuracy. The method is time-symmetric, so its error expands in h⁴, h⁶, …. A step
  /// costs one n × n exponential (Padé + squarings) and a commutator, about 2–3× an ETDRK4 step.
  kMagnus4,
  /// AnalyzeFloquet only, and its default: kMagnus4 where the periodic part is large over a
  /// period, otherwise
  /// kExponentialRK4 (see FloquetOptions::automatic_magnus_norm_period). FloquetResult::method
  /// reports the method used. Not accepted by the monodromy functions.
  kAutomatic,
};

/// Name of a method ("exponential_rk4", "lawson4", "rk4", "dopri54", "magnus4", "automatic").
const char* MethodName(Method method);

/// The method named `name` (a MethodName, or "dormand_prince" for kDormandPrince54); false if
/// there is none, `method` unchanged.
bool MethodFromName(const std::string& name, Method* method);

/// Every MethodName, kAutomatic first (for study-file choices).
const std::vector<std::string>& MethodNames();

/// The constant-part propagators for one (L, base period, step count, method) - computed once
/// per operating point and reusable for any periodic part with the same L (the robust sweeps at
/// fixed speed). Immutable after construction; share it between threads freely.
class ExponentialFactors {
 public:
  /// Empty factors (steps() == 0).
  ExponentialFactors() = default;
  /// Builds the factors of `system` for `steps` steps over its base period. For kRungeKutta4,
  /// kDormandPrince54 and kMagnus4 nothing is stored. Allocates; costs about 20 + 4 log2(|L|h)
  /// products.
  ExponentialFactors(const PreparedSystem& system, int steps, Method method);
  /// kExponentialRK4 factors from `half` = phi_0..phi_3 of L h / 2 (internal coordinates, h =
  /// base period / steps), e.g. obtained by DoublePhiFunctions from a finer step count's: then
  /// the set-up costs 4 products (the doubling to L h) instead of 20 + 4 log2(|L|h).
  ExponentialFactors(const PreparedSystem& system, int steps, const PhiFunctions& half);

  /// Steps per base period.
  int steps() const { return steps_; }
  /// Step length h = base period / steps [s].
  double step_s() const { return step_s_; }
  /// Method the factors serve.
  Method method() const { return method_; }
  /// True if these factors were built from exactly this constant part (internal order).
  bool Matches(const PreparedSystem& system) const;

 private:
  friend class MonodromyStepper;
  friend class internal::LowRankBlockStepper;
  void InitKrogstad(const PhiFunctions& half, int active_rows);
  int steps_{0};
  double step_s_{0.0};
  Method method_{Method::kExponentialRK4};
  double base_period_s_{0.0};
  Eigen::MatrixXd l_;       // copy of L for Matches()
  Eigen::MatrixXd e_half_;  // exp(L h / 2)
  Eigen::MatrixXd e_full_;  // exp(L h)
  // Active-column blocks (n x r, n x 2r, n x 3r) with the step length folded in.
  Eigen::MatrixXd g1_;  // ETDRK4: (h/2) phi1(Lh/2)[:,R]      Lawson: (h/2) e^{Lh/2}[:,R]
  Eigen::MatrixXd g2_;  // ETDRK4: h phi2(Lh/2)[:,R]          Lawson: h e^{Lh/2}[:,R]
  Eigen::MatrixXd g3_;  // ETDRK4: [h phi1(Lh), 2h phi2(Lh)]   Lawson: [(h/6)e^{Lh}, (h/3)e^{Lh/2}]
  Eigen::MatrixXd g4_;  // ETDRK4: h [b1 b2 b4](Lh)[:,R]
};

/// Per-thread mutable storage for ComputeMonodromy, sized from one PreparedSystem (Pinocchio's
/// Data). A workspace must not be used by two threads at once.
class MonodromyWorkspace {
 public:
  /// Storage for `system` (allocates once).
  explicit MonodromyWorkspace(const PreparedSystem& system);
  /// True if the sizes fit `system`.
  bool Fits(const PreparedSystem& system) const;

 private:
  friend class MonodromyStepper;
  int n_{0}, r_{0};
  PreparedSystem::Scratch scratch_;
  Eigen::MatrixXd p0_, pm_, p1_, na_, nb_, nc_;  // r x n
  Eigen::MatrixXd stack2_, stack3_;              // 2r x n, 3r x n
  Eigen::MatrixXd a_, b_, c_, u_, x_, y_;        // n x n
  Eigen::MatrixXd k_[7];                         // n x n, classical stages
  Eigen::MatrixXd err_;                          // n x n, DOPRI error estimate
  ExpmWorkspace expm_;                           // Magnus: exp(Omega) per step
};

/// What one monodromy computation did.
struct MonodromyInfo {
  int steps{0};           ///< steps taken over the base period (accepted ones for DOPRI)
  int rejected_steps{0};  ///< DOPRI only
  bool ok{true};          ///< false if DOPRI exhausted max steps or hit a non-finite value
};

/// Options of the adaptive reference kDormandPrince54.
struct DormandPrinceOptions {
  double relative_tolerance{1e-12};  ///< per entry of Phi, relative to max(|Phi_ij|, 1) [-]
  double absolute_tolerance{1e-14};  ///< per entry of Phi [-]
  int max_steps{2000000};            ///< accepted + rejected steps before giving up
  /// Checks tolerances > 0 and max_steps > 0, naming the bad field.
  bool IsValid(std::string* error) const;
};

/// Writes the monodromy over the base period, Phi(T/g), in the user's state order into `phi`
/// (n x n). Fixed-step methods use `factors` (built for `system`'s constant part and the same
/// method; checked). The step loop performs no heap allocation for Fourier systems (n up to
/// ~120, see Expm). kDormandPrince54 ignores `factors` and uses `dopri`.
MonodromyInfo ComputeMonodromy(const PreparedSystem& system, const ExponentialFactors& factors,
                               MonodromyWorkspace* workspace, Eigen::Ref<Eigen::MatrixXd> phi,
                               const DormandPrinceOptions& dopri = {});

/// Fixed-step classical RK4 monodromy with `steps` steps (reference; no factors needed).
MonodromyInfo ComputeMonodromyRungeKutta4(const PreparedSystem& system, int steps,
                                          MonodromyWorkspace* workspace,
                                          Eigen::Ref<Eigen::MatrixXd> phi);

/// Fixed-step fourth-order Gauss–Magnus monodromy with `steps` steps (see Method::kMagnus4; no
/// factors needed). No heap allocation in the step loop for n up to ~120 (see Expm).
MonodromyInfo ComputeMonodromyMagnus4(const PreparedSystem& system, int steps,
                                      MonodromyWorkspace* workspace,
                                      Eigen::Ref<Eigen::MatrixXd> phi);

/// Adaptive Dormand-Prince 5(4) monodromy (tight reference).
MonodromyInfo ComputeMonodromyDormandPrince(const PreparedSystem& system,
                                            const DormandPrinceOptions& options,
                                            MonodromyWorkspace* workspace,
                                            Eigen::Ref<Eigen::MatrixXd> phi);

}  // namespace design::floquet
