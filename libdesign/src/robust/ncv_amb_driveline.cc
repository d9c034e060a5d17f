#include "design/robust/ncv_amb_driveline.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "design/control/amb.h"
#include "design/core/error.h"
#include "design/core/units.h"

namespace design::robust {
namespace {

using units::kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();

bool StationOnSpec(const model::RotorSpec& spec, const model::Station& s) {
  if (s.segment < 0 || s.segment >= static_cast<int>(spec.segments.size())) return false;
  const model::SegmentSpec& seg = spec.segments[s.segment];
  const double tol = 1e-9 * seg.length_m;
  return s.x_m >= seg.start_m - tol && s.x_m <= seg.start_m + seg.length_m + tol;
}

// Series torsional stiffness of the segments from station a to station b (segments a..b in
// index order, partial lengths at the ends) [N·m/rad].
double TorsionalStiffnessBetween(const model::RotorSpec& spec, const model::Station& a,
                                 const model::Station& b) {
  double compliance = 0.0;
  for (int s = a.segment; s <= b.segment; ++s) {
    const model::SegmentSpec& seg = spec.segments[s];
    const double from = s == a.segment ? a.x_m : seg.start_m;
    const double to = s == b.segment ? b.x_m : seg.start_m + seg.length_m;
    const double j = seg.section.torsion_constant_m4 > 0 ? seg.section.torsion_constant_m4
                                                         : seg.section.polar_moment_m4;
    compliance += std::max(0.0, to - from) / (seg.section.shear_modulus_Pa * j);
  }
  return compliance > 0 ? 1.0 / compliance : kInf;
}

}  // namespace

bool NcvAmbDrivelineSpec::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (joints.empty()) return fail("joints: at least one NCV joint is needed");
  for (std::size_t p = 0; p < joints.size(); ++p) {
    const NcvJointSite& j = joints[p];
    const std::string where = "joints[" + std::to_string(p) + "] ('" + j.name + "')";
    if (j.input_end && !StationOnSpec(rotor, *j.input_end)) {
      return fail(where + ".input_end does not lie on its segment");
    }
    if (j.output_end && !StationOnSpec(rotor, *j.output_end)) {
      return fail(where + ".output_end does not lie on its segment");
    }
    if (!std::isfinite(j.phase_rad) || !std::isfinite(j.influence_v) ||
        !std::isfinite(j.influence_w)) {
      return fail(where + ": phase and influence coefficients must be finite");
    }
    if (p > 0 && (!j.input_end || !joints[p - 1].output_end)) {
      return fail(where + ": an intermediate shaft needs both its ends (joints[" +
                  std::to_string(p - 1) + "].output_end and " + where + ".input_end)");
    }
    if (p > 0 && (j.input_end->segment < joints[p - 1].output_end->segment)) {
      return fail(where + ".input_end lies on a segment before joints[" + std::to_string(p - 1) +
                  "].output_end");
    }
  }
  if (!joints.back().input_end) {
    return fail(
        "joints[last].input_end: the load end of the last shaft is needed (J_L acts there)");
  }
  for (const AmbSite& site : ambs) {
    if (!site.IsValid(rotor, error)) return false;
  }
  if (ambs.empty()) return fail("ambs: at least one AMB is needed");
  if (!(load_inertia_kg_m2 >= 0) || !std::isfinite(load_inertia_kg_m2)) {
    return fail("load_inertia_kg_m2 must be >= 0 and finite");
  }
  if (!(load_torque_speed_exponent >= 0)) return fail("load_torque_speed_exponent must be >= 0");
  if (num_modes < 1) return fail("num_modes must be >= 1");
  if (!(torsion_damping_ratio >= 0) || !std::isfinite(torsion_damping_ratio)) {
    return fail("torsion_damping_ratio must be >= 0 and finite");
  }
  if (!(reference_stiffness_N_m >= 0)) return fail("reference_stiffness_N_m must be >= 0");
  if (reference_stiffness_N_m == 0 && !(basis_kp_A_m > 0)) {
    return fail("basis_kp_A_m must be > 0 when reference_stiffness_N_m = 0");
  }
  if (!std::isfinite(bending_stiffness_per_K) || !std::isfinite(torsion_stiffness_per_K) ||
      !std::isfinite(damping_per_K)) {
    return fail("temperature sensitivities must be finite");
  }
  std::string build_error;
  if (!build.IsValid(&build_error)) return fail("build." + build_error);
  return true;
}

