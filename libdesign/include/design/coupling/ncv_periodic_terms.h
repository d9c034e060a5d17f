#pragma once
// Linearised periodic NCV coupling terms (thesis Eq. 2.55, 2.58, 2.62 and Appendix B) from the
// exact chain kinematics by forward-mode automatic differentiation, as Fourier series.
//
// With φ_L = θ + f(θ, q), θ = Ω0 t, the load inertia and load torque contribute exactly
//   d/dt(∂T_J/∂q̇) − ∂T_J/∂q = J_L φ̈_L ∇_q φ_L,     Q_T = −T_L(φ̇_L) ∇_q φ_L
// (derivation in docs/ncv-conventions.md). Linearised about the static equilibrium q̄ with
// g = ∇_q f(θ, q̄), H = ∇²_q f(θ, q̄) and subscripts θ for ∂/∂θ, the equations of motion gain
//   M_Δ q̈ + (C_Δ + C_T) q̇ + (K_Δ + K_Γ) δq = F_Δ + F_Γ,   δq = q − q̄,
//   M_Δ = J_L g gᵀ,  C_Δ = 2 J_L Ω0 g g_θᵀ,  K_Δ = J_L Ω0² (f_θθ H + g g_θθᵀ),
//   F_Δ = −J_L Ω0² f_θθ g,
//   K_Γ = T̄(θ) H + T'Ω0 g g_θᵀ,  C_T = T' g gᵀ,  F_Γ = −T̄(θ) g,
// where the load torque is T_L(Ω_L) ≈ T0 + T'(Ω_L − Ω0) and T̄(θ) = T0 + T'Ω0 f_θ is its value
// on the nominal (periodic) load speed Ω0(1 + f_θ). With T' = 0 these are the thesis's
// K_Γ = T_L H, F_Γ = −T_L g. The intermediate shafts' own rigid rotation is taken at Ω0
// (J_L ≫ shaft polar inertia, Eq. 2.17): their polar inertia stays in the shaft model.
//
// All terms are in the coupling coordinates q_c (ncv_kinematics.h); ToModelCoordinates maps
// them to model coordinates through q_c = S q (FE) or q_c = S Φ η (modal).

#include <Eigen/Dense>
#include <limits>
#include <string>
#include <vector>

#include "design/coupling/fourier.h"
#include "design/coupling/ncv_kinematics.h"

