#pragma once
// Library-internal entry points of the Floquet engine (not installed, not part of the API).

#include <Eigen/Dense>
#include <vector>

#include "design/floquet/monodromy.h"

namespace design::floquet::internal {

/// The monodromy over the base period in the internal coordinates of `system` (permuted and
/// balanced, see PreparedSystem::InternalToUser), where AnalyzeFloquet takes eigenvalues: the
/// eigen-solvers are not invariant under the badly scaled units of closed AMB loops. `factors`
/// is used by the exponential methods, `steps` by kRungeKutta4, `dopri` by kDormandPrince54.
MonodromyInfo InternalMonodromy(const PreparedSystem& system, Method method,
                                const ExponentialFactors* factors, int steps,
                                const DormandPrinceOptions& dopri, MonodromyWorkspace* workspace,
                                Eigen::Ref<Eigen::MatrixXd> phi);

}  // namespace design::floquet::internal

namespace design::floquet::internal {

/// The active rows of the periodic part as a low-rank product P(t) = W Y(t) (internal
/// coordinates): W (r x rho) orthonormal, spanning the column space of every Fourier
/// coefficient of P, and Y(t) = W^T P(t) (rho x n) as a Fourier series. An NCV chain acts
/// through a few coupling coordinates q_c = S q, so rho is the number of those (about 16)
/// whatever the model order.
struct LowRankPeriodicPart {
  Eigen::MatrixXd w;                          ///< r x rho
  std::vector<int> orders;                    ///< as PreparedSystem::periodic_orders()
  std::vector<Eigen::MatrixXd> sine, cosine;  ///< W^T S_k, W^T C_k (rho x n)
  /// No series (a descriptor system whose E(t)^-1 did not converge to one): Y(t) = W^T P(t)
  /// from PreparedSystem::EvaluatePeriodicRows, W from samples of P.
  const PreparedSystem* sampled{nullptr};
  /// max ||P - W W^T P||_inf / max(||P||, ||L||) over the coefficients, or over 16 times
  /// between the samples [-].
  double relative_error{0.0};
  int rank() const { return static_cast<int>(w.cols()); }
  /// Y(t) into `y` (rho x n); t in base-period coordinates [s]. `scratch` and `rows` (r x n)
  /// are used by a sampled part only. No allocation.
  void Evaluate(double t_s, double base_period_s, PreparedSystem::Scratch* scratch,
                Eigen::MatrixXd* rows, Eigen::Ref<Eigen::MatrixXd> y) const;
};

/// Factorises the periodic series of `system` (column-pivoted QR of [S_1 C_1 S_2 ...], rank
/// at |R_ii| > tolerance x max(|R_00|, ||P||, ||L||)); without a series, of 64 samples of
/// P(t). False for a callable system (all rows active, no structure to exploit).
bool FactorPeriodicPart(const PreparedSystem& system, double tolerance, LowRankPeriodicPart* out);

/// ETDRK4-B (the same scheme as the dense step, Method::kExponentialRK4) applied to a block of
/// m vectors through the low-rank periodic part: per step 2 n^2 m for exp(Lh/2) X and exp(Lh) X
/// and 11 n rho m for the rest. Sized once; Apply performs no heap allocation for n up to ~120
/// (beyond that Eigen's GEMM takes its packing buffers from the heap).
class LowRankBlockStepper {
 public:
  /// Storage for blocks of `block` columns of `system` with the periodic part `p`.
  LowRankBlockStepper(const PreparedSystem& system, const LowRankPeriodicPart& p, int block);
  /// The phi-function blocks times W for `factors` (kExponentialRK4; allocates, O(n r rho)).
  void SetFactors(const ExponentialFactors& factors);
  /// z = Phi(T/g) q over the base period with the factors set last (internal coordinates).
  /// q and z are n x block and must not alias.
  void Apply(const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::Ref<Eigen::MatrixXd> z);
  int block() const { return block_; }

 private:
  const PreparedSystem& system_;
  const LowRankPeriodicPart& p_;
  const ExponentialFactors* factors_{nullptr};
  int block_{0};
  Eigen::MatrixXd g1_, g2_, g3_, g4_;   // phi-blocks x W: n x rho, n x rho, n x 2rho, n x 3rho
  Eigen::MatrixXd y0_, ym_, y1_;        // rho x n
  PreparedSystem::Scratch scratch_;     // a sampled periodic part's evaluation
  Eigen::MatrixXd rows_;                // r x n, the same
  Eigen::MatrixXd x_, ex_, a_, b_, c_;  // n x block
  Eigen::MatrixXd z0_, za_, zb_, zc_, stack_;  // rho x block, stack 3 rho x block
};

}  // namespace design::floquet::internal
