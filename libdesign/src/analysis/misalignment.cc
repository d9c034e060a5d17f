#include "design/analysis/misalignment.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "design/core/error.h"

namespace design::analysis {
namespace {

using model::Dof;

// dv/dx = th_z and dw/dx = -th_y at a node.
Eigen::RowVectorXd VSlope(const model::RotorModel& m, int node) {
  return m.DofRow(node, Dof::kRotationZ);
}
Eigen::RowVectorXd WSlope(const model::RotorModel& m, int node) {
  return -m.DofRow(node, Dof::kRotationY);
}

}  // namespace

AngleObservation CouplingAngle(const model::RotorModel& model, int coupling,
                               const std::string& name) {
  DESIGN_THROW_UNLESS(coupling >= 0 && coupling < static_cast<int>(model.couplings().size()),
                      "CouplingAngle: coupling " + std::to_string(coupling) + " does not exist");
  const model::CouplingNodes& c = model.couplings()[coupling];
  return {name.empty() ? "coupling " + std::to_string(coupling) : name,
          VSlope(model, c.to_node) - VSlope(model, c.from_node),
          WSlope(model, c.to_node) - WSlope(model, c.from_node)};
}

AngleObservation SlopeAngle(const model::RotorModel& model, const model::Station& at,
                            const std::string& name) {
  const int n = model.FindNode(at);
  return {name.empty() ? "slope" : name, VSlope(model, n), WSlope(model, n)};
}

AngleObservation RelativeSlopeAngle(const model::RotorModel& model, const model::Station& from,
                                    const model::Station& to, const std::string& name) {
  const int a = model.FindNode(from), b = model.FindNode(to);
  return {name.empty() ? "relative slope" : name, VSlope(model, b) - VSlope(model, a),
          WSlope(model, b) - WSlope(model, a)};
}

AngleObservation ChordAngle(const model::RotorModel& model, const model::Station& a,
                            const model::Station& b, const std::string& name) {
  const int na = model.FindNode(a), nb = model.FindNode(b);
  const double dx = model.nodes()[nb].x_m - model.nodes()[na].x_m;
  DESIGN_THROW_UNLESS(dx != 0.0, "ChordAngle: the two stations have the same x");
  return {name.empty() ? "chord" : name,
          (model.DofRow(nb, Dof::kLateralY) - model.DofRow(na, Dof::kLateralY)) / dx,
          (model.DofRow(nb, Dof::kLateralZ) - model.DofRow(na, Dof::kLateralZ)) / dx};
}

AngleObservation SumOfAngles(const std::vector<AngleObservation>& angles, const std::string& name) {
  DESIGN_THROW_UNLESS(!angles.empty(), "SumOfAngles: no angles");
  AngleObservation s{name.empty() ? "sum" : name, angles[0].v_row, angles[0].w_row};
  for (std::size_t i = 1; i < angles.size(); ++i) {
    DESIGN_THROW_UNLESS(
        angles[i].v_row.size() == s.v_row.size() && angles[i].w_row.size() == s.w_row.size(),
        "SumOfAngles: angles of different models");
    s.v_row += angles[i].v_row;
    s.w_row += angles[i].w_row;
  }
  return s;
}

bool MisalignmentInfluence::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (c_v.empty()) return fail("c_v is empty");
  if (c_w.size() != c_v.size()) return fail("c_w must have one entry per joint, as c_v");
  if (!joints.empty() && joints.size() != c_v.size()) {
    return fail("joints must be empty or have one name per coefficient");
  }
  for (std::size_t i = 0; i < c_v.size(); ++i) {
    if (!std::isfinite(c_v[i]) || !std::isfinite(c_w[i])) return fail("c_v, c_w must be finite");
  }
  return true;
}

std::vector<Eigen::Vector2d> MisalignmentInfluence::JointMisalignments(double ov, double ow) const {
  std::string error;
  DESIGN_THROW_UNLESS(IsValid(&error), "MisalignmentInfluence." + error);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < c_v.size(); ++i) out.emplace_back(c_v[i] * ov, c_w[i] * ow);
  return out;
}