namespace design::coupling {

/// f, g = ∇_q f and H = ∇²_q f at one input angle, from nested forward-mode AD.
struct KinematicDerivatives {
  double deviation{0.0};     ///< f = φ_L − θ, rad
  Eigen::VectorXd gradient;  ///< g = ∂f/∂q_c (size 5N + 1), rad per coordinate unit
  Eigen::MatrixXd hessian;   ///< H = ∂²f/∂q_c² (symmetric)
};

/// Exact f, g, H at input angle θ (rad) and coupling coordinates q_c (size 5N + 1).
KinematicDerivatives ComputeKinematicDerivatives(const NcvChain& chain, double input_angle_rad,
                                                 const Eigen::VectorXd& coordinates);

/// The operating point at which the coupling terms are linearised.
struct NcvOperatingPoint {
  /// Ω0: input shaft speed, rad/s (≥ 0; 0 gives the frozen terms, functions of θ0).
  double shaft_speed_rad_s{0.0};
  /// J_L: load (tail-rotor) polar inertia seen on the output shaft, kg·m² (≥ 0).
  double load_inertia_kg_m2{0.0};
  /// T0: resistive load torque at Ω_L = Ω0, N·m (resists the rotation when positive).
  double load_torque_N_m{0.0};
  /// T' = dT_L/dΩ_L at Ω0, N·m·s/rad (a tail rotor's ≈ 2 T0/Ω0; a viscous part adds to it).
  double load_torque_speed_slope_N_m_s{0.0};
  /// q̄: static equilibrium in coupling coordinates (static slopes, static windup, e.g. from
  /// StaticWindup); empty means zero.
  Eigen::VectorXd equilibrium;

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// Controls of the sampling and of the harmonic count.
struct NcvFourierOptions {
  /// Relative size below which a harmonic counts as the tail: a series keeps harmonic k while
  /// some entry exceeds max(relative_tolerance × its largest coefficient, absolute_tolerance).
  /// Dimensionless.
  double relative_tolerance{1e-12};
  /// Absolute size below which a coefficient of f, g or H counts as tail whatever the size of
  /// its series, rad (f in rad; g and H in rad per rad and per rad², since every coupling
  /// coordinate is an angle). The reference per series is 1 rad, the size of what it is
  /// computed from or compared with: f = φ_L − θ is a difference of O(1) angles, so its samples
  /// carry a round-off of about machine epsilon × π however small f is (f = O(β²), about 1e-12
  /// at β = 1e-6 rad, would otherwise never meet the relative test and M would double to
  /// max_samples); g always has the O(1) entry ∂φ_L/∂τ_N = 1 and H the O(1) slope products
  /// (½ cos 2α at an aligned joint), so for them the floor coincides with the relative test;
  /// and f enters the terms only beside g and H (K_Δ = J_L Ω0²(f_θθ H + g g_θθᵀ), T̄ = T0 +
  /// T'Ω0 f_θ), so 1e-12 rad of f is as negligible as 1e-12 of g. The default is therefore
  /// relative_tolerance × 1 rad. ≥ 0 (0 gives the purely relative test); values below about
  /// 1e-15 rad are under the round-off floor and make tiny misalignments run to max_samples.
  double absolute_tolerance{1e-12};
  /// First sample count M over one period θ ∈ [0, π) (power of two ≥ 8); doubled until the
  /// harmonics from M/4 to M/2 are all tail.
  int min_samples{16};
  /// Largest sample count tried before giving up (status kTailAboveTolerance).
  int max_samples{4096};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// Outcome of ComputeNcvPeriodicTerms.
enum class NcvTermsStatus {
  kConverged,           ///< the harmonic tail is below the tolerance and aliasing was checked
  kTailAboveTolerance,  ///< max_samples reached with a tail above tolerance (terms still filled)
};

/// The linearised periodic NCV terms as Fourier series in 2θ (fourier.h: period π in θ,
/// T = π/Ω0 in time, base frequency 2Ω0; harmonic k has cos(2kθ) and sin(2kθ) parts).
/// Matrices are n × n and forcings n × 1 in the coordinates they were computed in
/// (coupling coordinates, or model coordinates after ToModelCoordinates).
struct NcvPeriodicTerms {
  NcvTermsStatus status{NcvTermsStatus::kConverged};  ///< see NcvTermsStatus
  std::string message;                                ///< human-readable summary

  int num_samples{0};          ///< samples M per period used for the terms
  int kinematic_harmonics{0};  ///< harmonics K kept for f, g, H (products carry up to 2K)
  double tail{0.0};            ///< largest relative coefficient of f, g, H above harmonic K
  double aliasing_error{0.0};  ///< largest relative change of f, g, H coefficients M/2 → M

  PeriodicMatrix deviation;  ///< f(θ) = φ_L − θ (1 × 1), rad
  PeriodicMatrix gradient;   ///< g(θ) (n × 1)
  PeriodicMatrix hessian;    ///< H(θ) (n × n)

  PeriodicMatrix inertia_mass;       ///< M_Δ = J_L g gᵀ, kg·m² per coordinate²
  PeriodicMatrix inertia_damping;    ///< C_Δ = 2 J_L Ω0 g g_θᵀ
  PeriodicMatrix inertia_stiffness;  ///< K_Δ = J_L Ω0² (f_θθ H + g g_θθᵀ)
  PeriodicMatrix inertia_forcing;    ///< F_Δ = −J_L Ω0² f_θθ g (right-hand side)
  PeriodicMatrix torque_damping;     ///< C_T = T' g gᵀ
  PeriodicMatrix torque_stiffness;   ///< K_Γ = T̄(θ) H + T'Ω0 g g_θᵀ
  PeriodicMatrix torque_forcing;     ///< F_Γ = −T̄(θ) g (right-hand side)