NcvAmbDriveline::NcvAmbDriveline(const NcvAmbDrivelineSpec& spec) : spec_(spec) {
  std::string error;
  DESIGN_THROW_UNLESS(spec.IsValid(&error), "NcvAmbDrivelineSpec." + error);
  model::RotorSpec rotor = spec.rotor;
  AddAmbsToSpec(spec.ambs, &rotor);
  for (const NcvJointSite& j : spec.joints) {
    if (j.input_end) rotor.extra_stations.push_back(*j.input_end);
    if (j.output_end) rotor.extra_stations.push_back(*j.output_end);
  }
  fe_ = std::make_shared<const model::RotorModel>(model::BuildRotorModel(rotor, spec.build));
  const model::RotorModel& fe = *fe_;
  const int n = fe.num_dofs();

  // Basis problem: AMBs as reference springs, J_L lumped at the load end.
  model::RotorSpec basis_rotor = rotor;
  if (spec.load_inertia_kg_m2 > 0) {
    model::DiskSpec load;
    load.at = *spec.joints.back().input_end;
    load.polar_inertia_kg_m2 = spec.load_inertia_kg_m2;
    basis_rotor.disks.push_back(load);
  }
  const model::RotorModel basis_model = model::BuildRotorModel(basis_rotor, spec.build);
  DESIGN_DEMAND(basis_model.num_dofs() == n);
  double k_ref = spec.reference_stiffness_N_m;
  if (k_ref == 0) {
    const control::AmbLinearization lin = control::LinearizeAmb(spec.ambs.front().amb);
    k_ref = lin.current_gain_N_A * spec.basis_kp_A_m - lin.position_stiffness_N_m;
    DESIGN_THROW_UNLESS(
        k_ref > 0, "NcvAmbDrivelineSpec.basis_kp_A_m: k_i k_p - k_x = " + std::to_string(k_ref) +
                       " N/m is not a positive reference stiffness");
  }
  analysis::ModalReductionOptions ro;
  ro.num_modes = spec.num_modes;
  ro.static_correction = spec.static_correction;
  ro.complete_repeated_groups = spec.complete_repeated_groups;
  for (const AmbSite& site : spec.ambs) {
    ro.reference.push_back({site.at, model::Dof::kLateralY, k_ref});
    ro.reference.push_back({site.at, model::Dof::kLateralZ, k_ref});
  }
  const analysis::ModalReductionResult red = analysis::ModalReduction(basis_model, ro);
  DESIGN_THROW_UNLESS(red.status == analysis::Status::kSuccess,
                      "NcvAmbDriveline: modal basis failed: " + red.message);
  basis_ = red.basis;
  basis_frequencies_ = red.basis_frequencies_rad_s;
  first_truncated_ = red.first_truncated_frequency_rad_s;

  auto project = [&](const Eigen::MatrixXd& a) -> Eigen::MatrixXd {
    return basis_.transpose() * a * basis_;
  };
  m_ = project(fe.mass());
  c_ = project(fe.damping());
  g_ = project(fe.gyroscopic());
  k_ = project(fe.stiffness() + fe.load_stiffness());
  krd_ = project(fe.rotating_damping());
  kt_ = project(fe.unit_torque_stiffness());
  // Torsion / bending split of K by DOF type (a reduced DOF's type is that of the full DOFs it
  // stands for; shaft elements do not couple torsion with bending).
  Eigen::VectorXd torsion_mask = Eigen::VectorXd::Zero(n);
  const Eigen::MatrixXd& t = fe.constraint_map();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < t.rows(); ++i) {
      if (t(i, j) != 0 && i % model::kDofsPerNode == model::DofOffset(model::Dof::kTorsion)) {
        torsion_mask[j] = 1.0;
      }
    }
  }
  // Torsion-dominated basis modes (kinetic energy in the basis model's mass) get ζ_φ.
  const Eigen::MatrixXd& mb = basis_model.mass();
  torsion_modes_.assign(basis_.cols(), false);
  basis_kinds_.assign(basis_.cols(), model::ModeKind::kLateral);
  for (int i = 0; i < basis_.cols(); ++i) {
    const Eigen::VectorXd phi = basis_.col(i);
    const Eigen::VectorXd phi_t = torsion_mask.asDiagonal() * phi;
    const double total = phi.dot(mb * phi);
    if (total > 0 && phi_t.dot(mb * phi_t) > 0.5 * total) {
      torsion_modes_[i] = true;
      basis_kinds_[i] = model::ModeKind::kTorsional;
      c_(i, i) += 2.0 * spec.torsion_damping_ratio * basis_frequencies_[i] * total;
    } else if (model::DominantKind(model::SplitModeEnergy(
                   basis_model, mb, phi.cast<std::complex<double>>())) == model::ModeKind::kAxial) {
      basis_kinds_[i] = model::ModeKind::kAxial;
    }
  }
  const Eigen::MatrixXd k_full = fe.stiffness();
  const Eigen::MatrixXd k_tors_full =
      torsion_mask.asDiagonal() * k_full * torsion_mask.asDiagonal();
  k_tors_ = project(k_tors_full);
  k_bend_ = k_ - k_tors_;

  // S: coupling coordinates from FE DOFs. v' = th_z, w' = -th_y (dof.h).
  const int nj = static_cast<int>(spec.joints.size());
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(5 * nj + 1, n);
  auto torsion_row = [&](const std::optional<model::Station>& st) -> Eigen::RowVectorXd {
    if (!st) return Eigen::RowVectorXd::Zero(n);
    return fe.DofRow(*st, model::Dof::kTorsion);
  };
  for (int p = 0; p < nj; ++p) {
    const NcvJointSite& j = spec.joints[p];
    using coupling::JointSide;
    using coupling::SlopePlane;
    if (j.input_end) {
      s.row(coupling::SlopeIndex(p, JointSide::kInput, SlopePlane::kV)) =
          fe.DofRow(*j.input_end, model::Dof::kRotationZ);
      s.row(coupling::SlopeIndex(p, JointSide::kInput, SlopePlane::kW)) =
          -fe.DofRow(*j.input_end, model::Dof::kRotationY);
    }
    if (j.output_end) {
      s.row(coupling::SlopeIndex(p, JointSide::kOutput, SlopePlane::kV)) =
          fe.DofRow(*j.output_end, model::Dof::kRotationZ);
      s.row(coupling::SlopeIndex(p, JointSide::kOutput, SlopePlane::kW)) =
          -fe.DofRow(*j.output_end, model::Dof::kRotationY);
    }
    // Twist of the shaft upstream of joint p: its downstream end minus its upstream end.
    const std::optional<model::Station> upstream =
        p == 0 ? std::nullopt : spec.joints[p - 1].output_end;
    s.row(coupling::TwistIndex(p)) = torsion_row(j.input_end) - torsion_row(upstream);
  }
  // τ_N: the load sits rigidly on the output yoke (rigid output shaft).
  coupling_from_modal_ = s * basis_;

  k_shaft_.assign(nj + 1, kInf);
  for (int p = 1; p < nj; ++p) {
    k_shaft_[p] =
        TorsionalStiffnessBetween(rotor, *spec.joints[p - 1].output_end, *spec.joints[p].input_end);
  }
  if (spec.joints[0].input_end) {
    k_shaft_[0] =
        TorsionalStiffnessBetween(rotor,
                                  {spec.joints[0].input_end->segment,
                                   rotor.segments[spec.joints[0].input_end->segment].start_m},
                                  *spec.joints[0].input_end);
  }
  ambs_ = PlaceAmbs(fe, spec.ambs, basis_);
}