MisalignmentSensitivity ComputeMisalignmentSensitivity(
    const model::RotorModel& model, const std::vector<model::StaticLoadCase>& cases,
    const std::vector<AngleObservation>& joints, const AngleObservation& overall_in,
    const StaticOptions& options) {
  DESIGN_THROW_UNLESS(!cases.empty(), "ComputeMisalignmentSensitivity: no load cases");
  DESIGN_THROW_UNLESS(!joints.empty(), "ComputeMisalignmentSensitivity: no joints");
  const int n = model.num_dofs();
  for (const AngleObservation& j : joints) {
    DESIGN_THROW_UNLESS(
        j.v_row.size() == n && j.w_row.size() == n,
        "ComputeMisalignmentSensitivity: joint '" + j.name + "' has rows of another model");
  }
  const AngleObservation overall = overall_in.v_row.size() == 0 && overall_in.w_row.size() == 0
                                       ? SumOfAngles(joints, "sum of joints")
                                       : overall_in;
  DESIGN_THROW_UNLESS(overall.v_row.size() == n && overall.w_row.size() == n,
                      "ComputeMisalignmentSensitivity: overall angle has rows of another model");

  MisalignmentSensitivity s;
  const int nj = static_cast<int>(joints.size()), nc = static_cast<int>(cases.size());
  for (const auto& j : joints) s.joints.push_back(j.name);
  s.v_rad.resize(nj, nc);
  s.w_rad.resize(nj, nc);
  s.overall_v_rad.resize(nc);
  s.overall_w_rad.resize(nc);
  s.displacements.resize(n, nc);
  for (int c = 0; c < nc; ++c) {
    const std::string name = cases[c].name.empty() ? "case " + std::to_string(c) : cases[c].name;
    s.load_cases.push_back(name);
    const StaticResult r = StaticEquilibrium(model, cases[c], options);
    if (r.status != Status::kSuccess) {
      s.message = "load case '" + name + "': " + r.message;
      return s;
    }
    s.displacements.col(c) = r.displacement;
    for (int j = 0; j < nj; ++j) {
      s.v_rad(j, c) = joints[j].v_row.dot(r.displacement);
      s.w_rad(j, c) = joints[j].w_row.dot(r.displacement);
    }
    s.overall_v_rad(c) = overall.v_row.dot(r.displacement);
    s.overall_w_rad(c) = overall.w_row.dot(r.displacement);
  }
  s.status = Status::kSuccess;
  s.message = std::to_string(nj) + " joint angles from " + std::to_string(nc) +
              " static load cases; overall angle: " + overall.name;
  return s;
}

MisalignmentInfluence InfluenceCoefficients(const MisalignmentSensitivity& s,
                                            const Eigen::VectorXd& amplitudes) {
  DESIGN_THROW_UNLESS(s.status == Status::kSuccess,
                      "InfluenceCoefficients: the sensitivity failed: " + s.message);
  DESIGN_THROW_UNLESS(amplitudes.size() == s.v_rad.cols(),
                      "InfluenceCoefficients: one amplitude per load case expected");
  MisalignmentInfluence c;
  c.joints = s.joints;
  const Eigen::VectorXd av = s.v_rad * amplitudes, aw = s.w_rad * amplitudes;
  const double tv = s.overall_v_rad.dot(amplitudes), tw = s.overall_w_rad.dot(amplitudes);
  std::ostringstream src;
  src << "computed from static load cases (Eq. 2.63-2.64): theta_v = " << tv
      << " rad, theta_w = " << tw << " rad per unit amplitude";
  // Round-off leaves ~1e-30 in an unloaded plane: judge theta against both planes' angles.
  const double scale =
      std::max({av.cwiseAbs().maxCoeff(), aw.cwiseAbs().maxCoeff(), std::abs(tv), std::abs(tw)});
  auto coefficients = [&](const Eigen::VectorXd& a, double theta, const char* plane,
                          std::vector<double>* out) {
    if (!(std::abs(theta) > 1e-12 * scale)) {
      out->assign(a.size(), 0.0);
      src << "; no overall misalignment in the " << plane << " plane: its coefficients are 0";
      return;
    }
    for (int i = 0; i < a.size(); ++i) out->push_back(a(i) / theta);
  };
  coefficients(av, tv, "v (n1-n2)", &c.c_v);
  coefficients(aw, tw, "w (n1-n3)", &c.c_w);
  c.source = src.str();
  return c;
}

MisalignmentInfluence InfluenceCoefficients(const MisalignmentSensitivity& s, int load_case) {
  DESIGN_THROW_UNLESS(
      load_case >= 0 && load_case < s.v_rad.cols(),
      "InfluenceCoefficients: load case " + std::to_string(load_case) + " does not exist");
  Eigen::VectorXd a = Eigen::VectorXd::Zero(s.v_rad.cols());
  a(load_case) = 1.0;
  return InfluenceCoefficients(s, a);
}

}  // namespace design::analysis
