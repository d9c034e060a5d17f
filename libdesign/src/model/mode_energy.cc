#include "design/model/mode_energy.h"

#include <complex>

#include "design/model/dof.h"

namespace design::model {

ModeEnergySplit SplitModeEnergy(const RotorModel& model, const Eigen::MatrixXd& mass,
                                const Eigen::VectorXcd& shape) {
  const Eigen::MatrixXd& T = model.constraint_map();
  const Eigen::VectorXcd Mv = mass * shape;
  double lateral = 0, torsional = 0, axial = 0;
  for (Eigen::Index r = 0; r < shape.size(); ++r) {
    Eigen::Index row = 0;
    T.col(r).cwiseAbs().maxCoeff(&row);  // a reduced DOF ties full DOFs of one kind
    const auto dof = static_cast<Dof>(row % kDofsPerNode);
    const double e = (std::conj(shape(r)) * Mv(r)).real();
    if (dof == Dof::kTorsion) {
      torsional += e;
    } else if (dof == Dof::kAxial) {
      axial += e;
    } else {
      lateral += e;
    }
  }
  const double total = lateral + torsional + axial;
  if (!(total > 0)) return {};
  return {lateral / total, torsional / total, axial / total};
}

ModeEnergySplit SplitModeEnergy(const RotorModel& model, const Eigen::VectorXcd& shape) {
  return SplitModeEnergy(model, model.mass(), shape);
}

ModeKind DominantKind(const ModeEnergySplit& split) {
  if (split.torsional > split.lateral && split.torsional >= split.axial)
    return ModeKind::kTorsional;
  if (split.axial > split.lateral && split.axial > split.torsional) return ModeKind::kAxial;
  return ModeKind::kLateral;
}

const char* ModeKindName(ModeKind kind) {
  switch (kind) {
    case ModeKind::kTorsional:
      return "torsion";
    case ModeKind::kAxial:
      return "axial";
    case ModeKind::kLateral:
      break;
  }
  return "lateral";
}

}  // namespace design::model
