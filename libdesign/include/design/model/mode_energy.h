#pragma once
// Which kind of motion a mode is: the fractions of its kinetic energy q^H M q carried by the
// lateral (v, w, th_y, th_z), torsional (phi) and axial (u) DOFs of a design::model::RotorModel.
// Shaft elements do not couple the three kinds, so the modes of an undamped, non-rotating
// model are each of one kind; a mode of a coupled system (misalignment, gyroscopics) is
// classified by its dominant fraction.
//
//   const ModeEnergySplit e = SplitModeEnergy(model, shape);
//   if (DominantKind(e) == ModeKind::kAxial) ...   // e.g. a rod mode the AMBs do not see

#include <Eigen/Core>

#include "design/model/rotor_model.h"

namespace design::model {

/// Fractions of q^H M q by DOF kind; they sum to 1 (all 0 for a zero shape).
struct ModeEnergySplit {
  double lateral{};    ///< v, w, th_y, th_z [-]
  double torsional{};  ///< phi [-]
  double axial{};      ///< u [-]
};

/// See ModeEnergySplit. `shape` is in the reduced DOFs of `model` (a reduced DOF stands for
/// full DOFs of one kind).
ModeEnergySplit SplitModeEnergy(const RotorModel& model, const Eigen::VectorXcd& shape);
/// The same with a reduced-DOF mass matrix `mass` of the same model (e.g. with extra disks)
/// in place of the model's own.
ModeEnergySplit SplitModeEnergy(const RotorModel& model, const Eigen::MatrixXd& mass,
                                const Eigen::VectorXcd& shape);

/// The kind of motion that carries the largest fraction (lateral on ties).
enum class ModeKind { kLateral, kTorsional, kAxial };
ModeKind DominantKind(const ModeEnergySplit& split);
/// "lateral", "torsion" or "axial".
const char* ModeKindName(ModeKind kind);

}  // namespace design::model
