#include "design/parametric/config2_plant.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "design/analysis/modal_reduction.h"
#include "design/core/error.h"
#include "design/core/validation.h"
#include "design/robust/amb_sites.h"

namespace design::parametric {
namespace {

// Fraction of a mode's kinetic energy in the lateral DOFs (v, w, θ_y, θ_z).
double LateralEnergyFraction(const model::RotorModel& model, const Eigen::VectorXd& mode) {
  const Eigen::MatrixXd& t = model.constraint_map();
  Eigen::VectorXd lateral = Eigen::VectorXd::Zero(mode.size());
  for (int r = 0; r < t.cols(); ++r) {
    for (int f = 0; f < t.rows(); ++f) {
      if (t(f, r) == 0.0) continue;
      const int offset = f % model::kDofsPerNode;
      if (offset == model::DofOffset(model::Dof::kLateralY) ||
          offset == model::DofOffset(model::Dof::kLateralZ) ||
          offset == model::DofOffset(model::Dof::kRotationY) ||
          offset == model::DofOffset(model::Dof::kRotationZ)) {
        lateral(r) = mode(r);
      }
      break;
    }
  }
  const double total = mode.dot(model.mass() * mode);
  return total > 0 ? lateral.dot(model.mass() * lateral) / total : 0.0;
}

}  // namespace

bool Config2PlantOptions::IsValid(std::string* error) const {
  if (num_modes < 1) return Fail(error, "num_modes must be >= 1");
  if (!(difference_step_degF > 0) || !std::isfinite(difference_step_degF)) {
    return Fail(error, "difference_step_degF must be finite and > 0");
  }
  if (!(rank_tolerance >= 0 && rank_tolerance < 1)) {
    return Fail(error, "rank_tolerance must lie in [0, 1)");
  }
  return true;
}

Config2TemperatureModel::Config2TemperatureModel(const Driveline& driveline,
                                                 const Config2PlantOptions& options)
    : driveline_(driveline), options_(options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "Config2PlantOptions: " + error);
  DESIGN_THROW_UNLESS(driveline.IsValid(&error), "driveline: " + error);
  DESIGN_THROW_UNLESS(!driveline.ambs.empty(), "driveline: Configuration II needs AMBs");
  auto build = [&](double dT_degF) {
    return model::BuildRotorModel(StructureAt(driveline, dT_degF * kKelvinPerDegF, true),
                                  driveline.build);
  };
  fe_nominal_ = std::make_shared<const model::RotorModel>(build(0.0));
  const model::RotorModel& fe = *fe_nominal_;

  // More modes than kept, so that the axial and torsion modes can be skipped; whole repeated
  // (y/z) pairs so no lateral pair is cut.
  analysis::ModalReductionOptions reduction;
  reduction.num_modes = std::min(fe.num_dofs(), 2 * options.num_modes + 8);
  reduction.complete_repeated_groups = true;
  const analysis::ModalReductionResult r = analysis::ModalReduction(fe, reduction);
  DESIGN_THROW_UNLESS(r.status == analysis::Status::kSuccess,
                      "modal reduction failed: " + r.message);
  std::vector<int> keep;
  for (int k = 0; k < r.basis.cols() && static_cast<int>(keep.size()) < options.num_modes; ++k) {
    if (LateralEnergyFraction(fe, r.basis.col(k)) > 0.5) {
      keep.push_back(k);
    } else {
      skipped_.push_back(r.basis_frequencies_rad_s(k));
    }
  }
  DESIGN_THROW_UNLESS(static_cast<int>(keep.size()) == options.num_modes,
                      "Config2PlantOptions.num_modes: only " + std::to_string(keep.size()) +
                          " lateral modes among the first " + std::to_string(r.basis.cols()));
  basis_.resize(fe.num_dofs(), options.num_modes);
  frequencies_.resize(options.num_modes);
  for (int j = 0; j < options.num_modes; ++j) {
    basis_.col(j) = r.basis.col(keep[j]);
    frequencies_(j) = r.basis_frequencies_rad_s(keep[j]);
  }

  ambs_ = robust::PlaceAmbs(fe, driveline.ambs, basis_);
  k_amb_ = control::AmbNegativeStiffness(ambs_, options.num_modes);
  q_amb_ = control::AmbInputMatrix(ambs_, options.num_modes);
  p_amb_ = control::AmbSensorMatrix(ambs_, options.num_modes);

