// Static equilibrium and misalignment influence coefficients against closed forms: cantilever
// (tip force, tip moment, uniform load), simply supported sag 5 q L^4 / 384 EI (+ shear), the
// cross deflection of a spinning shaft with internal damping, mechanism detection, and the
// coupling misalignments of a driveline carried by a deflecting cantilever boom (Eq. 2.9,
// 2.63-2.64).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "design/analysis/misalignment.h"
#include "design/analysis/static_equilibrium.h"
#include "model/beam_fixtures.h"

namespace design::analysis {
namespace {

using model::BeamTheory;
using model::Dof;
using testing::End;
using testing::SolidSteel;

constexpr double kG = 9.80665;
// Euler-Bernoulli elements with consistent loads are nodally exact for polynomial static
// solutions of degree <= 4 (cubic and quartic deflections here): round-off only.
constexpr double kNodalExactTol = 1e-9;

model::RotorModel Build(const model::RotorSpec& spec, BeamTheory theory) {
  model::BuildOptions o;
  o.element.theory = theory;
  return model::BuildRotorModel(spec, o);
}

// Prints and records an achieved error (so the validation record can quote it).
void Report(const char* what, double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", value);
  ::testing::Test::RecordProperty(what, buf);
  std::printf("[ achieved ] %s = %s\n", what, buf);
}

double At(const model::RotorModel& m, const StaticResult& r, double x, Dof dof, int seg = 0) {
  return m.DofRow(model::Station{seg, x}, dof).dot(r.displacement);
}

// Worst relative error of f(x) against g(x) over the nodes of segment 0.
template <typename F, typename G>
double WorstOverNodes(const model::RotorModel& m, int segment, F computed, G exact) {
  double worst = 0, scale = 0;
  for (const auto& n : m.nodes()) {
    if (n.segment != segment) continue;
    scale = std::max(scale, std::abs(exact(n.x_m)));
  }
  for (const auto& n : m.nodes()) {
    if (n.segment != segment) continue;
    worst = std::max(worst, std::abs(computed(n.x_m) - exact(n.x_m)) / scale);
  }
  return worst;
}

TEST(Statics, CantileverTipForceMomentAndGravityMatchClosedForms) {
  const model::BeamSection s = SolidSteel(0.05);
  const double L = 2.0, EI = s.youngs_modulus_Pa * s.area_moment_m4;
  const double q = s.density_kg_m3 * s.area_m2 * kG;  // weight per length [N/m]
  const model::RotorModel m = Build(testing::UniformBeam(s, L, 6, End::kClamped, End::kFree, false),
                                    BeamTheory::kEulerBernoulli);

  // Tip force along -y and a tip moment about z; gravity along -z.
  const double P = -500.0, Mz = 120.0;
  model::StaticLoadCase c;
  c.point_loads.push_back({{0, L}, {0, P, 0}, {0, 0, Mz}});
  c.gravity_direction = {0, 0, -1};
  const StaticResult r = StaticEquilibrium(m, c);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_EQ(r.num_mechanisms, 2);  // free axial float and spin of the free end: unloaded

  // v-plane: v = P x^2 (3L - x) / 6EI + Mz x^2 / 2EI, slope th_z = v'.
  auto v = [&](double x) { return P * x * x * (3 * L - x) / (6 * EI) + Mz * x * x / (2 * EI); };
  auto dv = [&](double x) { return P * x * (2 * L - x) / (2 * EI) + Mz * x / EI; };
  // w-plane under -q: w = -q x^2 (6L^2 - 4Lx + x^2) / 24EI, th_y = -w'.
  auto w = [&](double x) { return -q * x * x * (6 * L * L - 4 * L * x + x * x) / (24 * EI); };
  auto dw = [&](double x) { return -q * x * (3 * L * L - 3 * L * x + x * x) / (6 * EI); };
  const double e_v = WorstOverNodes(
      m, 0, [&](double x) { return At(m, r, x, Dof::kLateralY); }, v);
  const double e_tz = WorstOverNodes(
      m, 0, [&](double x) { return At(m, r, x, Dof::kRotationZ); }, dv);
  const double e_w = WorstOverNodes(
      m, 0, [&](double x) { return At(m, r, x, Dof::kLateralZ); }, w);
  const double e_ty = WorstOverNodes(
      m, 0, [&](double x) { return -At(m, r, x, Dof::kRotationY); }, dw);
  EXPECT_LT(e_v, kNodalExactTol);
  EXPECT_LT(e_tz, kNodalExactTol);
  EXPECT_LT(e_w, kNodalExactTol);
  EXPECT_LT(e_ty, kNodalExactTol);
  Report("cantilever_worst_rel_error", std::max({e_v, e_tz, e_w, e_ty}));
}

TEST(Statics, SimplySupportedSagUnderGravity) {
  const model::BeamSection s = SolidSteel(0.05);
  const double L = 1.6, EI = s.youngs_modulus_Pa * s.area_moment_m4;
  const double kGA = s.shear_coefficient * s.shear_modulus_Pa * s.area_m2;
  const double q = s.density_kg_m3 * s.area_m2 * kG;
  model::StaticLoadCase c;
  c.gravity_direction = {0, -2.0, 0};  // normalised: magnitude comes from gravity_m_s2 only
  // EB: 5 q L^4 / 384 EI exactly at the mid node; Timoshenko adds q L^2 / 8 kGA (the static
  // Timoshenko shape functions are nodally exact too).
  for (BeamTheory theory : {BeamTheory::kEulerBernoulli, BeamTheory::kTimoshenko}) {
    const model::RotorModel m =
        Build(testing::UniformBeam(s, L, 8, End::kPinned, End::kPinned, false), theory);
    const StaticResult r = StaticEquilibrium(m, c);
    ASSERT_EQ(r.status, Status::kSuccess) << r.message;
    const double exact = -(5 * q * std::pow(L, 4) / (384 * EI) +
                           (theory == BeamTheory::kTimoshenko ? q * L * L / (8 * kGA) : 0.0));
    const double sag = At(m, r, L / 2, Dof::kLateralY);
    EXPECT_NEAR(sag / exact, 1.0, kNodalExactTol) << static_cast<int>(theory);
    Report(theory == BeamTheory::kTimoshenko ? "sag_timoshenko_rel_error" : "sag_eb_rel_error",
           std::abs(sag / exact - 1.0));
    // End slope q L^3 / 24 EI (no shear contribution at the supports).
    EXPECT_NEAR(At(m, r, 0.0, Dof::kRotationZ) / (-q * std::pow(L, 3) / (24 * EI)), 1.0,
                kNodalExactTol);
    EXPECT_NEAR(At(m, r, L / 2, Dof::kLateralZ), 0.0, 1e-15);
  }
}

TEST(Statics, SpinningShaftWithInternalDampingDeflectsAcrossTheLoad) {
  // Massless pinned-pinned shaft, midspan load F along -y: K(Omega) = k I + Omega c_i S in
  // (v, w) after condensation, S = [[0, 1], [-1, 0]], c_i = xi k, so
  // (v, w) = (k F, Omega c_i F) / (k^2 + (Omega c_i)^2) with F = -|F| along y.
  const double xi = 2e-4, L = 1.0, F = -1000.0, speed = 600.0;
  model::BeamSection s = SolidSteel(0.05, xi);
  s.density_kg_m3 = 0;
  model::RotorSpec spec = testing::UniformBeam(s, L, 4, End::kPinned, End::kPinned, false);
  const model::RotorModel m = Build(spec, BeamTheory::kEulerBernoulli);
  model::StaticLoadCase c;
  c.point_loads.push_back({{0, L / 2}, {0, F, 0}, {0, 0, 0}});
  StaticOptions o;
  o.speed_rad_s = speed;
  const StaticResult r = StaticEquilibrium(m, c, o);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  const double k = 48 * s.youngs_modulus_Pa * s.area_moment_m4 / std::pow(L, 3);
  const double a = speed * xi * k, den = k * k + a * a;
  EXPECT_NEAR(At(m, r, L / 2, Dof::kLateralY) / (k * F / den), 1.0, 1e-9);
  EXPECT_NEAR(At(m, r, L / 2, Dof::kLateralZ) / (a * F / den), 1.0, 1e-9);
  Report("spinning_cross_deflection_rel_error",
         std::abs(At(m, r, L / 2, Dof::kLateralZ) / (a * F / den) - 1.0));
}

TEST(Statics, MechanismsFailClearlyUnlessUnloaded) {
  const model::BeamSection s = SolidSteel(0.05);
  model::StaticLoadCase gravity;
  gravity.gravity_direction = {0, -1, 0};
  // Pinned-pinned: free axial float and spin are mechanisms the lateral gravity does not load.
  const model::RotorModel pp = Build(
      testing::UniformBeam(s, 1.0, 4, End::kPinned, End::kPinned, false), BeamTheory::kRayleigh);
  const StaticResult ok = StaticEquilibrium(pp, gravity);
  EXPECT_EQ(ok.status, Status::kSuccess) << ok.message;
  EXPECT_EQ(ok.num_mechanisms, 2);
  EXPECT_NE(ok.mechanism_dofs.find("axial"), std::string::npos) << ok.mechanism_dofs;
  EXPECT_NE(ok.mechanism_dofs.find("torsion"), std::string::npos) << ok.mechanism_dofs;
  StaticOptions strict;
  strict.mechanisms = MechanismPolicy::kFail;
  const StaticResult refused = StaticEquilibrium(pp, gravity, strict);
  EXPECT_EQ(refused.status, Status::kFailure);
  EXPECT_NE(refused.message.find("singular"), std::string::npos) << refused.message;
  // Gravity along the axis loads the axial float: no equilibrium.
  model::StaticLoadCase axial;
  axial.gravity_direction = {1, 0, 0};
  const StaticResult floating = StaticEquilibrium(pp, axial);
  EXPECT_EQ(floating.status, Status::kFailure);
  EXPECT_NE(floating.message.find("drives"), std::string::npos) << floating.message;
  // Free-free (a driveline on AMBs without its AMBs): gravity drives the lateral rigid modes.
  const model::RotorModel ff =
      Build(testing::UniformBeam(s, 1.0, 4, End::kFree, End::kFree, false), BeamTheory::kRayleigh);
  const StaticResult falls = StaticEquilibrium(ff, gravity);
  EXPECT_EQ(falls.status, Status::kFailure);
  EXPECT_EQ(falls.num_mechanisms, 6);
  EXPECT_NE(falls.mechanism_dofs.find("lateral_y"), std::string::npos) << falls.message;
  // Bad input throws and names the field.
  model::StaticLoadCase bad;
  bad.gravity_m_s2 = -1;
  EXPECT_THROW(StaticEquilibrium(pp, bad), InputError);
}

// A two-segment driveline, massless, on three stiff bearings carried by a cantilever boom
// (non-rotating, clamped at x = 0). The shafts are unloaded, so they follow the chords between
// the bearing points exactly: delta_A = chord_1, xi_B = chord_2 - chord_1,
// gamma_C = boom tip slope - chord_2, and c_P = angle_P / theta with theta the boom tip slope
// (their sum).
struct BoomDriveline {
  double L = 6.0, m_tail = 40.0, d_tail = 0.4;
  model::BeamSection boom;
  model::RotorModel model;
  BoomDriveline() {
    boom = SolidSteel(0.3);
    boom.area_moment_y_m4 = 0.5 * boom.area_moment_m4;  // stiffer vertically (Eq. A.8)
    model::BeamSection shaft = SolidSteel(0.1);
    shaft.density_kg_m3 = 0;
    model::RotorSpec spec;
    spec.segments.push_back({"boom", 0.0, L, boom, 6, false, 0, 0});
    spec.segments.push_back({"shaft 1", 0.0, L / 2, shaft, 2, true, 0, 0});
    spec.segments.push_back({"shaft 2", L / 2, L / 2, shaft, 2, true, 0, 0});
    model::CouplingSpec b;
    b.from_segment = 1;
    b.to_segment = 2;
    b.kind = model::CouplingKind::kPinned;
    spec.couplings.push_back(b);
    auto bearing = [&](int seg, double x) {
      model::BearingSpec br;
      br.at = {seg, x};
      br.stiffness_N_m = 1e10 * Eigen::Matrix2d::Identity();
      br.mount.to_ground = false;
      br.mount.at = {0, x};
      spec.bearings.push_back(br);
    };
    bearing(1, 0.0);
    bearing(1, L / 2);
    bearing(2, L);
    spec.constraints.push_back(
        {{0, 0.0}, std::vector<Dof>(model::kAllDofs.begin(), model::kAllDofs.end())});
    // Tail mass at the tip with its CoM d_tail beyond it: gravity gives m g and m g d_tail.
    model::LumpedMassSpec tail;
    tail.at = {0, L};
    tail.mass_kg = m_tail;
    tail.offset_m = {d_tail, 0, 0};
    spec.lumped_masses.push_back(tail);
    model::BuildOptions o;
    o.element.theory = BeamTheory::kEulerBernoulli;
    model = model::BuildRotorModel(spec, o);
  }
  std::vector<AngleObservation> Joints() const {
    return {SlopeAngle(model, {1, 0.0}, "A"), CouplingAngle(model, 0, "B"),
            RelativeSlopeAngle(model, {2, L}, {0, L}, "C")};
  }
};

TEST(Misalignment, BoomDeflectionGivesClosedFormInfluenceCoefficients) {
  const BoomDriveline d;
  const double L = d.L, EIz = d.boom.youngs_modulus_Pa * d.boom.area_moment_m4;
  const double EIy = 0.5 * EIz, q = d.boom.density_kg_m3 * d.boom.area_m2 * kG;
  // Case 0: tail-rotor thrust at the tip along +z (horizontal plane). Case 1: gravity along -y
  // with a tail mass at the tip whose CoM is 0.4 m beyond it (force m g and moment).
  const double thrust = 2000.0, m_tail = d.m_tail, d_tail = d.d_tail;
  model::StaticLoadCase tr;
  tr.name = "tail rotor thrust";
  tr.point_loads.push_back({{0, L}, {0, 0, thrust}, {0, 0, 0}});
  model::StaticLoadCase grav;
  grav.name = "gravity + tail mass";
  grav.gravity_direction = {0, -1, 0};

  const MisalignmentSensitivity s = ComputeMisalignmentSensitivity(d.model, {tr, grav}, d.Joints());
  ASSERT_EQ(s.status, Status::kSuccess) << s.message;

  // Closed-form boom deflections (Euler-Bernoulli cantilever).
  auto y_tip = [&](double x, double P, double EI) { return P * x * x * (3 * L - x) / (6 * EI); };
  auto s_tip = [&](double x, double P, double EI) { return P * x * (2 * L - x) / (2 * EI); };
  auto y_q = [&](double x, double w, double EI) {
    return w * x * x * (6 * L * L - 4 * L * x + x * x) / (24 * EI);
  };
  auto s_q = [&](double x, double w, double EI) {
    return w * x * (3 * L * L - 3 * L * x + x * x) / (6 * EI);
  };
  auto y_m = [&](double x, double M, double EI) { return M * x * x / (2 * EI); };
  auto s_m = [&](double x, double M, double EI) { return M * x / EI; };
  auto joints = [&](auto y, auto slope) {
    const double c1 = y(L / 2) / (L / 2), c2 = (y(L) - y(L / 2)) / (L / 2);
    return Eigen::Vector3d(c1, c2 - c1, slope(L) - c2);
  };
  const Eigen::Vector3d w_thrust = joints([&](double x) { return y_tip(x, thrust, EIy); },
                                          [&](double x) { return s_tip(x, thrust, EIy); });
  const double P = -m_tail * kG, M = -m_tail * kG * d_tail;
  const Eigen::Vector3d v_grav =
      joints([&](double x) { return y_q(x, -q, EIz) + y_tip(x, P, EIz) + y_m(x, M, EIz); },
             [&](double x) { return s_q(x, -q, EIz) + s_tip(x, P, EIz) + s_m(x, M, EIz); });

  constexpr double kTol = 1e-8;  // nodally exact EB, stiff but unloaded bearings
  const double e_w = (s.w_rad.col(0) - w_thrust).cwiseAbs().maxCoeff() / w_thrust.norm();
  const double e_v = (s.v_rad.col(1) - v_grav).cwiseAbs().maxCoeff() / v_grav.norm();
  EXPECT_LT(e_w, kTol);
  EXPECT_LT(e_v, kTol);
  EXPECT_LT(s.v_rad.col(0).norm(), 1e-12 * w_thrust.norm());  // thrust: no vertical angles
  Report("boom_joint_angles_worst_rel_error", std::max(e_w, e_v));

  // Coefficients of the combined flight condition: c = angle / theta with theta = tip slope.
  const MisalignmentInfluence c = InfluenceCoefficients(s, Eigen::Vector2d(1.0, 1.0));
  ASSERT_TRUE(c.IsValid(nullptr));
  const double theta_w = w_thrust.sum(), theta_v = v_grav.sum();
  EXPECT_NEAR(theta_w, s_tip(L, thrust, EIy), 1e-12 * std::abs(theta_w));
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(c.c_w[j], w_thrust(j) / theta_w, kTol);
    EXPECT_NEAR(c.c_v[j], v_grav(j) / theta_v, kTol);
  }
  EXPECT_NEAR(c.c_v[0] + c.c_v[1] + c.c_v[2], 1.0, 1e-12);  // theta is their sum
  double worst_c = 0;
  for (int j = 0; j < 3; ++j) {
    worst_c = std::max({worst_c, std::abs(c.c_w[j] - w_thrust(j) / theta_w),
                        std::abs(c.c_v[j] - v_grav(j) / theta_v)});
  }
  Report("influence_coefficients_worst_abs_error", worst_c);
  // Linear: doubling the amplitude leaves c unchanged.
  const MisalignmentInfluence c2 = InfluenceCoefficients(s, Eigen::Vector2d(2.0, 2.0));
  EXPECT_NEAR(c2.c_w[1], c.c_w[1], 1e-14);

