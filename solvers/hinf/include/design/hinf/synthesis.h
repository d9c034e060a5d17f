#pragma once
// Full-order output-feedback H∞ synthesis of a continuous-time generalised plant
// (design/hinf/state_space.h): the smallest γ (to a relative tolerance) for which a stabilising
// controller K with ‖F_l(P, K)‖∞ < γ exists, and the central controller at that γ
// (Glover & Doyle, Systems & Control Letters 11, 1988; the SLICOT routine SB10FD, which
// implements their formulas as modified by Petkov, Gu & Konstantinov, 1998).
//
// The γ-iteration. SLICOT's SB10AD iterates itself (JOB = 1: an absolute step halved from a
// feasible start), but in Debian's SLICOT 5.0 its Parrott bound is read from overwritten
// workspace and it refuses every γ below a spurious bound on some plants (see synthesis.cc).
// Here SB10FD (one suboptimal design at a given γ), accepted when both Riccati equations are
// solved and the closed loop formed in Eigen is stable, is the oracle of a geometric bisection
// on a bracket [γ_lower, γ_upper] with γ_upper feasible and γ_lower proved infeasible (or a
// lower bound), so the tolerance is relative and the result says what was proved. The
// bracket starts cheaply:
//  - lower: at ω = ∞ and at a few frequencies ω (0 and the natural frequencies of A) every
//    closed loop is G11 + G12 Q G21 for some Q, so γ_opt ≥ max(‖(I − G12G12⁺) G11‖,
//    ‖G11 (I − G21⁺G21)‖) at each ω (Parrott's bound, Zhou–Doyle–Glover Thm. 2.22, pointwise);
//  - upper: for a stable A, K = 0 is stabilising, so γ_opt ≤ ‖G11‖∞ (AB13DD); otherwise the
//    first γ that passes the oracle, trying 4× the lower bound and ×4 from there.
// A start γ far above the optimum therefore costs log₂ of log(ratio) steps, not log(ratio).
//
// Regularisation. SB10FD needs D12 of full column rank and D21 of full row rank (no cheap
// control, no noise-free measurement). The thesis's Configuration II plant has D12 = D21 = 0.
// With Regularization::kAutomatic (default) a rank-deficient D12 gets extra performance outputs
// z_u = ε_u u, and a rank-deficient D21 extra disturbances w_n entering the measurements as
// ε_w w_n:
//        | A      | B1      0     B2     |
//   P̂ =  | C1     | D11     0     D12    |
//        | 0      | 0       0     ε_u I  |
//        | C2     | D21     ε_w I D22    |
// γ of P̂ is an upper bound of the closed-loop norm of P with the same controller (z and w of
// P are a subset), and tends to the infimum of the singular problem as ε → 0 (at the price of
// controller gains growing like 1/ε). The result reports γ at ε and, by default, at ε/10, so the
// effect of the weights on γ is seen (HinfSynthesisResult::gamma_at_tenth_weights).

#include <array>
#include <limits>
#include <string>

#include "design/hinf/state_space.h"