NcvDrivelineKinematics NcvAmbDriveline::Kinematics(const DrivelineOperatingPoint& point) const {
  NcvDrivelineKinematics k;
  k.load_torque_N_m = point.load_torque_N_m;
  k.misalignment_v_rad = point.misalignment_v_rad;
  k.misalignment_w_rad = point.misalignment_w_rad;
  for (const NcvJointSite& j : spec_.joints) {
    coupling::NcvJoint joint;
    joint.misalignment_v_rad = j.influence_v * point.misalignment_v_rad;
    joint.misalignment_w_rad = j.influence_w * point.misalignment_w_rad;
    joint.phase_rad = j.phase_rad;
    k.chain.joints.push_back(joint);
  }
  std::vector<double> k_shaft = k_shaft_;
  const double torsion_scale = 1.0 + spec_.torsion_stiffness_per_K * point.temperature_deviation_K;
  for (double& v : k_shaft) v *= torsion_scale;
  k.equilibrium = coupling::StaticWindup(k.chain, k_shaft, point.load_torque_N_m);
  coupling::NcvFourierOptions fo;
  fo.max_samples = 256;  // the tail of a bend δ falls like tan²(δ/2); see TwoSegmentFourierOptions
  k.series = coupling::ComputeNcvKinematicSeries(k.chain, k.equilibrium, fo);
  return k;
}

