#pragma once
// A driveline on AMBs with NCV (U-joint) couplings as a linear periodic closed loop (thesis
// Ch. 4, Configuration I: Eq. 4.1–4.2 and 4.9–4.12).
//
//   FE model (design::model) ──modal reduction (N modes)──▶ M_r, C_r, G_r, K_r, K_rd,r, K_T,r
//   NCV chain (design::coupling) at (Ω, T_L, θ) ──AD, Fourier──▶ M_Δ(t), C_Δ(t), K_Δ(t), K_Γ(t)
//                                      mapped to modal coordinates by S Φ (q_c = S q, q = Φ η)
//   AMBs + decentralised feedback (design::control) ──▶ E(t) ẋ = A(t) x, period π/Ω
//   Floquet (design::floquet) ──▶ multipliers, max Re λ, verdict (Eq. 4.27–4.28)
//
// Model choices, each stated where it is made:
//  - The input (drive) shaft and the output shaft are rigid; the FE model holds the intermediate
//    shafts. The load inertia J_L acts only through the exact coupling kinematics (its mean
//    M_Δ,0 = J_L g₀ g₀ᵀ puts J_L on the load end's torsion), so it is *not* in the FE mass.
//  - Modal basis (Eq. 2.65–2.67): the undamped, non-gyroscopic modes of the FE model with every
//    AMB replaced by a reference spring (default: the nominal PID bearing stiffness
//    k_i k_p − k_x, so the basis spans the closed loop's low modes) and with J_L lumped at the
//    load end (so the basis contains the driveline's torsion mode on its load inertia rather than
//    the fixed–free tube modes). The retained modes are a Ritz basis; the reduced matrices are
//    projections of the real model (without the reference springs and without J_L), so
//    Φᵀ M Φ ≠ I in torsion.
//  - The load torque is transmitted by both shafts: K_T = T_L × the Zorzi–Nelson axial-torque
//    stiffness (Eq. A.7), and it twists the shafts statically (Eq. 2.14, design::coupling::
//    StaticWindup with k_s = G J / L of each intermediate segment); the periodic terms are
//    linearised about that windup.
//  - Zero speed with torque: the frozen-angle worst case (floquet::AnalyzeFrozenPhase).

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "design/analysis/modal_reduction.h"
#include "design/control/axis_controller.h"
#include "design/control/closed_loop.h"
#include "design/coupling/ncv_periodic_terms.h"
#include "design/floquet/floquet.h"
#include "design/model/mode_energy.h"
#include "design/model/rotor_model.h"
#include "design/robust/amb_sites.h"

namespace design::robust {

/// Where one NCV joint sits on the FE model and how it is set.
struct NcvJointSite {
  std::string name;  ///< "A", "B", "C"
  /// The end of the shaft upstream of the joint; unset: the rigid input (drive) shaft, whose
  /// slopes are zero.
  std::optional<model::Station> input_end{};
  /// The end of the shaft downstream of the joint; unset: the rigid output shaft.
  std::optional<model::Station> output_end{};
  double phase_rad{0.0};  ///< ψ of the joint (docs/ncv-conventions.md)
  /// Influence coefficients of Eq. 2.9 / Table 4.3: the joint's misalignment is
  /// (c_v θ_v, c_w θ_w) for overall driveline misalignments θ_v, θ_w [-].
  double influence_v{0.0};
  double influence_w{0.0};  ///< see influence_v
};

/// Everything that defines the driveline (the controller is supplied per evaluation).
struct NcvAmbDrivelineSpec {
  model::RotorSpec rotor{};            ///< shafts, couplings, constraints; no AMBs, no load inertia
  model::BuildOptions build{};         ///< beam theory (the thesis: Rayleigh)
  std::vector<AmbSite> ambs{};         ///< the AMBs (AddAmbsToSpec is applied by the builder)
  std::vector<NcvJointSite> joints{};  ///< in order from the input; ≥ 1
  double load_inertia_kg_m2{12.5};     ///< J_L (Table 4.1) [kg·m²], ≥ 0
  /// n of T_L(Ω_L) = T_0 (Ω_L/Ω_0)ⁿ, giving T' = n T_0/Ω_0 (0: constant torque, as the thesis;
  /// 2: an ideal rotor's quadratic drag) [-], ≥ 0.
  double load_torque_speed_exponent{0.0};
  int num_modes{20};  ///< retained modes N (Ch. 4.2: 20), ≥ 1
  /// Keep a whole repeated-frequency group where N would split it (N + 1 modes then; see
  /// analysis::ModalReductionOptions::complete_repeated_groups) instead of refusing the model.
  bool complete_repeated_groups{false};
  /// Modal damping ratio ζ_φ added to every torsion-dominated basis mode (more than half of its
  /// kinetic energy in torsion DOFs) as 2 ζ_φ ω_i on the mass-normalised mode [-], ≥ 0. The
  /// stiffness-proportional material damping ξK matched at bending frequencies leaves the
  /// low torsion mode on the load inertia almost undamped (ζ ≈ ξ ω / 2 ≈ 1e-4 at 4 Hz), while
  /// the thesis's Ch. 3 model gives it ζ_φ = 0.002 of its own; this is that term.
  double torsion_damping_ratio{0.0};
  /// Reference spring of the basis at each AMB, y and z [N/m], > 0; 0 selects the nominal PID
  /// bearing stiffness k_i k_p − k_x of the first AMB with `basis_kp_A_m`.
  double reference_stiffness_N_m{0.0};
  double basis_kp_A_m{15000.0};  ///< k_p used for the default reference stiffness [A/m]
  /// Add one static correction mode per AMB axis to the basis (ModalReductionOptions).
  bool static_correction{false};
  /// Temperature sensitivities of the shafts' elastic stiffness in bending and torsion and of
  /// their structural damping, per kelvin of deviation from the reference [1/K] (Eq. 5.3 linear
  /// law; 0 for the aluminium driveline of Ch. 4). Applied to the reduced stiffness split into its
  /// bending and torsion parts by DOF type.
  double bending_stiffness_per_K{0.0};
  double torsion_stiffness_per_K{0.0};  ///< see bending_stiffness_per_K
  double damping_per_K{0.0};            ///< see bending_stiffness_per_K

