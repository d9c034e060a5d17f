#pragma once
// Where the AMBs act on and observe a second-order structural model, and the global matrices of
// thesis Eq. 2.73–2.75 that follow: the AMB negative stiffness K_AMB, the current-to-force input
// matrix Q_AMB and the sensor observation matrix P_AMB (called P in Eq. 4.11), all in the
// caller's generalised coordinates q (physical FE DOFs or modal coordinates alike).
//
// Control axes, inputs and outputs are numbered AMB by AMB, two per AMB: axis 2k is AMB k's b2,
// axis 2k+1 its b3 (AmbOptions::control_axis_angle_rad). Sensors are assumed aligned with the
// control axes (the usual arrangement; the sensor *plane* may differ from the actuator plane).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "design/control/amb.h"

namespace design::control {

/// One AMB on the structure.
struct AmbPlacement {
  /// Bearing data (gap, bias, force constant, axis angle, ...).
  AmbOptions amb{};
  /// 2×n map from q to the rotor's lateral displacements (v, w) along model (y, z) at the
  /// actuator (coil) plane. By virtual work its transpose distributes actuator-plane forces
  /// (F_y, F_z) to generalised forces. With design::model: rows DofRow(node, kLateralY/Z).
  Eigen::MatrixXd actuator_rows{};
  /// 2×n map from q to (v, w) at the sensor plane, which sits AmbOptions::sensor_offset_m from the
  /// actuator plane (non-collocation). Equal to actuator_rows for a collocated bearing.
  Eigen::MatrixXd sensor_rows{};
  /// Linearised gains to use; unset means LinearizeAmb(amb) (Eq. 2.72, centred, bias only).
  /// Set it from LinearizeAmbAt for a bearing that carries a static load.
  std::optional<AmbLinearization> linearization{};

  /// The gains in effect (`linearization` or Eq. 2.72).
  AmbLinearization Gains() const;
  /// Checks the AMB data and that both row maps are 2×num_dofs and finite; names the bad field.
  bool IsValid(int num_dofs, std::string* error) const;
};

/// Number of control axes (2 per AMB).
inline int NumAxes(const std::vector<AmbPlacement>& ambs) {
  return 2 * static_cast<int>(ambs.size());
}

/// K_AMB = −Σ_k k_x,k T_kᵀ T_k (n×n), T_k the actuator rows: the AMBs' negative stiffness as it
/// enters M q̈ + C q̇ + (K + K_AMB) q = Q_AMB i (Eq. 2.73, 4.11). Independent of the axis angle
/// because both axes of a bearing share k_x.
Eigen::MatrixXd AmbNegativeStiffness(const std::vector<AmbPlacement>& ambs, int num_dofs);

/// Q_AMB (n × 2·n_AMB): column 2k+a is k_i,k T_kᵀ R_kᵀ e_a — generalised force per ampere of
/// control current on axis a of AMB k (Eq. 2.73–2.74).
Eigen::MatrixXd AmbInputMatrix(const std::vector<AmbPlacement>& ambs, int num_dofs);

/// P_AMB (2·n_AMB × n): row 2k+a is e_aᵀ R_k S_k, the sensor-plane displacement along control
/// axis a of AMB k (S_k the sensor rows).
Eigen::MatrixXd AmbSensorMatrix(const std::vector<AmbPlacement>& ambs, int num_dofs);

}  // namespace design::control
