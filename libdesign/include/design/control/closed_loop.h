#pragma once
// The AMB-controlled closed loop as a first-order descriptor system (thesis Eq. 4.9–4.12):
//
//   E ẋ = A x + B_d d + B_u u,   x = [q; q̇; x_c],
//   y = C_y x (sensor displacements),  c = C_c x (controller commands),
//   i = C_i x + D_iu u (coil control currents),  z = C_z x (performance outputs),
//
//   E = [I 0 0; 0 M 0; 0 0 I],
//   A = [0 I 0; −(K + K_AMB) + Q·(feedback) ... ] (see AssembleClosedLoop),
//
// where x_c stacks every axis's controller and amplifier states (axis by axis: controller, then
// amplifier). The plant enters E and A *linearly*: a periodic plant M(t) = M_0 + Σ (M_sn sin nωt +
// M_cn cos nωt) (and C, K alike; the NCV terms of Eq. 4.2) gives E(t), A(t) with the same Fourier
// coefficients, the constant part from AssembleClosedLoop(M_0, C_0, K_0, ...) and each harmonic
// from AssemblePlantHarmonic(M_sn, C_sn, K_sn) — the controller, the AMB negative stiffness and
// the identity blocks belong to the constant part only (Eq. 4.10–4.11).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "design/control/amb_placement.h"
#include "design/control/axis_controller.h"

namespace design::control {

/// A second-order structural model M q̈ + C q̇ + K q = f with n generalised coordinates, at one
/// operating point (speed-dependent gyroscopic and rotating-frame terms already in C and K), or
/// one Fourier coefficient of its periodic part. An empty (0×0) matrix stands for zero, so a
/// harmonic with only a stiffness term needs only `stiffness`.
struct SecondOrderPlant {
  Eigen::MatrixXd mass{};       ///< M (n×n) [kg, kg·m², or modal]
  Eigen::MatrixXd damping{};    ///< C (n×n), including Ω·G and rotating-frame damping
  Eigen::MatrixXd stiffness{};  ///< K (n×n), structure only: the assembly adds K_AMB

  /// n, the size of the first non-empty matrix (0 if all are empty).
  int num_dofs() const;
  /// Checks that every non-empty matrix is n×n and finite and that one is non-empty; names the
  /// bad field.
  bool IsValid(std::string* error) const;
};

/// The AMB set and its feedback chains: axes[2k + a] is axis a (b2, b3) of ambs[k].
struct AmbFeedback {
  std::vector<AmbPlacement> ambs{};    ///< the bearings
  std::vector<AxisController> axes{};  ///< one chain per control axis, 2 per bearing

  /// Checks the bearings against `num_dofs`, that there are 2 chains per bearing, that each chain
  /// is a valid SisoBlock pair and that every amplifier is proper; names the bad entry.
  bool IsValid(int num_dofs, std::string* error) const;
};

/// The same AxisControllerOptions on every axis of `ambs` (the thesis's decentralised PID,
/// K_p = k_p I, K_d = k_d I, K_I = k_I I).
AmbFeedback UniformFeedback(const std::vector<AmbPlacement>& ambs,
                            const AxisControllerOptions& options);

/// Disturbance inputs and performance outputs of the closed loop (both may be empty).
struct ClosedLoopPorts {
  /// n × n_d generalised forces per unit disturbance (the F columns of Eq. 4.12, or unit columns
  /// at chosen DOFs, see ForceAtDofs).
  Eigen::MatrixXd disturbance_forces{};
  /// n_z × n map from q to the performance outputs z (e.g. DofRow rows at chosen stations).
  Eigen::MatrixXd performance_rows{};
};

/// n × dofs.size() matrix of unit generalised forces at the given DOF indices.
Eigen::MatrixXd ForceAtDofs(int num_dofs, const std::vector<int>& dofs);

/// Where each block of the closed-loop state lives.
struct ClosedLoopLayout {
  int num_dofs{};                              ///< n: q at [0, n), q̇ at [n, 2n)
  int num_axes{};                              ///< n_a = 2·n_AMB
  int num_controller_states{};                 ///< all controller + amplifier states
  std::vector<int> controller_state_offset{};  ///< per axis, first controller state in x
  std::vector<int> controller_state_count{};   ///< per axis, number of controller states
  std::vector<int> amplifier_state_offset{};   ///< per axis, first amplifier state in x
  std::vector<int> amplifier_state_count{};    ///< per axis, number of amplifier states