  /// Checks the joints, AMBs, counts and signs; names the bad field.
  bool IsValid(std::string* error) const;
};

/// One operating condition (the uncertain parameters of Eq. 4.26 plus temperature).
struct DrivelineOperatingPoint {
  double speed_rad_s{0.0};              ///< Ω_0 ≥ 0
  double load_torque_N_m{0.0};          ///< T_L (resistive when > 0)
  double misalignment_v_rad{0.0};       ///< overall θ_v (vertical plane, Eq. 4.3)
  double misalignment_w_rad{0.0};       ///< overall θ_w (horizontal plane)
  double temperature_deviation_K{0.0};  ///< ΔT from the material reference temperature
};

/// The speed-independent kinematic part of an operating point: chain, windup, series f, g, H.
struct NcvDrivelineKinematics {
  double load_torque_N_m{0.0};
  double misalignment_v_rad{0.0};
  double misalignment_w_rad{0.0};
  coupling::NcvChain chain{};
  Eigen::VectorXd equilibrium{};  ///< q̄ in coupling coordinates (static windup)
  coupling::NcvKinematicSeries series{};
};

/// The periodic second-order plant at one operating point in modal coordinates, Fourier series
/// in 2θ (period π/Ω).
struct DrivelinePeriodicPlant {
  DrivelineOperatingPoint point{};
  coupling::PeriodicMatrix mass, damping, stiffness;
  /// F_Δ + F_Γ in modal coordinates (N × 1): the excitation that misalignment and torque create
  /// (mean and 2kΩ harmonics). Stability does not see it; the forced response does.
  coupling::PeriodicMatrix forcing;
};

/// The reduced driveline model (immutable).
class NcvAmbDriveline {
 public:
  /// Builds the FE model (with AMB nodes and rotors), the modal basis and the maps. Throws
  /// InputError naming the bad field.
  explicit NcvAmbDriveline(const NcvAmbDrivelineSpec& spec);