DrivelinePeriodicPlant NcvAmbDriveline::Plant(const DrivelineOperatingPoint& point,
                                              const NcvDrivelineKinematics& kinematics) const {
  DESIGN_THROW_UNLESS(point.speed_rad_s >= 0 && std::isfinite(point.speed_rad_s),
                      "DrivelineOperatingPoint.speed_rad_s must be >= 0 and finite");
  DESIGN_THROW_UNLESS(kinematics.load_torque_N_m == point.load_torque_N_m &&
                          kinematics.misalignment_v_rad == point.misalignment_v_rad &&
                          kinematics.misalignment_w_rad == point.misalignment_w_rad,
                      "NcvAmbDriveline::Plant: the kinematics belong to another torque or "
                      "misalignment");
  coupling::NcvOperatingPoint op;
  op.shaft_speed_rad_s = point.speed_rad_s;
  op.load_inertia_kg_m2 = spec_.load_inertia_kg_m2;
  op.load_torque_N_m = point.load_torque_N_m;
  op.load_torque_speed_slope_N_m_s =
      point.speed_rad_s > 0
          ? spec_.load_torque_speed_exponent * point.load_torque_N_m / point.speed_rad_s
          : 0.0;
  op.equilibrium = kinematics.series.equilibrium;
  const coupling::NcvPeriodicTerms terms = coupling::ToModelCoordinates(
      coupling::AssembleNcvPeriodicTerms(kinematics.series, op), coupling_from_modal_);
  const double dt = point.temperature_deviation_K;
  const double sb = 1.0 + spec_.bending_stiffness_per_K * dt;
  const double st = 1.0 + spec_.torsion_stiffness_per_K * dt;
  const double sc = 1.0 + spec_.damping_per_K * dt;
  DrivelinePeriodicPlant out;
  out.point = point;
  out.mass = coupling::PeriodicMatrix::Constant(m_) + terms.Mass();
  out.damping =
      coupling::PeriodicMatrix::Constant(sc * c_ + point.speed_rad_s * g_) + terms.Damping();
  out.stiffness = coupling::PeriodicMatrix::Constant(sb * k_bend_ + st * k_tors_ +
                                                     sc * point.speed_rad_s * krd_ +
                                                     point.load_torque_N_m * kt_) +
                  terms.Stiffness();
  out.forcing = terms.Forcing();
  return out;
}

control::SecondOrderPlant NcvAmbDriveline::NominalPlant(double speed_rad_s) const {
  control::SecondOrderPlant p;
  // At zero misalignment φ_L = θ + Σ τ_s, so ∇φ_L = Σ_s rows of S Φ (twists; slopes enter at
  // second order only).
  Eigen::RowVectorXd g = Eigen::RowVectorXd::Zero(num_modes());
  for (int s = 0; s < static_cast<int>(spec_.joints.size()); ++s) {
    g += coupling_from_modal_.row(coupling::TwistIndex(s));
  }
  p.mass = m_ + spec_.load_inertia_kg_m2 * g.transpose() * g;
  p.damping = c_ + speed_rad_s * g_;
  p.stiffness = k_ + speed_rad_s * krd_;
  return p;
}

