#pragma once
// The H∞ norm ‖G‖∞ = sup_ω σ̄(G(jω)) of a stable continuous-time system, two ways:
//  - HinfNorm: SLICOT AB13DD (Bruinsma & Steinbuch, Systems & Control Letters 14, 1990, with
//    SLICOT's structure-exploiting refinements), the production path;
//  - HinfNormByHamiltonianBisection: an independent implementation in Eigen, the check. For
//    γ > σ̄(D), ‖G‖∞ ≥ γ iff the Hamiltonian
//        H(γ) = [ A + B R⁻¹DᵀC        B R⁻¹ Bᵀ          ]     R = γ²I − DᵀD
//               [ −Cᵀ(I + D R⁻¹Dᵀ)C   −(A + B R⁻¹DᵀC)ᵀ ]
//    has an eigenvalue on the imaginary axis (Boyd, Balakrishnan & Kabamba, Math. Control
//    Signals Systems 2, 1989). Lower bounds are certified by evaluating σ̄(G(jω)) at the
//    crossing frequencies and their midpoints (which also speeds the bisection up, after
//    Boyd & Balakrishnan 1990), upper bounds by H(γ) having no imaginary eigenvalue.

#include <string>

#include "design/hinf/state_space.h"

namespace design::hinf {

/// Options of both norm computations.
struct HinfNormOptions {
  /// Relative accuracy of the norm [-], in (0, 0.1]: AB13DD's TOL; the bisection's stopping
  /// rule upper/lower − 1 ≤ this.
  double relative_tolerance{1e-10};
  /// Balance (A, B, C) before AB13DD (its EQUIL = 'S').
  bool equilibrate{true};
  /// Bisection only: an eigenvalue λ of H(γ) is taken as imaginary when |Re λ| ≤ this × ‖H‖₁
  /// [-]; every such candidate is then confirmed or rejected by evaluating σ̄(G(jω)).
  double imaginary_axis_tolerance{1e-8};
  int max_iterations{200};  ///< bisection steps before giving up, ≥ 1
  /// Checks the ranges, naming the bad field.
  bool IsValid(std::string* error) const;
};

/// Outcome of a norm computation.
enum class NormStatus {
  kOk,            ///< norm and peak frequency are valid
  kUnstable,      ///< A has an eigenvalue with Re λ ≥ 0: the H∞ norm is infinite
  kNotConverged,  ///< the iteration stopped before the tolerance (value is a lower bound)
  kFailed,        ///< a LAPACK/SLICOT step failed (see message)
};

/// ‖G‖∞ and where it is attained.
struct HinfNormResult {
  NormStatus status{NormStatus::kFailed};
  std::string message;
  double norm{0.0};                ///< ‖G‖∞ (the certified lower bound for the bisection) [-]
  double upper_bound{0.0};         ///< bisection: the bound proved by H(γ) [-]; AB13DD: = norm
  double peak_frequency_rad_s{0};  ///< ω where σ̄(G(jω)) = norm; +∞ when the peak is at ω = ∞
  int iterations{0};               ///< bisection steps (0 for AB13DD)
  bool ok() const { return status == NormStatus::kOk; }
};

/// ‖G‖∞ by SLICOT AB13DD. Throws InputError on invalid `system` or `options`; an unstable
/// system is reported (kUnstable), not computed (AB13DD would return its L∞ norm).
HinfNormResult HinfNorm(const StateSpace& system, const HinfNormOptions& options = {});

/// ‖G‖∞ by Hamiltonian bisection in Eigen (independent of SLICOT): the check of HinfNorm.
/// O(n³) per step on a 2n × 2n eigenproblem; meant for checks, not for large loops.
HinfNormResult HinfNormByHamiltonianBisection(const StateSpace& system,
                                              const HinfNormOptions& options = {});

}  // namespace design::hinf