  const NcvAmbDrivelineSpec& spec() const { return spec_; }
  const model::RotorModel& fe_model() const { return *fe_; }
  int num_modes() const { return static_cast<int>(basis_.cols()); }
  /// Φ (FE DOFs × N).
  const Eigen::MatrixXd& basis() const { return basis_; }
  /// Natural frequencies of the basis problem [rad/s] and the first truncated one.
  const Eigen::VectorXd& basis_frequencies_rad_s() const { return basis_frequencies_; }
  double first_truncated_frequency_rad_s() const { return first_truncated_; }
  /// S Φ: coupling coordinates per modal coordinate ((5 N_j + 1) × N).
  const Eigen::MatrixXd& coupling_from_modal() const { return coupling_from_modal_; }
  /// AMB placements in modal coordinates.
  const std::vector<control::AmbPlacement>& ambs() const { return ambs_; }
  /// Reduced structural matrices (modal coordinates).
  const Eigen::MatrixXd& mass() const { return m_; }
  const Eigen::MatrixXd& damping() const { return c_; }  ///< structural ξK + torsion ζ_φ
  /// Which basis modes are torsion-dominated (see torsion_damping_ratio).
  const std::vector<bool>& torsion_modes() const { return torsion_modes_; }
  /// The kind of each basis mode (design/model/mode_energy.h): torsion as torsion_modes(),
  /// otherwise axial where the axial DOFs carry the largest share of q^T M q (the rod modes
  /// of the tube and the AMB rotors, which the radial AMBs do not see), else lateral.
  const std::vector<model::ModeKind>& basis_mode_kinds() const { return basis_kinds_; }
  const Eigen::MatrixXd& gyroscopic() const { return g_; }              ///< per unit speed
  const Eigen::MatrixXd& stiffness() const { return k_; }               ///< elastic K
  const Eigen::MatrixXd& rotating_damping() const { return krd_; }      ///< per unit speed
  const Eigen::MatrixXd& unit_torque_stiffness() const { return kt_; }  ///< per N·m
  /// G J / L of each shaft of the chain (inf for the rigid input and output shafts) [N·m/rad].
  const std::vector<double>& shaft_torsional_stiffness() const { return k_shaft_; }

  /// The chain, static windup and kinematic series at (T_L, θ_v, θ_w) (the costly part,
  /// independent of speed and controller).
  NcvDrivelineKinematics Kinematics(const DrivelineOperatingPoint& point) const;
  /// The periodic plant at `point` from kinematics computed for the same (T_L, θ_v, θ_w).
  DrivelinePeriodicPlant Plant(const DrivelineOperatingPoint& point,
                               const NcvDrivelineKinematics& kinematics) const;
  /// The nominal plant (zero torque and misalignment) at a speed, as constant matrices with J_L
  /// on the load end (the mean NCV inertia).
  control::SecondOrderPlant NominalPlant(double speed_rad_s) const;

 private:
  NcvAmbDrivelineSpec spec_;
  std::shared_ptr<const model::RotorModel> fe_;
  Eigen::MatrixXd basis_, coupling_from_modal_;
  Eigen::VectorXd basis_frequencies_;
  double first_truncated_{0.0};
  std::vector<control::AmbPlacement> ambs_;
  Eigen::MatrixXd m_, c_, g_, k_, k_bend_, k_tors_, krd_, kt_;
  std::vector<double> k_shaft_;
  std::vector<bool> torsion_modes_;
  std::vector<model::ModeKind> basis_kinds_;
};

// The Configuration I driveline of thesis Ch. 4 is the shipped file
// studies/drivelines/ah64_config1_ncv.toml, compiled in: design/study/configuration_one.h.

/// The periodic closed loop of `plant` under `feedback` as a Floquet system (period π/Ω; at
/// Ω = 0 the period is π s and only fixes the meaning of the harmonics). Coefficients below
/// `harmonic_tolerance` × the nominal scale of their matrix are dropped.
floquet::PeriodicSystem ClosedLoopSystem(const DrivelinePeriodicPlant& plant,
                                         const control::AmbFeedback& feedback,
                                         double harmonic_tolerance = 1e-10);

/// Stability of one operating point under one controller.
struct PointStability {
  DrivelineOperatingPoint point{};
  floquet::Verdict verdict{floquet::Verdict::kMarginal};
  /// max Re λ over the Floquet exponents (or, at Ω = 0, the frozen-angle worst case) [1/s].
  double max_real_exponent_per_s{0.0};
  double spectral_radius{0.0};  ///< ρ(Φ(T)); exp(max Re λ · π) at Ω = 0
  bool periodic{false};         ///< false: constant system (exact eigenvalues) or frozen
  int steps{0};                 ///< Floquet steps of the finest level (0 if not integrated)
  bool converged{true};         ///< the Floquet computation met its tolerance
  /// It stopped refining once the verdict was settled (FloquetStatus::kVerdictDecided), before
  /// the multiplier tolerance was met.
  bool decided_early{false};
  /// Estimated error of max_real_exponent_per_s: the multiplier error estimate over ρ T
  /// (0 for constant and frozen systems, whose eigenvalues are exact) [1/s].
  double exponent_error_per_s{0.0};
};

/// Per-thread state for EvaluatePointStability (Floquet workspace reused across calls).
struct StabilityWorkspace {
  std::unique_ptr<floquet::FloquetWorkspace> floquet{};
};

/// Floquet stability of `plant` under `feedback`.
PointStability EvaluatePointStability(const DrivelinePeriodicPlant& plant,
                                      const control::AmbFeedback& feedback,
                                      const floquet::FloquetOptions& options,
                                      StabilityWorkspace* workspace);

}  // namespace design::robust