  law_lower_degF_ = -std::numeric_limits<double>::infinity();
  law_upper_degF_ = std::numeric_limits<double>::infinity();
  for (const material::ShaftMaterial& mat : driveline.materials) {
    for (double per_K : {mat.sensitivity.bending_stiffness_per_K,
                         mat.sensitivity.torsion_stiffness_per_K, mat.sensitivity.damping_per_K}) {
      const double per_degF = per_K * kKelvinPerDegF;
      if (per_degF > 0) law_lower_degF_ = std::max(law_lower_degF_, -1.0 / per_degF);
      if (per_degF < 0) law_upper_degF_ = std::min(law_upper_degF_, -1.0 / per_degF);
    }
  }

  nominal_ = Project(fe);
  hot_ = Project(build(+options.difference_step_degF));
  cold_ = Project(build(-options.difference_step_degF));
}

Config2TemperatureModel::Modal Config2TemperatureModel::Project(
    const model::RotorModel& model) const {
  DESIGN_THROW_UNLESS(model.num_dofs() == basis_.rows(),
                      "the perturbed FE model has a different mesh from the nominal one");
  const Eigen::MatrixXd& p = basis_;
  return {p.transpose() * model.mass() * p, p.transpose() * model.damping() * p,
          p.transpose() * model.gyroscopic() * p, p.transpose() * model.stiffness() * p,
          p.transpose() * model.rotating_damping() * p};
}

Eigen::MatrixXd Config2TemperatureModel::StateMatrix(const Modal& m, double speed_rad_s) const {
  const int n = num_modes();
  const Eigen::MatrixXd minv = m.mass.inverse();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -minv * (m.stiffness + speed_rad_s * m.rotating_damping + k_amb_);
  a.bottomRightCorner(n, n) = -minv * (m.damping + speed_rad_s * m.gyroscopic);
  return a;
}

Eigen::MatrixXd Config2TemperatureModel::DirectStateMatrix(double speed_rad_s,
                                                           double dT_degF) const {
  DESIGN_THROW_UNLESS(std::isfinite(dT_degF), "temperature deviation must be finite");
  const model::RotorModel fe = model::BuildRotorModel(
      StructureAt(driveline_, dT_degF * kKelvinPerDegF, true), driveline_.build);
  return StateMatrix(Project(fe), speed_rad_s);
}

Config2Plant Config2TemperatureModel::PlantAt(double speed_rad_s) const {
  DESIGN_THROW_UNLESS(std::isfinite(speed_rad_s) && speed_rad_s >= 0,
                      "speed_rad_s must be finite and >= 0");
  const int n = num_modes();
  const double h = options_.difference_step_degF;
  Config2Plant p;
  p.speed_rad_s = speed_rad_s;
  p.A0 = StateMatrix(nominal_, speed_rad_s);
  const Eigen::MatrixXd hot = StateMatrix(hot_, speed_rad_s);
  const Eigen::MatrixXd cold = StateMatrix(cold_, speed_rad_s);
  p.A_T = (hot - cold) / (2 * h);
  p.A_TT = (hot + cold - 2 * p.A0) / (2 * h * h);
  p.B_u = Eigen::MatrixXd::Zero(2 * n, q_amb_.cols());
  p.B_u.bottomRows(n) = nominal_.mass.inverse() * q_amb_;
  p.C_y = Eigen::MatrixXd::Zero(p_amb_.rows(), 2 * n);
  p.C_y.leftCols(n) = p_amb_;

  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(p.A_T, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  p.temperature_singular_values = s;
  int rank = 0;
  while (rank < s.size() && s(rank) > options_.rank_tolerance * s(0)) ++rank;
  DESIGN_THROW_UNLESS(rank > 0, "A_T is zero: the driveline's materials have no temperature law");
  const Eigen::VectorXd root = s.head(rank).cwiseSqrt();
  p.B_p = svd.matrixU().leftCols(rank) * root.asDiagonal();
  p.C_q = root.asDiagonal() * svd.matrixV().leftCols(rank).transpose();
  return p;
}

Eigen::MatrixXd ThesisEq56TemperatureMatrix(const Eigen::MatrixXd& stiffness,
                                            const Eigen::MatrixXd& damping,
                                            const Eigen::MatrixXd& rotating_damping,
                                            double speed_rad_s, double bending_per_degF,
                                            double damping_per_degF) {
  const int n = static_cast<int>(stiffness.rows());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.bottomLeftCorner(n, n) =
      -(bending_per_degF * stiffness + damping_per_degF * speed_rad_s * rotating_damping);
  a.bottomRightCorner(n, n) = -damping_per_degF * damping;
  return a;
}

}  // namespace design::parametric