  /// M_Δ (the only mass term).
  const PeriodicMatrix& Mass() const { return inertia_mass; }
  /// C_Δ + C_T.
  PeriodicMatrix Damping() const { return inertia_damping + torque_damping; }
  /// K_Δ + K_Γ.
  PeriodicMatrix Stiffness() const { return inertia_stiffness + torque_stiffness; }
  /// F_Δ + F_Γ.
  PeriodicMatrix Forcing() const { return inertia_forcing + torque_forcing; }
};

/// The kinematic part of the terms: f, g, H as Fourier series at the equilibrium q̄. It
/// depends on the chain and q̄ only, so a sweep over speed, load inertia or load torque at
/// fixed misalignment and windup computes it once and calls AssembleNcvPeriodicTerms.
struct NcvKinematicSeries {
  NcvTermsStatus status{NcvTermsStatus::kConverged};  ///< see NcvTermsStatus
  std::string message;                                ///< human-readable summary
  int num_samples{0};                                 ///< samples M per period (≥ 4K + 4)
  int kinematic_harmonics{0};                         ///< harmonics K kept
  /// Largest coefficient above harmonic K relative to its series' reference (see
  /// ComputeNcvKinematicSeries).
  double tail{0.0};
  double aliasing_error{0.0};   ///< largest change of the coefficients M/2 → M, same reference
  Eigen::VectorXd equilibrium;  ///< q̄ the series was computed at (coupling coordinates)
  PeriodicMatrix deviation;     ///< f(θ) (1 × 1), rad
  PeriodicMatrix gradient;      ///< g(θ) (n × 1)
  PeriodicMatrix hessian;       ///< H(θ) (n × n)
};

/// Samples f, g, H (nested AD) at θ_j = jπ/M, doubles M from options.min_samples until the
/// harmonics in [M/4, M/2] are tail: below max(options.relative_tolerance × the largest
/// coefficient of f, of g and of H separately, options.absolute_tolerance). Checks aliasing
/// against 2M and keeps the 2M spectrum truncated at K < M/4. `tail` and `aliasing_error` are
/// relative to each series' reference max(largest coefficient, absolute / relative tolerance).
/// `equilibrium` is q̄ (empty = zero). Throws InputError on invalid input; a tail still above
/// tolerance at max_samples is reported in the status.
NcvKinematicSeries ComputeNcvKinematicSeries(const NcvChain& chain,
                                             const Eigen::VectorXd& equilibrium,
                                             const NcvFourierOptions& options = {});

/// Assembles M_Δ, C_Δ, K_Δ, F_Δ, C_T, K_Γ, F_Γ from a kinematic series: θ-derivatives in
/// Fourier space, products sample by sample on the series' M-point grid (exact up to 2K
/// harmonics), transformed back and trimmed. operating_point.equilibrium must be empty or
/// equal series.equilibrium.
NcvPeriodicTerms AssembleNcvPeriodicTerms(const NcvKinematicSeries& series,
                                          const NcvOperatingPoint& operating_point,
                                          const NcvFourierOptions& options = {});

/// ComputeNcvKinematicSeries at operating_point.equilibrium followed by
/// AssembleNcvPeriodicTerms: the linearised periodic NCV terms of `chain` at `operating_point`.
NcvPeriodicTerms ComputeNcvPeriodicTerms(const NcvChain& chain,
                                         const NcvOperatingPoint& operating_point,
                                         const NcvFourierOptions& options = {});

/// The same terms in model coordinates q with q_c = S q (`coupling_from_model` = S,
/// (5N + 1) × n_model; for a modal model pass S Φ): matrices Sᵀ A S, forcings Sᵀ F,
/// g → Sᵀ g, H → Sᵀ H S. S is linear, so this is exact.
NcvPeriodicTerms ToModelCoordinates(const NcvPeriodicTerms& terms,
                                    const Eigen::MatrixXd& coupling_from_model);

/// Static windup of every shaft under the load torque (Eq. 2.14): the twists τ_s that balance
/// each shaft's elastic torque against the load torque's generalised force,
/// k_s τ_s = −T0 ⟨∂φ_L/∂τ_s⟩ (the static part of F_Γ = −T_L g; quasi-static, mean over one
/// period at the given windups, solved by fixed-point iteration). τ_s is downstream minus
/// upstream end, so a resisting load (T0 > 0) makes the output lag: at zero misalignment
/// τ_s = −T0/k_s, and for the input and output shafts exactly so.
/// `torsional_stiffness_N_m_rad` has one entry per shaft (N + 1); +infinity marks a shaft
/// without a twist coordinate (its τ stays 0). Returns q̄ in coupling coordinates with the
/// slopes taken from `static_slopes` (size 5N + 1, twists ignored; empty = zero).
Eigen::VectorXd StaticWindup(const NcvChain& chain,
                             const std::vector<double>& torsional_stiffness_N_m_rad,
                             double load_torque_N_m, const Eigen::VectorXd& static_slopes = {});

}  // namespace design::coupling
