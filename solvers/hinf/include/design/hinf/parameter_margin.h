#pragma once
// Stability margin of a closed loop against one real parameter entering affinely,
//
//   A(δ) = A + δ A_T,   A_T = B_p C_q   (an LFT with Δ = δ·I, thesis Eq. 5.21–5.22),
//
// two ways:
//  - the small-gain bound δ_stab = 1/‖C_q (sI − A)⁻¹ B_p‖∞: A(δ) is stable for every
//    |δ| < δ_stab. It treats Δ as an arbitrary complex full block, so for a repeated real
//    scalar it is only sufficient, and it depends on how A_T is factorised (B_p S, S⁻¹ C_q gives
//    another bound for every invertible S): here the SVD-balanced factorisation
//    B_p = U_r Σ_r^½, C_q = Σ_r^½ V_rᵀ of A_T = U Σ Vᵀ (rank r by a relative tolerance);
//  - the exact margins δ₊ > 0, δ₋ > 0: the first δ outward from 0 where max Re λ(A(δ)) reaches 0,
//    found by sweeping δ geometrically outward from δ_stab (below which nothing can cross) and
//    bisecting the first sign change; each is confirmed by the spectral abscissa just inside
//    (< 0) and just outside (≥ 0). The sweep can step over an instability band narrower than
//    its ratio (sweep_ratio); it cannot report a margin the direct check does not confirm.
// Units: δ in the parameter's unit (per °F for the thesis's temperature, Eq. 5.6), A_T per that
// unit. For Configuration II A_T contains δc·Ω·K_rd, so the margins depend on the speed Ω.

#include <Eigen/Dense>
#include <limits>
#include <string>

namespace design::hinf {

/// Options of RealParameterMargin.
struct ParameterMarginOptions {
  double relative_tolerance{1e-8};  ///< bisection: (δ_out − δ_in)/δ_in ≤ this [-], > 0
  double sweep_ratio{1.02};         ///< δ_{k+1}/δ_k of the outward sweep [-], > 1
  /// Search up to |δ| = this [parameter unit]; beyond it the margin is reported as +∞.
  double max_abs_parameter{1e6};
  double rank_tolerance{1e-12};  ///< singular values of A_T below this × σ_max are dropped [-]
  /// Checks the ranges, naming the bad field.
  bool IsValid(std::string* error) const;
};

/// The small-gain bound, the exact margins and their direct checks.
struct ParameterMarginResult {
  bool ok{false};
  std::string message;
  /// 1/‖C_q (sI − A)⁻¹ B_p‖∞ with the SVD-balanced factorisation [parameter unit].
  double small_gain_bound{0.0};
  int factor_rank{0};  ///< r: the number of columns of B_p
  double upper_margin{std::numeric_limits<double>::infinity()};  ///< δ₊ [parameter unit]
  double lower_margin{std::numeric_limits<double>::infinity()};  ///< δ₋: unstable at −δ₋
  /// max Re λ(A(δ)) at (1 − 10 tol)·δ₊ and (1 + 10 tol)·δ₊ [1/s] (NaN when δ₊ = ∞).
  double upper_inside_abscissa{std::numeric_limits<double>::quiet_NaN()};
  double upper_outside_abscissa{std::numeric_limits<double>::quiet_NaN()};
  /// The same at −(1 ∓ 10 tol)·δ₋ [1/s].
  double lower_inside_abscissa{std::numeric_limits<double>::quiet_NaN()};
  double lower_outside_abscissa{std::numeric_limits<double>::quiet_NaN()};
  int eigenvalue_evaluations{0};  ///< spectral abscissae computed in the sweeps and bisections
};

/// Margins of A + δ A_T (A: the nominal closed loop, stable). Throws InputError when the shapes
/// differ, A is not stable, A_T = 0, or the options are invalid.
ParameterMarginResult RealParameterMargin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& A_T,
                                          const ParameterMarginOptions& options = {});

}  // namespace design::hinf