  /// n_x = 2n + number of controller states.
  int num_states() const { return 2 * num_dofs + num_controller_states; }
};

/// A pair (E, A) of the descriptor form: the closed loop's, or one Fourier coefficient of it.
struct DescriptorPair {
  Eigen::MatrixXd E{};  ///< descriptor (mass-like) matrix, n_x × n_x
  Eigen::MatrixXd A{};  ///< state matrix, n_x × n_x
};

/// The assembled closed loop (Eq. 4.9–4.12 with filters, amplifiers and non-collocation).
struct ClosedLoop {
  ClosedLoopLayout layout{};  ///< state ordering
  Eigen::MatrixXd E{};        ///< n_x × n_x, diag(I, M, I)
  Eigen::MatrixXd A{};        ///< n_x × n_x
  Eigen::MatrixXd B_d{};      ///< n_x × n_d, disturbance forces (rows of q̇ only)
  /// n_x × n_a, external current commands u [A] added to each axis's controller output before
  /// the amplifier (the MHAVC input of Eq. 4.6, or a sensitivity test signal).
  Eigen::MatrixXd B_u{};
  Eigen::MatrixXd C_y{};    ///< n_a × n_x, sensor displacements along the control axes [m]
  Eigen::MatrixXd C_c{};    ///< n_a × n_x, controller outputs c (without u) [A]
  Eigen::MatrixXd C_i{};    ///< n_a × n_x, coil control currents i (add D_iu u) [A]
  Eigen::MatrixXd D_iu{};   ///< n_a × n_a, diagonal: amplifier feedthrough from u to i
  Eigen::MatrixXd C_z{};    ///< n_z × n_x, performance outputs
  Eigen::MatrixXd K_amb{};  ///< n × n, the AMB negative stiffness included in A (Eq. 2.73)
  Eigen::MatrixXd Q_amb{};  ///< n × n_a, current-to-force input matrix (Eq. 2.73)
  Eigen::MatrixXd P_amb{};  ///< n_a × n, sensor observation matrix (Eq. 4.11)

  /// (E, A) as a pair, e.g. as the constant Fourier coefficient of a periodic closed loop.
  DescriptorPair Pair() const { return {E, A}; }
};

/// Assembles the closed loop of `plant` under `feedback` (thesis Eq. 4.9–4.12 generalised). Per
/// axis j with sensor row p_j (row j of P_AMB), controller (A_c, B_c, C_c, D_c, E_c) and amplifier
/// (A_a, B_a, C_a, D_a):
///   c_j = C_c x_c + D_c p_j q + E_c p_j q̇,   ẋ_c = A_c x_c + B_c p_j q,
///   ẋ_a = A_a x_a + B_a (c_j + u_j),         i_j = C_a x_a + D_a (c_j + u_j),
///   M q̈ + C q̇ + (K + K_AMB) q = Q_AMB i + F d.
/// With pure PID chains and ideal amplifiers this is exactly Eq. 4.11's A_n. Throws
/// design::InputError on inconsistent sizes or invalid AMB data.
ClosedLoop AssembleClosedLoop(const SecondOrderPlant& plant, const AmbFeedback& feedback,
                              const ClosedLoopPorts& ports = {});

/// One Fourier coefficient (ΔM, ΔC, ΔK) of a periodic plant mapped to the matching coefficient
/// (ΔE, ΔA) of the closed loop laid out as `layout`: ΔE = diag(0, ΔM, 0), ΔA has −ΔK, −ΔC in the
/// q̇ rows and zeros elsewhere (Eq. 4.11's E_s2, A_s2, ...). Linear in (ΔM, ΔC, ΔK), so
/// AssembleClosedLoop(P_0 + ΔP) = AssembleClosedLoop(P_0) + AssemblePlantHarmonic(ΔP).
DescriptorPair AssemblePlantHarmonic(const SecondOrderPlant& harmonic,
                                     const ClosedLoopLayout& layout);

}  // namespace design::control
