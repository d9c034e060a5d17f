#include "design/control/amb_placement.h"

#include "design/core/error.h"

namespace design::control {
namespace {
void ThrowUnlessValid(const std::vector<AmbPlacement>& ambs, int num_dofs, const char* where) {
  DESIGN_THROW_UNLESS(num_dofs > 0, std::string(where) + ": num_dofs must be positive");
  for (std::size_t k = 0; k < ambs.size(); ++k) {
    std::string error;
    DESIGN_THROW_UNLESS(ambs[k].IsValid(num_dofs, &error),
                        std::string(where) + ": ambs[" + std::to_string(k) + "]." + error);
  }
}
}  // namespace

AmbLinearization AmbPlacement::Gains() const {
  return linearization ? *linearization : LinearizeAmb(amb);
}

bool AmbPlacement::IsValid(int num_dofs, std::string* error) const {
  std::string inner;
  if (!amb.IsValid(&inner)) {
    if (error != nullptr) *error = "amb." + inner;
    return false;
  }
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (actuator_rows.rows() != 2 || actuator_rows.cols() != num_dofs) {
    return fail("actuator_rows must be 2 x " + std::to_string(num_dofs));
  }
  if (!actuator_rows.allFinite()) return fail("actuator_rows must be finite");
  if (sensor_rows.rows() != 2 || sensor_rows.cols() != num_dofs) {
    return fail("sensor_rows must be 2 x " + std::to_string(num_dofs));
  }
  if (!sensor_rows.allFinite()) return fail("sensor_rows must be finite");
  if (linearization) {
    if (!std::isfinite(linearization->position_stiffness_N_m)) {
      return fail("linearization.position_stiffness_N_m must be finite");
    }
    if (!std::isfinite(linearization->current_gain_N_A)) {
      return fail("linearization.current_gain_N_A must be finite");
    }
  }
  return true;
}

Eigen::MatrixXd AmbNegativeStiffness(const std::vector<AmbPlacement>& ambs, int num_dofs) {
  ThrowUnlessValid(ambs, num_dofs, "AmbNegativeStiffness");
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(num_dofs, num_dofs);
  for (const AmbPlacement& p : ambs) {
    k.noalias() -=
        p.Gains().position_stiffness_N_m * (p.actuator_rows.transpose() * p.actuator_rows);
  }
  return k;
}

Eigen::MatrixXd AmbInputMatrix(const std::vector<AmbPlacement>& ambs, int num_dofs) {
  ThrowUnlessValid(ambs, num_dofs, "AmbInputMatrix");
  Eigen::MatrixXd q(num_dofs, NumAxes(ambs));
  for (std::size_t k = 0; k < ambs.size(); ++k) {
    const AmbPlacement& p = ambs[k];
    const Eigen::Matrix2d r = ControlAxisRotation(p.amb.control_axis_angle_rad);
    q.middleCols(2 * k, 2) =
        p.Gains().current_gain_N_A * p.actuator_rows.transpose() * r.transpose();
  }
  return q;
}

Eigen::MatrixXd AmbSensorMatrix(const std::vector<AmbPlacement>& ambs, int num_dofs) {
  ThrowUnlessValid(ambs, num_dofs, "AmbSensorMatrix");
  Eigen::MatrixXd s(NumAxes(ambs), num_dofs);
  for (std::size_t k = 0; k < ambs.size(); ++k) {
    const AmbPlacement& p = ambs[k];
    s.middleRows(2 * k, 2) = ControlAxisRotation(p.amb.control_axis_angle_rad) * p.sensor_rows;
  }
  return s;
}

}  // namespace design::control
