#pragma once
// Static equilibrium of a design::model::RotorModel under gravity and steady loads (thesis
// Eq. 2.60-2.63): K(Omega) q_bar = F, with K(Omega) = K + K_load + Omega K_rd the model's
// stiffness at a spin speed (the rotating-frame damping term turns a static load on a spinning
// shaft with internal damping into a deflection with a component across the load).
//
// A structure that is a mechanism (a driveline on AMBs without them, a shaft whose spin or
// axial motion is not restrained) has a singular stiffness. The solve detects that on the
// Jacobi-scaled matrix with a rank-revealing LU and either fails naming the mechanism (the
// DOF kinds it moves), or, by default, accepts mechanisms the load does no work on (free spin,
// free axial float under a lateral load) and returns the solution with no component along
// them. A load that drives a mechanism always fails: there is no static equilibrium.
//
//   const StaticResult r = StaticEquilibrium(model, load_case);
//   if (r.status != Status::kSuccess) throw ... r.message ...;
//   const double sag = model.DofRow(station, model::Dof::kLateralY).dot(r.displacement);

#include <Eigen/Core>
#include <string>

#include "design/analysis/modes.h"
#include "design/model/static_load.h"

namespace design::analysis {

/// What to do with a singular stiffness.
enum class MechanismPolicy {
  kFail,         ///< any mechanism fails the solve
  kFixUnloaded,  ///< mechanisms the load does no work on are held at zero; loaded ones fail
};

/// Options of SolveStatic / StaticEquilibrium.
struct StaticOptions {
  double speed_rad_s{0.0};                                    ///< spin speed of K(Omega) [rad/s]
  MechanismPolicy mechanisms{MechanismPolicy::kFixUnloaded};  ///< see MechanismPolicy
  /// A pivot of the Jacobi-scaled stiffness below this fraction of the largest counts as zero.
  /// A well-posed bending model of n elements per span has pivots down to about n^-4, so the
  /// default admits about 1000 elements per span [-].
  double singular_tolerance{1e-12};
  /// A mechanism z counts as unloaded if |z^T f| <= load_tolerance |z| |f| (scaled) [-].
  double load_tolerance{1e-9};
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// A static solution q_bar (Eq. 2.63).
struct StaticResult {
  Status status{Status::kFailure};
  std::string message;           ///< failure reason, or a summary (mechanisms held at zero)
  Eigen::VectorXd displacement;  ///< q_bar in reduced DOFs [m, rad]
  int num_mechanisms{0};         ///< dimension of the stiffness null space found [-]
  /// The DOF kinds the mechanisms move, e.g. "torsion" or "lateral_y, rotation_z" (empty if
  /// none).
  std::string mechanism_dofs;
  double relative_residual{0.0};  ///< |K q - f| / |f| (scaled) [-]
};

/// Solves K(Omega) q = load (reduced DOFs) with the mechanism handling described above.
StaticResult SolveStatic(const model::RotorModel& model, const Eigen::VectorXd& load,
                         const StaticOptions& options = {});

/// Static equilibrium under a load case: SolveStatic(model, StaticLoadVector(model, c)).
/// Throws InputError for a bad load case; a singular or loaded mechanism is a failed status.
StaticResult StaticEquilibrium(const model::RotorModel& model, const model::StaticLoadCase& c,
                               const StaticOptions& options = {});

/// "axial", "lateral_y", "lateral_z", "torsion", "rotation_y", "rotation_z".
const char* DofName(model::Dof dof);

}  // namespace design::analysis
