#pragma once
// A rigid rotor on two radial AMBs, coordinates q = (y, z, θ_y, θ_z) at the centre of mass, with
// the design::model sign conventions (θ_z = dv/dx, θ_y = −dw/dx): a point at axial position a
// moves v = y + a θ_z, w = z − a θ_y. Used by several control tests.

#include <Eigen/Core>
#include <vector>

#include "design/control/amb_placement.h"
#include "design/control/closed_loop.h"

namespace design::control::testing {

/// Rigid-rotor data (a short AMB-supported shaft section, SI units).
struct RigidRotor {
  double mass_kg{12.0};
  double transverse_inertia_kg_m2{0.6};
  double polar_inertia_kg_m2{0.05};
  double speed_rad_s{500.0};
  double actuator_x_m[2]{-0.30, 0.35};  ///< AMB coil planes relative to the centre of mass
  double sensor_offset_m[2]{0.0, 0.0};  ///< sensor plane minus coil plane, per AMB
  double axis_angle_rad{0.0};
};

/// 2×4 rows mapping q to (v, w) at axial position a.
inline Eigen::MatrixXd RowsAt(double a) {
  Eigen::MatrixXd t(2, 4);
  t << 1.0, 0.0, 0.0, a, 0.0, 1.0, -a, 0.0;
  return t;
}

/// M q̈ + Ω G q̇ = f: M = diag(m, m, I_t, I_t), gyroscopic coupling of θ_y and θ_z by I_p Ω.
inline SecondOrderPlant RigidRotorPlant(const RigidRotor& r) {
  SecondOrderPlant p;
  p.mass = Eigen::MatrixXd::Zero(4, 4);
  p.mass.diagonal() << r.mass_kg, r.mass_kg, r.transverse_inertia_kg_m2, r.transverse_inertia_kg_m2;
  p.damping = Eigen::MatrixXd::Zero(4, 4);
  p.damping(2, 3) = r.polar_inertia_kg_m2 * r.speed_rad_s;
  p.damping(3, 2) = -r.polar_inertia_kg_m2 * r.speed_rad_s;
  p.stiffness = Eigen::MatrixXd::Zero(4, 4);
  return p;
}

/// The two AMBs (Table 4.2 data, given axis angle) with actuator and sensor rows.
inline std::vector<AmbPlacement> RigidRotorAmbs(const RigidRotor& r) {
  std::vector<AmbPlacement> ambs(2);
  for (int k = 0; k < 2; ++k) {
    ambs[k].amb.control_axis_angle_rad = r.axis_angle_rad;
    ambs[k].amb.sensor_offset_m = r.sensor_offset_m[k];
    ambs[k].actuator_rows = RowsAt(r.actuator_x_m[k]);
    ambs[k].sensor_rows = RowsAt(r.actuator_x_m[k] + r.sensor_offset_m[k]);
  }
  return ambs;
}

}  // namespace design::control::testing