floquet::PeriodicSystem ClosedLoopSystem(const DrivelinePeriodicPlant& plant,
                                         const control::AmbFeedback& feedback,
                                         double harmonic_tolerance) {
  coupling::PeriodicMatrix m = plant.mass, c = plant.damping, k = plant.stiffness;
  const double k_scale = k.mean().cwiseAbs().maxCoeff();
  const double m_scale = m.mean().cwiseAbs().maxCoeff();
  k.Chop(harmonic_tolerance * k_scale);
  m.Chop(harmonic_tolerance * m_scale);
  c.Chop(harmonic_tolerance * std::sqrt(k_scale * m_scale));
  control::SecondOrderPlant p0{m.mean(), c.mean(), k.mean()};
  const control::ClosedLoop loop = control::AssembleClosedLoop(p0, feedback);
  floquet::PeriodicSystem sys;
  sys.period_s = plant.point.speed_rad_s > 0 ? kPi / plant.point.speed_rad_s : kPi;
  sys.A.mean = loop.A;
  floquet::FourierMatrix e;
  e.mean = loop.E;
  const int nh = std::max({m.num_harmonics(), c.num_harmonics(), k.num_harmonics()});
  const int n = m.rows();
  auto coeff = [n](const coupling::PeriodicMatrix& pm, int h, bool cosine) -> Eigen::MatrixXd {
    if (h > pm.num_harmonics()) return Eigen::MatrixXd::Zero(n, n);
    return cosine ? pm.cos(h) : pm.sin(h);
  };
  for (int h = 1; h <= nh; ++h) {
    const control::DescriptorPair hs = control::AssemblePlantHarmonic(
        {coeff(m, h, false), coeff(c, h, false), coeff(k, h, false)}, loop.layout);
    const control::DescriptorPair hc = control::AssemblePlantHarmonic(
        {coeff(m, h, true), coeff(c, h, true), coeff(k, h, true)}, loop.layout);
    const bool e_zero = hs.E.isZero(0.0) && hc.E.isZero(0.0);
    const bool a_zero = hs.A.isZero(0.0) && hc.A.isZero(0.0);
    if (!a_zero) sys.A.harmonics.push_back({h, hs.A, hc.A});
    if (!e_zero) e.harmonics.push_back({h, hs.E, hc.E});
  }
  sys.E = std::move(e);
  return sys;
}

PointStability EvaluatePointStability(const DrivelinePeriodicPlant& plant,
                                      const control::AmbFeedback& feedback,
                                      const floquet::FloquetOptions& options,
                                      StabilityWorkspace* workspace) {
  DESIGN_DEMAND(workspace != nullptr);
  PointStability out;
  out.point = plant.point;
  const floquet::PeriodicSystem sys = ClosedLoopSystem(plant, feedback);
  const floquet::PreparedSystem prepared(sys);
  if (plant.point.speed_rad_s == 0 && !prepared.is_constant()) {
    const floquet::FrozenPhaseResult fr = floquet::AnalyzeFrozenPhase(prepared);
    out.verdict = fr.verdict;
    out.max_real_exponent_per_s = fr.max_real_exponent_per_s;
    out.spectral_radius = std::exp(fr.max_real_exponent_per_s * sys.period_s);
    out.periodic = false;
    return out;
  }
  if (!workspace->floquet || !workspace->floquet->Fits(prepared)) {
    workspace->floquet = std::make_unique<floquet::FloquetWorkspace>(prepared);
  }
  const floquet::FloquetResult fr =
      floquet::AnalyzeFloquet(prepared, options, workspace->floquet.get());
  out.verdict = fr.verdict;
  out.max_real_exponent_per_s = fr.max_real_exponent_per_s;
  out.spectral_radius = fr.spectral_radius;
  out.periodic = !prepared.is_constant();
  out.steps = fr.steps;
  out.converged = fr.status == floquet::FloquetStatus::kConverged ||
                  fr.status == floquet::FloquetStatus::kVerdictDecided;
  out.decided_early = fr.status == floquet::FloquetStatus::kVerdictDecided;
  if (out.periodic) {
    // max Re λ = ln ρ / T, and the error estimate is on the multipliers of Φ(T), so an error ε
    // is ε / (ρ T) in the exponent (the band AnalyzeFloquet judges marginality with).
    const double t = prepared.period_s();
    out.exponent_error_per_s =
        std::isfinite(fr.estimated_multiplier_error) && fr.spectral_radius > 0
            ? fr.estimated_multiplier_error / (fr.spectral_radius * t)
            : std::numeric_limits<double>::infinity();
  }
  return out;
}

}  // namespace design::robust
