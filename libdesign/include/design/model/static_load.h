#pragma once
// Static loads on a design::model::RotorModel: gravity (thesis Eq. 2.60) and steady point and
// distributed loads such as the tail-rotor thrust, the stabiliser forces and moments and the
// rotor downwash on the tail boom (Eq. 2.61, Fig. 2.7-2.8), as consistent generalised forces
// in the model's reduced DOFs.
//
// Consistent means "integrated against the element shape functions": a distributed load
// q(x) on an element gives f_e = int N(x)^T q(x) dx with N the interpolation of
// design/model/shaft_element.h (Hermite, or the static Timoshenko functions), so the virtual
// work of the discrete load equals that of the continuous one for every FE displacement field.
//
//   StaticLoadCase c;
//   c.gravity_direction = {0, -1, 0};              // gravity along -y, g = 9.80665 m/s^2
//   c.point_loads.push_back({{1, 5.3}, {0, 0, 800.0}, {0, 0, 0}});   // tail-rotor thrust
//   const Eigen::VectorXd f = StaticLoadVector(model, c);

#include <Eigen/Core>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "design/model/rotor_model.h"

namespace design::model {

/// A force and a moment at a node, in model axes (x along the shaft, right-handed).
struct PointLoad {
  Station at;                           ///< where
  Eigen::Vector3d force_N{0, 0, 0};     ///< (F_x, F_y, F_z) on (u, v, w) [N]
  Eigen::Vector3d moment_N_m{0, 0, 0};  ///< (M_x, M_y, M_z) on (phi, th_y, th_z) [N m]
};

/// A force per unit length over [start_m, end_m] of one segment, varying linearly from
/// `start_N_m` to `end_N_m` (constant when both are equal).
struct LineLoad {
  int segment{0};                      ///< which segment
  double start_m{0.0};                 ///< absolute x where the load begins [m]
  double end_m{0.0};                   ///< absolute x where it ends, > start_m [m]
  Eigen::Vector3d start_N_m{0, 0, 0};  ///< force per length at start_m, (x, y, z) [N/m]
  Eigen::Vector3d end_N_m{0, 0, 0};    ///< force per length at end_m [N/m]
};

/// One static load case. Loads scale linearly, so a case with unit magnitude is also the
/// sensitivity to that load's amplitude (used by the misalignment influence coefficients).
struct StaticLoadCase {
  std::string name;  ///< for messages and reports
  /// Direction of the gravitational acceleration in model axes (normalised here; the zero
  /// vector means no gravity) [-].
  Eigen::Vector3d gravity_direction{0, 0, 0};
  double gravity_m_s2{9.80665};        ///< magnitude g of the acceleration [m/s^2], >= 0
  std::vector<PointLoad> point_loads;  ///< concentrated loads
  std::vector<LineLoad> line_loads;    ///< distributed loads
  /// Checks the case on its own (positions are checked against a model by StaticLoadVector);
  /// names the bad field.
  bool IsValid(std::string* error) const;
};

/// The consistent generalised force of a load case in reduced DOFs (gravity from
/// RotorModel::unit_gravity_loads, point loads on the node's DOF rows, line loads integrated
/// exactly against the shape functions). Throws InputError naming a bad entry.
Eigen::VectorXd StaticLoadVector(const RotorModel& model, const StaticLoadCase& load_case);

/// Translational interpolation of element `element` at absolute position x_m (on the element):
/// the 3 x 12 matrix mapping the element's 12 nodal DOFs to (u, v, w)(x). Axial: linear;
/// lateral: the element's bending shape functions in each plane (design/model/shaft_element.h).
Eigen::Matrix<double, 3, 12> ElementTranslationShape(const RotorModel& model, int element,
                                                     double x_m);

/// Force per unit length as a function of the absolute position x [m] -> (f_x, f_y, f_z) [N/m].
using LineLoadFunction = std::function<Eigen::Vector3d(double x_m)>;
/// Complex amplitude version, for harmonic loads f(x, t) = Re(F(x) e^{i w t}) [N/m].
using ComplexLineLoadFunction = std::function<Eigen::Vector3cd(double x_m)>;

/// Consistent generalised force (reduced DOFs) of a distributed load over [start_m, end_m] of a
/// segment: sum over the elements of int N^T q dx, by `points_per_element`-point Gauss-Legendre
/// quadrature on each element's overlap with the interval (exact for polynomial loads of
/// degree <= 2 points - 4; 1 <= points <= 8).
Eigen::VectorXd LineLoadVector(const RotorModel& model, int segment, double start_m, double end_m,
                               const LineLoadFunction& load, int points_per_element = 6);

/// Complex-valued LineLoadVector.
Eigen::VectorXcd LineLoadVector(const RotorModel& model, int segment, double start_m, double end_m,
                                const ComplexLineLoadFunction& load, int points_per_element = 6);

}  // namespace design::model
