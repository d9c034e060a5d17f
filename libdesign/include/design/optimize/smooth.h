#pragma once
// Smooth surrogates of nonsmooth quantities for gradient solvers. A worst case over a grid
// (the largest Floquet exponent over an uncertainty box, the peak sensitivity over frequency)
// is a max: continuous but kinked wherever the worst grid point changes, which breaks the
// quasi-Newton models of Ipopt and SLSQP. The log-sum-exp function
//   M_τ(v) = τ ln Σ_i exp(v_i/τ) = max v + τ ln Σ_i exp((v_i − max v)/τ)
// is smooth, convex, and brackets the max: max v ≤ M_τ(v) ≤ max v + τ ln N (N values). Its
// gradient is the softmax ∂M_τ/∂v_i = exp((v_i − M_τ)/τ), weights ≥ 0 summing to 1.
// Choosing τ: the bias is at most τ ln N, so τ = ε/ln N keeps it below ε (in v's unit); too small
// a τ brings the kinks back (curvature ~ 1/τ). Derivative-free drivers (COBYLA, BOBYQA, SBPLX,
// DIRECT-L ...) can take the true max. A study states which one it optimises.

#include <Eigen/Dense>

namespace design::optimize {

/// M_τ(v), the log-sum-exp smooth maximum with temperature τ = `temperature` (> 0, in v's unit;
/// InputError otherwise). Computed with the max shifted out (no overflow). If `weights` is
/// given it receives the softmax gradient ∂M_τ/∂v. NaN if any v_i is NaN; v must be non-empty.
double SmoothMax(const Eigen::Ref<const Eigen::VectorXd>& values, double temperature,
                 Eigen::VectorXd* weights = nullptr);

/// −M_τ(−v): a smooth minimum, min v − τ ln N ≤ SmoothMin ≤ min v.
double SmoothMin(const Eigen::Ref<const Eigen::VectorXd>& values, double temperature,
                 Eigen::VectorXd* weights = nullptr);

}  // namespace design::optimize