namespace design::hinf {

/// When to add the regularising outputs and disturbances (see the file comment).
enum class Regularization {
  kAutomatic,  ///< only where D12 lacks full column rank / D21 lacks full row rank
  kAlways,     ///< always both (ε_u I under D12, ε_w I beside D21)
  kNever,      ///< never: a rank-deficient D12/D21 is reported (kRankCondition)
};

/// Options of SynthesizeHinf.
struct HinfSynthesisOptions {
  /// Stop when γ_upper / γ_lower − 1 ≤ this [-], in (0, 1).
  double relative_tolerance{1e-3};
  /// > 0: the first γ tried for the upper end (γ_given); it is raised ×4 until feasible.
  /// 0: automatic (see the file comment) [-].
  double initial_gamma{0.0};
  /// Give up (kInfeasible) when no γ ≤ this is feasible [-].
  double max_gamma{1e12};
  int max_iterations{200};  ///< oracle calls in all, ≥ 1
  /// The closed loop must have every pole with Re λ < −this [1/s] (0: "strictly stable",
  /// tested as Re λ < −ε_machine, as SB10AD's ACTOL).
  double stability_margin_per_s{0.0};
  Regularization regularization{Regularization::kAutomatic};
  /// ε_u: weight of the extra performance outputs z_u = ε_u u, in units of z per unit of u [-].
  /// The plant should be scaled so that the regularised channels are small against the
  /// physical ones: the default suits a plant scaled to O(1) signals.
  double control_weight{1e-3};
  /// ε_w: weight of the extra measurement disturbances, in units of y per unit of w_n [-].
  double measurement_noise_weight{1e-3};
  /// When regularisation was applied, also synthesise with ε_u/10, ε_w/10 and report that γ.
  bool report_regularization_effect{true};
  /// Frequencies (besides 0 and ∞) at which the cheap lower bound is evaluated, ≥ 0.
  int num_bound_frequencies{24};
  /// Checks every field, naming the bad one.
  bool IsValid(std::string* error) const;
};

/// Outcome of SynthesizeHinf.
enum class SynthesisStatus {
  kOk,               ///< γ bracketed to the tolerance; controller valid
  kNotConverged,     ///< max_iterations reached: the controller at γ_upper is valid
  kInfeasible,       ///< no stabilising controller found for γ ≤ max_gamma
  kNotStabilizable,  ///< (A, B2) is not stabilisable or (C2, A) not detectable
  kRankCondition,    ///< a rank condition (SB10FD INFO 1–4) fails: see message
  kFailed,           ///< a numerical step failed (see message)
};

/// The synthesised controller and what was proved about γ.
struct HinfSynthesisResult {
  SynthesisStatus status{SynthesisStatus::kFailed};
  std::string message;  ///< what happened and, on failure, what to change
  /// Feasible end of the bracket: the controller achieves ‖F_l(P̂, K)‖∞ < gamma [-].
  double gamma{std::numeric_limits<double>::infinity()};
  /// Infeasible end: no stabilising controller achieves ‖·‖∞ < gamma_lower [-].
  double gamma_lower{0.0};
  double cheap_lower_bound{0.0};  ///< the Parrott bound that started the bracket [-]
  double initial_gamma_given{0};  ///< options.initial_gamma (0: automatic) [-]
  double initial_gamma_used{0};   ///< the first γ tried for the upper end [-]
  int iterations{0};              ///< SB10FD calls
  StateSpace controller;          ///< K: n states, p2 inputs (y), m2 outputs (u)
  /// F_l(P, K) of the plant as given (no regularising channels), formed in Eigen.
  StateSpace closed_loop;
  /// max Re λ of the closed loop [1/s] (< 0: stabilising).
  double closed_loop_spectral_abscissa{0.0};
  /// SB10FD's RCOND at γ: control and measurement transformations, X- and Y-Riccati [-].
  std::array<double, 4> rcond{{0, 0, 0, 0}};
  /// The plant actually synthesised (P̂; equals the input when no regularisation was applied).
  GeneralizedPlant synthesized_plant;
  double control_weight_used{0.0};            ///< ε_u applied (0: none) [-]
  double measurement_noise_weight_used{0.0};  ///< ε_w applied (0: none) [-]
  /// γ of the plant regularised with ε/10 (NaN when not computed) [-].
  double gamma_at_tenth_weights{std::numeric_limits<double>::quiet_NaN()};
  bool ok() const { return status == SynthesisStatus::kOk; }
  /// One line: status, γ bracket, iterations.
  std::string BriefReport() const;
};

/// Name of a status ("ok", "not_converged", "infeasible", ...).
std::string StatusName(SynthesisStatus status);

/// H∞ synthesis of `plant` (see the file comment). Throws InputError if the plant or the
/// options are invalid; everything the numbers decide (rank conditions, stabilisability,
/// infeasibility) is reported in the result with what to change.
HinfSynthesisResult SynthesizeHinf(const GeneralizedPlant& plant,
                                   const HinfSynthesisOptions& options = {});

/// One suboptimal design at a fixed γ (SB10FD and the closed-loop stability check), after the
/// same checks and regularisation as SynthesizeHinf. kInfeasible when γ is not achievable.
HinfSynthesisResult SynthesizeHinfAtGamma(const GeneralizedPlant& plant, double gamma,
                                          const HinfSynthesisOptions& options = {});

/// The cheap lower bound of γ_opt (Parrott's bound at ω = ∞, 0 and `num_frequencies` more
/// frequencies spread over the natural frequencies of A) [-]. Valid for any plant.
double GammaLowerBound(const GeneralizedPlant& plant, int num_frequencies = 24);

}  // namespace design::hinf
