#include "design/control/closed_loop.h"

#include "design/core/error.h"
#include "design/core/validation.h"

namespace design::control {
namespace {

// Adds `m` (an n×n matrix or empty = zero) scaled by `scale` into `target`.
void AddIfPresent(const Eigen::MatrixXd& m, double scale, Eigen::Ref<Eigen::MatrixXd> target) {
  if (m.size() > 0) target += scale * m;
}

void ThrowUnlessValid(const SecondOrderPlant& plant, const char* where) {
  std::string error;
  DESIGN_THROW_UNLESS(plant.IsValid(&error), std::string(where) + ": plant: " + error);
}
}  // namespace

int SecondOrderPlant::num_dofs() const {
  for (const Eigen::MatrixXd* m : {&mass, &damping, &stiffness}) {
    if (m->size() > 0) return static_cast<int>(m->rows());
  }
  return 0;
}

bool SecondOrderPlant::IsValid(std::string* error) const {
  const int n = num_dofs();
  if (n == 0) return Fail(error, "mass, damping and stiffness are all empty");
  const std::pair<const char*, const Eigen::MatrixXd*> fields[] = {
      {"mass", &mass}, {"damping", &damping}, {"stiffness", &stiffness}};
  for (const auto& [name, m] : fields) {
    if (m->size() == 0) continue;
    if (m->rows() != n || m->cols() != n) {
      return Fail(error,
                  std::string(name) + " must be " + std::to_string(n) + " x " + std::to_string(n));
    }
    if (!m->allFinite()) return Fail(error, std::string(name) + " must be finite");
  }
  return true;
}

bool AmbFeedback::IsValid(int num_dofs, std::string* error) const {
  for (std::size_t k = 0; k < ambs.size(); ++k) {
    std::string inner;
    if (!ambs[k].IsValid(num_dofs, &inner)) {
      return Fail(error, "ambs[" + std::to_string(k) + "]." + inner);
    }
  }
  if (axes.size() != 2 * ambs.size()) {
    return Fail(error, "axes must hold 2 chains per AMB (" + std::to_string(2 * ambs.size()) +
                           "), has " + std::to_string(axes.size()));
  }
  for (std::size_t j = 0; j < axes.size(); ++j) {
    std::string inner;
    const std::string name = "axes[" + std::to_string(j) + "]";
    if (!axes[j].controller.IsValid(&inner)) return Fail(error, name + ".controller." + inner);
    if (!axes[j].amplifier.IsValid(&inner)) return Fail(error, name + ".amplifier." + inner);
    if (!axes[j].amplifier.IsProper()) {
      return Fail(error, name + ".amplifier must be proper (E = 0)");
    }
  }
  return true;
}

AmbFeedback UniformFeedback(const std::vector<AmbPlacement>& ambs,
                            const AxisControllerOptions& options) {
  AmbFeedback feedback;
  feedback.ambs = ambs;
  const AxisController axis = MakeAxisController(options);
  feedback.axes.assign(2 * ambs.size(), axis);
  return feedback;
}

Eigen::MatrixXd ForceAtDofs(int num_dofs, const std::vector<int>& dofs) {
  DESIGN_THROW_UNLESS(num_dofs > 0, "ForceAtDofs: num_dofs must be positive");
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(num_dofs, static_cast<Eigen::Index>(dofs.size()));
  for (std::size_t c = 0; c < dofs.size(); ++c) {
    DESIGN_THROW_UNLESS(dofs[c] >= 0 && dofs[c] < num_dofs,
                        "ForceAtDofs: dof index " + std::to_string(dofs[c]) + " out of range");
    f(dofs[c], static_cast<Eigen::Index>(c)) = 1.0;
  }
  return f;
}

ClosedLoop AssembleClosedLoop(const SecondOrderPlant& plant, const AmbFeedback& feedback,
                              const ClosedLoopPorts& ports) {
  ThrowUnlessValid(plant, "AssembleClosedLoop");
  DESIGN_THROW_UNLESS(plant.mass.size() > 0, "AssembleClosedLoop: plant.mass must be given");
  const int n = plant.num_dofs();
  {
    std::string error;
    DESIGN_THROW_UNLESS(feedback.IsValid(n, &error), "AssembleClosedLoop: feedback." + error);
  }
  const Eigen::MatrixXd& fd = ports.disturbance_forces;
  const Eigen::MatrixXd& zr = ports.performance_rows;
  DESIGN_THROW_UNLESS(fd.size() == 0 || (fd.rows() == n && fd.allFinite()),
                      "AssembleClosedLoop: ports.disturbance_forces must have n rows");
  DESIGN_THROW_UNLESS(zr.size() == 0 || (zr.cols() == n && zr.allFinite()),
                      "AssembleClosedLoop: ports.performance_rows must have n columns");

  ClosedLoop loop;
  ClosedLoopLayout& lay = loop.layout;
  const int na = NumAxes(feedback.ambs);
  lay.num_dofs = n;
  lay.num_axes = na;
  int offset = 2 * n;
  for (int j = 0; j < na; ++j) {
    const AxisController& axis = feedback.axes[j];
    lay.controller_state_offset.push_back(offset);
    lay.controller_state_count.push_back(axis.controller.num_states());
    offset += axis.controller.num_states();
    lay.amplifier_state_offset.push_back(offset);
    lay.amplifier_state_count.push_back(axis.amplifier.num_states());
    offset += axis.amplifier.num_states();
  }
  lay.num_controller_states = offset - 2 * n;
  const int nx = lay.num_states();

  loop.K_amb = AmbNegativeStiffness(feedback.ambs, n);
  loop.Q_amb = AmbInputMatrix(feedback.ambs, n);
  loop.P_amb = AmbSensorMatrix(feedback.ambs, n);

  // The plant part, linear in (M, C, K): the harmonic map applied to the constant coefficient.
  const DescriptorPair mech = AssemblePlantHarmonic(plant, lay);
  loop.E = mech.E;
  loop.A = mech.A;
  loop.E.topLeftCorner(n, n).setIdentity();
  loop.E.bottomRightCorner(lay.num_controller_states, lay.num_controller_states).setIdentity();
  loop.A.block(0, n, n, n).setIdentity();  // d/dt q = q̇
  loop.A.block(n, 0, n, n) -= loop.K_amb;  // −(K + K_AMB) q

  loop.B_u = Eigen::MatrixXd::Zero(nx, na);
  loop.C_y = Eigen::MatrixXd::Zero(na, nx);
  loop.C_c = Eigen::MatrixXd::Zero(na, nx);
  loop.C_i = Eigen::MatrixXd::Zero(na, nx);
  loop.D_iu = Eigen::MatrixXd::Zero(na, na);

  for (int j = 0; j < na; ++j) {
    const SisoBlock& ctl = feedback.axes[j].controller;
    const SisoBlock& amp = feedback.axes[j].amplifier;
    const Eigen::RowVectorXd p = loop.P_amb.row(j);
    const Eigen::VectorXd qj = loop.Q_amb.col(j);
    const int oc = lay.controller_state_offset[j];
    const int nc = lay.controller_state_count[j];
    const int oa = lay.amplifier_state_offset[j];
    const int nam = lay.amplifier_state_count[j];

    // Controller output c_j as a row on x.
    Eigen::RowVectorXd c_row = Eigen::RowVectorXd::Zero(nx);
    c_row.segment(0, n) = ctl.D * p;
    c_row.segment(n, n) = ctl.E * p;
    if (nc > 0) c_row.segment(oc, nc) = ctl.C;
    loop.C_y.block(j, 0, 1, n) = p;
    loop.C_c.row(j) = c_row;

    // Controller states: ẋ_c = A_c x_c + B_c p q.
    if (nc > 0) {
      loop.A.block(oc, 0, nc, n) += ctl.B * p;
      loop.A.block(oc, oc, nc, nc) += ctl.A;
    }
    // Amplifier states: ẋ_a = A_a x_a + B_a (c + u).
    if (nam > 0) {
      loop.A.middleRows(oa, nam) += amp.B * c_row;
      loop.A.block(oa, oa, nam, nam) += amp.A;
      loop.B_u.block(oa, j, nam, 1) = amp.B;
    }
    // Coil current i = C_a x_a + D_a (c + u); force Q_j i in the q̇ rows.
    Eigen::RowVectorXd i_row = amp.D * c_row;
    if (nam > 0) i_row.segment(oa, nam) += amp.C;
    loop.C_i.row(j) = i_row;
    loop.D_iu(j, j) = amp.D;
    loop.A.middleRows(n, n) += qj * i_row;
    loop.B_u.block(n, j, n, 1) += qj * amp.D;
  }

  const int nd = static_cast<int>(fd.cols());
  loop.B_d = Eigen::MatrixXd::Zero(nx, nd);
  if (nd > 0) loop.B_d.middleRows(n, n) = fd;
  const int nz = static_cast<int>(zr.rows());
  loop.C_z = Eigen::MatrixXd::Zero(nz, nx);
  if (nz > 0) loop.C_z.leftCols(n) = zr;
  return loop;
}

DescriptorPair AssemblePlantHarmonic(const SecondOrderPlant& harmonic,
                                     const ClosedLoopLayout& layout) {
  ThrowUnlessValid(harmonic, "AssemblePlantHarmonic");
  const int n = layout.num_dofs;
  DESIGN_THROW_UNLESS(harmonic.num_dofs() == n,
                      "AssemblePlantHarmonic: the harmonic's size must equal layout.num_dofs");
  const int nx = layout.num_states();
  DescriptorPair out;
  out.E = Eigen::MatrixXd::Zero(nx, nx);
  out.A = Eigen::MatrixXd::Zero(nx, nx);
  AddIfPresent(harmonic.mass, 1.0, out.E.block(n, n, n, n));
  AddIfPresent(harmonic.stiffness, -1.0, out.A.block(n, 0, n, n));
  AddIfPresent(harmonic.damping, -1.0, out.A.block(n, n, n, n));
  return out;
}

}  // namespace design::control