  // The given path (Table 4.3) produces the same struct; both feed the same downstream call.
  const MisalignmentInfluence table{
      {"A", "B", "C"}, {0.748, 0.498, 0.249}, {0.735, 0.458, 0.231}, "thesis Table 4.3"};
  ASSERT_TRUE(table.IsValid(nullptr));
  const auto angles = table.JointMisalignments(0.01, -0.02);
  EXPECT_DOUBLE_EQ(angles[1].x(), 0.498 * 0.01);
  EXPECT_DOUBLE_EQ(angles[2].y(), 0.231 * -0.02);
  const auto computed = c.JointMisalignments(theta_v, theta_w);
  EXPECT_NEAR(computed[2].y(), w_thrust(2), 1e-12);
}

TEST(Misalignment, ExplicitOverallAngleAndFailures) {
  const BoomDriveline d;
  model::StaticLoadCase tr;
  tr.point_loads.push_back({{0, d.L}, {0, 0, 1000.0}, {0, 0, 0}});
  // Overall angle given explicitly (the boom tip slope): same coefficients as the sum.
  const AngleObservation tip = SlopeAngle(d.model, {0, d.L}, "boom tip");
  const auto s1 = ComputeMisalignmentSensitivity(d.model, {tr}, d.Joints(), tip);
  const auto s2 = ComputeMisalignmentSensitivity(d.model, {tr}, d.Joints());
  ASSERT_EQ(s1.status, Status::kSuccess);
  const MisalignmentInfluence c1 = InfluenceCoefficients(s1, 0), c2 = InfluenceCoefficients(s2, 0);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(c1.c_w[j], c2.c_w[j], 1e-9);
  // No vertical load: the v-plane coefficients are zero and the source says so.
  EXPECT_EQ(c1.c_v, std::vector<double>(3, 0.0));
  EXPECT_NE(c1.source.find("no overall misalignment"), std::string::npos) << c1.source;
  // A load case along the free axial float of the shafts fails, naming the case.
  model::StaticLoadCase pull;
  pull.name = "axial pull";
  pull.point_loads.push_back({{1, 0.0}, {10.0, 0, 0}, {0, 0, 0}});
  const auto bad = ComputeMisalignmentSensitivity(d.model, {tr, pull}, d.Joints());
  EXPECT_EQ(bad.status, Status::kFailure);
  EXPECT_NE(bad.message.find("axial pull"), std::string::npos) << bad.message;
  EXPECT_THROW(InfluenceCoefficients(bad, 0), InputError);
  const MisalignmentInfluence uneven{{}, {1.0, 2.0}, {1.0}, ""};
  std::string error;
  EXPECT_FALSE(uneven.IsValid(&error));
  EXPECT_NE(error.find("c_w"), std::string::npos);
}

}  // namespace
}  // namespace design::analysis
