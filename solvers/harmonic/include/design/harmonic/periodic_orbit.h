#pragma once
// The periodic steady state of a forced linear time-periodic system by time integration: the
// reference the harmonic balance is checked and benchmarked against (a second method, sharing
// nothing with it but the system).
//
// The forced system E(t) x' = A(t) x + f(t), y = C x, with f a trigonometric polynomial in
// harmonics of Ω, is made homogeneous by adding states: a constant e (e' = 0, e(0) = 1) and an
// oscillator pair (c_k, s_k) per forcing harmonic (c_k' = −kΩ s_k, s_k' = kΩ c_k, starting at
// (1, 0)) generate f; accumulator states w' = y, y cos kΩt, y sin kΩt (k ≤ H) integrate the
// Fourier coefficients of y. One monodromy over the common period 2π/Ω (adaptive
// Dormand–Prince, floquet::ComputeMonodromyDormandPrince) gives the periodic initial state
// x_0 = (I − Φ_xx)⁻¹ Φ_xz z_0 and, from the accumulators, the coefficients of y. Cost: one
// monodromy of n + 1 + 2K + r(2H + 1) states.

#include <Eigen/Dense>

#include "design/floquet/monodromy.h"
#include "design/floquet/periodic_system.h"

namespace design::harmonic {

/// What PeriodicOrbitByIntegration returns.
struct IntegratedOrbit {
  /// y_0; y_s1; y_c1; …; y_sH; y_cH (blocks of C's rows; y = y_0 + Σ y_sk sin kΩt + y_ck cos
  /// kΩt).
  Eigen::VectorXd coefficients;
  bool ok{false};  ///< the integrator met its tolerance
  int steps{0};    ///< accepted Dormand–Prince steps over the period
};

/// The Fourier coefficients of y = C x on the periodic orbit of E(t) x' = A(t) x + f(t), f given
/// by complex coefficients F_0..F_K (columns, base Ω; F_0 real; as HarmonicBalance::Solve),
/// `system` of period 2π/(qΩ). Throws InputError for inconsistent sizes. The orbit is the
/// steady state only if the system is asymptotically stable (not checked here).
IntegratedOrbit PeriodicOrbitByIntegration(const floquet::PeriodicSystem& system, int system_order,
                                           const Eigen::MatrixXcd& forcing,
                                           const Eigen::MatrixXd& output, int num_harmonics,
                                           const floquet::DormandPrinceOptions& options = {});

}  // namespace design::harmonic
