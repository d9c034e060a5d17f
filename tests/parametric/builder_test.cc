// The parametric builder end to end: a ply angle moves E* and G* as a hand CLT calculation
// predicts and the first bending and torsion frequencies as the beam and shaft formulas predict;
// a moved AMB moves its node and its modal participation; bad variables are refused with the
// variable, the field and the allowed range.

#include <gtest/gtest.h>

#include <cmath>

#include "design/analysis/modes.h"
#include "design/core/error.h"
#include "design/material/reference_data.h"
#include "design/parametric/design_variables.h"
#include "design/parametric/evaluators.h"

namespace design::parametric {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
// FE discretisation of 24 Euler-Bernoulli elements against the continuum (first modes): the
// consistent-mass torsion error is (k h)^2 / 24 = 1.8e-4 for the quarter wave, bending far less.
constexpr double kFeTolerance = 5e-4;
// Ratios of frequencies of one mesh: only E (or G) changes, so the ratio is exact to round-off.
constexpr double kRatioTolerance = 1e-10;
// Hand CLT vs the library's: algebraically identical, round-off only.
constexpr double kCltTolerance = 1e-12;

constexpr double kLength = 6.667, kOuterDiameter = 0.1143;

// The Table 5.1 wall with the +/-45 pair at +/-theta: [theta, -theta, -90, 90].
material::ShaftMaterial FmcMaterial() {
  material::ShaftMaterial m;
  m.name = "FMC";
  m.layup = material::reference::FmcLayup();
  return m;
}

// One FMC tube, clamped at both ends in bending, torsion held at x = 0 only (thesis Fig. 5.1).
Design FmcTube(model::BeamTheory theory = model::BeamTheory::kEulerBernoulli) {
  Design d;
  Driveline& dl = d.driveline;
  dl.build.element.theory = theory;
  dl.materials.push_back(FmcMaterial());
  model::SegmentSpec s;
  s.name = "tube";
  s.length_m = kLength;
  s.num_elements = 24;
  dl.structure.segments.push_back(s);
  dl.walls.push_back({0, kOuterDiameter, 0.0});
  using model::Dof;
  dl.structure.constraints.push_back({{0, 0.0},
                                      {Dof::kAxial, Dof::kLateralY, Dof::kLateralZ, Dof::kTorsion,
                                       Dof::kRotationY, Dof::kRotationZ}});
  dl.structure.constraints.push_back(
      {{0, kLength}, {Dof::kLateralY, Dof::kLateralZ, Dof::kRotationY, Dof::kRotationZ}});
  dl.controller.pid.kp_A_m = 25000;
  dl.controller.pid.kd_A_s_m = 292;
  return d;
}

// Hand CLT of [theta, -theta, -90, 90] in equal plies, membrane: Q-bar by the explicit
// trigonometric forms (Jones 1975 Eq. 2.85), A = t/4 sum Q-bar; E* = (A11 A22 - A12^2)/(t A22),
// G* = A66 / t (A16 = A26 = 0: the layup is balanced).
struct HandModuli {
  double E, G;
};
HandModuli HandClt(double theta) {
  const double e1 = 115e9, e2 = 0.275e9, g12 = 0.250e9, nu12 = 0.38;
  const double den = 1 - nu12 * nu12 * e2 / e1;
  const double q11 = e1 / den, q22 = e2 / den, q12 = nu12 * e2 / den, q66 = g12;
  const double c = std::cos(theta), s = std::sin(theta);
  const double c2 = c * c, s2 = s * s;
  // Q-bar of +theta (and of -theta: the 11, 22, 12, 66 terms are even in theta).
  const double b11 = q11 * c2 * c2 + 2 * (q12 + 2 * q66) * s2 * c2 + q22 * s2 * s2;
  const double b22 = q11 * s2 * s2 + 2 * (q12 + 2 * q66) * s2 * c2 + q22 * c2 * c2;
  const double b12 = (q11 + q22 - 4 * q66) * s2 * c2 + q12 * (s2 * s2 + c2 * c2);
  const double b66 = (q11 + q22 - 2 * q12 - 2 * q66) * s2 * c2 + q66 * (s2 * s2 + c2 * c2);
  // Two plies of +/-theta and two hoop plies (Q-bar(90): 11 <-> 22 swapped).
  const double a11 = 0.5 * (b11 + q22), a22 = 0.5 * (b22 + q11);
  const double a12 = 0.5 * (b12 + q12), a66 = 0.5 * (b66 + q66);  // per unit thickness
  return {(a11 * a22 - a12 * a12) / a22, a66};
}

// Clamped-clamped Euler-Bernoulli beam, first mode: beta L = 4.730040745.
double ClampedClampedHz(double E, double I, double rho, double A) {
  const double bl = 4.730040744862704;
  return bl * bl / (kLength * kLength) * std::sqrt(E * I / (rho * A)) / (2 * kPi);
}
// Fixed-free shaft in torsion, first mode: omega = (pi / 2L) sqrt(G / rho).
double FixedFreeTorsionHz(double G, double rho) {
  return kPi / (2 * kLength) * std::sqrt(G / rho) / (2 * kPi);
}

TEST(ParametricBuilder, PlyAngleMovesModuliAndFrequenciesAsHandCalculationsPredict) {
  const Design base = FmcTube();
  const std::vector<DesignVariable> vars = {
      {"theta", VariableKind::kPlyAngle, "FMC", {0, 1}, 10 * kDeg, 80 * kDeg}};
  CheckVariables(base, vars);
  EXPECT_DOUBLE_EQ(BaselineValue(base, vars[0]), 45 * kDeg);
  const EvaluatorRegistry registry = BuiltinEvaluators();
  const EvaluatorSettings settings;

  const double t = 4 * 0.772e-3, rho = 1650;
  const double ro = kOuterDiameter / 2, ri = ro - t;
  const double A = kPi * (ro * ro - ri * ri), I = kPi / 4 * (std::pow(ro, 4) - std::pow(ri, 4));
  double f_bend_prev = 0, f_tors_prev = 0, E_prev = 0, G_prev = 0;
  for (double deg : {30.0, 45.0, 60.0}) {
    SCOPED_TRACE(deg);
    const Design d = ApplyDesign(base, vars, {deg * kDeg});
    const auto& plies = d.driveline.materials[0].layup.plies;
    EXPECT_DOUBLE_EQ(plies[0].angle_rad, deg * kDeg);
    EXPECT_DOUBLE_EQ(plies[1].angle_rad, -deg * kDeg);  // the pair keeps its signs
    EXPECT_DOUBLE_EQ(plies[2].angle_rad, -90 * kDeg);   // untouched plies keep theirs

    const material::ShaftMaterialState st =
        material::EvaluateShaftMaterial(d.driveline.materials[0]);
    const HandModuli hand = HandClt(deg * kDeg);
    EXPECT_NEAR(st.youngs_modulus_Pa / hand.E, 1.0, kCltTolerance);
    EXPECT_NEAR(st.shear_modulus_Pa / hand.G, 1.0, kCltTolerance);

    const EvaluatorValue fb = registry.Get("first_bending_frequency_Hz").evaluate(d, settings);
    const EvaluatorValue ft = registry.Get("first_torsion_frequency_Hz").evaluate(d, settings);
    ASSERT_TRUE(fb.ok) << fb.message;
    ASSERT_TRUE(ft.ok) << ft.message;
    const double fb_hand = ClampedClampedHz(hand.E, I, rho, A);
    const double ft_hand = FixedFreeTorsionHz(hand.G, rho);
    std::cout << "[ achieved ] theta " << deg << ": E* " << hand.E / 1e9 << " GPa, G* "
              << hand.G / 1e9 << " GPa; bending " << fb.value << " Hz vs " << fb_hand << " ("
              << (fb.value / fb_hand - 1) << "), torsion " << ft.value << " Hz vs " << ft_hand
              << " (" << (ft.value / ft_hand - 1) << ")\n";
    EXPECT_NEAR(fb.value / fb_hand, 1.0, kFeTolerance);
    EXPECT_NEAR(ft.value / ft_hand, 1.0, kFeTolerance);
    if (E_prev > 0) {
      // Same mesh, same density: f scales exactly as sqrt(E) in bending and sqrt(G) in torsion.
      EXPECT_NEAR(fb.value / f_bend_prev, std::sqrt(hand.E / E_prev), kRatioTolerance);
      EXPECT_NEAR(ft.value / f_tors_prev, std::sqrt(hand.G / G_prev), kRatioTolerance);
    }
    f_bend_prev = fb.value;
    f_tors_prev = ft.value;
    E_prev = hand.E;
    G_prev = hand.G;
  }
}

TEST(ParametricBuilder, TemperatureReachesTheSectionThroughTheLaminate) {
  Design d = FmcTube();
  d.driveline.materials[0].sensitivity = material::reference::FmcTemperatureSensitivity();
  const double dT = 100.0 * 5 / 9;  // +100 degF
  const model::RotorSpec nominal = StructureAt(d.driveline, 0.0, false);
  const model::RotorSpec hot = StructureAt(d.driveline, dT, false);
  const auto& s0 = nominal.segments[0].section;
  const auto& s1 = hot.segments[0].section;
  // Eq. 5.3 with Table 5.2: -0.0625 %/degF, -2e-3 %/degF, +0.125 %/degF over 100 degF.
  EXPECT_NEAR(s1.youngs_modulus_Pa / s0.youngs_modulus_Pa, 1 - 0.0625, 1e-12);
  EXPECT_NEAR(s1.shear_modulus_Pa / s0.shear_modulus_Pa, 1 - 0.002, 1e-12);
  EXPECT_NEAR(s1.structural_damping_s / s0.structural_damping_s, 1 + 0.125, 1e-12);
  EXPECT_EQ(s1.area_m2, s0.area_m2);
}

TEST(ParametricBuilder, PlyThicknessAndCountChangeTheWallAndTheMass) {
  const Design base = FmcTube();
  const std::vector<DesignVariable> vars = {
      {"t_hoop", VariableKind::kPlyThickness, "FMC", {2, 3}, 0.2e-3, 2e-3},
      {"n_helical", VariableKind::kPlyCount, "FMC", {0, 1}, 1, 3}};
  CheckVariables(base, vars);
  const Design d = ApplyDesign(base, vars, {0.5e-3, 2});
  const auto& plies = d.driveline.materials[0].layup.plies;
  ASSERT_EQ(plies.size(), 6u);  // [45, -45, 45, -45, -90, 90]
  EXPECT_DOUBLE_EQ(plies[2].angle_rad, 45 * kDeg);
  EXPECT_DOUBLE_EQ(plies[5].thickness_m, 0.5e-3);
  const double t = 4 * 0.772e-3 + 2 * 0.5e-3;
  const double ro = kOuterDiameter / 2, ri = ro - t;
  EXPECT_NEAR(ShaftMass(d.driveline), 1650 * kPi * (ro * ro - ri * ri) * kLength, 1e-9);
  const optimize::DesignSpace space = MakeDesignSpace(base, vars);
  EXPECT_EQ(space.continuous.size(), 1u);
  ASSERT_EQ(space.discrete.size(), 1u);
  EXPECT_EQ(space.discrete[0].values.size(), 3u);
}

// AMBs without rotor mass on the bare tube: the placement row picks the node at the new
// position, and the first mode's participation there follows the clamped-clamped shape.
TEST(ParametricBuilder, MovingAnAmbMovesItsNodeAndItsModalParticipation) {
  Design base = FmcTube();
  robust::AmbSite amb;
  amb.name = "AMB2";
  amb.at = {0, kLength / 2};
  amb.amb.rotor_mass_kg = 0;
  amb.amb.sensor_offset_m = 0;
  base.driveline.ambs.push_back(amb);
  base.driveline.structure.extra_stations.push_back({0, kLength / 2});  // the reference plane
  const std::vector<DesignVariable> vars = {
      {"x2", VariableKind::kAmbPosition, "AMB2", {}, 1.0, kLength - 1.0}};
  CheckVariables(base, vars);

  auto participation = [](const Design& d) {
    const model::RotorModel m =
        model::BuildRotorModel(StructureAt(d.driveline, 0.0, true), d.driveline.build);
    const analysis::UndampedModesResult modes = analysis::UndampedModes(m);
    const auto placement = robust::PlaceAmbs(m, d.driveline.ambs);
    // First lateral-y mode: the largest |v| at the AMB among the first pair.
    double best = 0;
    for (int k = 0; k < 2; ++k) {
      const Eigen::VectorXd phi = modes.shapes.col(k);
      // Normalise by the mid-span value so the ratio is a shape property.
      const double mid = m.DofRow(model::Station{0, kLength / 2}, model::Dof::kLateralY).dot(phi);
      if (std::abs(mid) < 1e-12) continue;
      best = (placement[0].actuator_rows.row(0) * phi)(0) / mid;
    }
    return std::pair<double, const model::RotorModel>(best, m);
  };
  const double x_new = 2.0;
  const Design moved = ApplyDesign(base, vars, {x_new});
  const auto [p_mid, m_mid] = participation(base);
  const auto [p_new, m_new] = participation(moved);
  EXPECT_NO_THROW((void)m_new.FindNode({0, x_new}));
  EXPECT_THROW((void)m_mid.FindNode({0, x_new}), InputError);  // the mesh moved with the AMB
  // Clamped-clamped first mode: phi(x) = cosh bx - cos bx - s (sinh bx - sin bx).
  const double b = 4.730040744862704 / kLength;
  const double sig = (std::cosh(b * kLength) - std::cos(b * kLength)) /
                     (std::sinh(b * kLength) - std::sin(b * kLength));
  auto phi = [&](double x) {
    return std::cosh(b * x) - std::cos(b * x) - sig * (std::sinh(b * x) - std::sin(b * x));
  };
  EXPECT_NEAR(p_mid, 1.0, 1e-12);
  EXPECT_NEAR(p_new, phi(x_new) / phi(kLength / 2), 1e-4);
}

TEST(ParametricBuilder, BadVariablesAreRefusedBeforeComputing) {
  Design base = FmcTube();
  robust::AmbSite amb;
  amb.name = "AMB1";
  amb.at = {0, 1.5};
  base.driveline.ambs.push_back(amb);
  auto refused = [&](const DesignVariable& v, const std::string& expect) {
    try {
      CheckVariables(base, {v});
      ADD_FAILURE() << "accepted: " << v.name;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("\"" + v.name + "\""), std::string::npos) << m;
      EXPECT_NE(m.find(expect), std::string::npos) << m;
    }
  };
  refused({"a", VariableKind::kPlyAngle, "steel", {0}, 0.1, 1.0}, "not a material");
  refused({"b", VariableKind::kPlyAngle, "FMC", {7}, 0.1, 1.0}, "outside the layup");
  // A target of 3000 characters is echoed cut to 60 bytes and its length (the long fuzz's 5 kB
  // refusal).
  try {
    CheckVariables(base, {{"g", VariableKind::kPlyAngle, std::string(3000, 'z'), {0}, 0.1, 1.0}});
    ADD_FAILURE() << "accepted a target no material has";
  } catch (const InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u) << e.what();
    EXPECT_NE(std::string(e.what()).find("(3000 bytes)"), std::string::npos) << e.what();
  }
  refused({"c", VariableKind::kPlyAngle, "FMC", {0}, 0.1, 2.0}, "allowed [0, pi/2]");
  refused({"d", VariableKind::kPlyThickness, "FMC", {0}, -1e-3, 1e-3}, "allowed (0, inf)");
  refused({"e", VariableKind::kPlyCount, "FMC", {0, 1}, 0, 3}, "a ply count of 0");
  refused({"f", VariableKind::kAmbPosition, "AMB1", {}, 0.05, 2.0}, "joint or support");
  refused({"g", VariableKind::kAmbPosition, "AMB1", {}, 2.0, 7.0}, "off its segment");
  refused({"h", VariableKind::kAmbPosition, "AMB9", {}, 1.0, 2.0}, "not an AMB");
  refused({"i", VariableKind::kProportionalGain, "", {}, 1e3, 2e4}, "outside the bounds");
  refused({"j", VariableKind::kProportionalGain, "AMB9", {}, 1e3, 1e5}, "not an AMB");
  refused({"j2", VariableKind::kAvcEffortWeight, "AMB1", {}, 0.0, 1e-9}, "shared");
  refused({"k", VariableKind::kWallThickness, "tube", {}, 1e-3, 5e-3}, "laminated");
  // Values outside the bounds are refused at apply time too: nothing is clipped.
  const std::vector<DesignVariable> ok = {
      {"kp", VariableKind::kProportionalGain, "", {}, 1e3, 1e5}};
  EXPECT_THROW(ApplyDesign(base, ok, {2e5}), InputError);
}

TEST(ParametricBuilder, AmbPlacementClearanceCountsJointsAndNeighbours) {
  Design base = FmcTube();
  for (double x : {1.0, 1.5, 5.0}) {
    robust::AmbSite a;
    a.name = "A" + std::to_string(x);
    a.at = {0, x};
    base.driveline.ambs.push_back(a);
  }
  PlacementLimits limits;
  limits.min_joint_clearance_m = 0.1;
  limits.min_amb_spacing_m = 0.2;
  // Nearest joint: 1.0 from x = 0 (0.9 clearance); nearest pair: 0.5 apart (0.3 clearance).
  EXPECT_NEAR(AmbPlacementClearance(base.driveline, limits), 0.3, 1e-12);
  limits.min_amb_spacing_m = 0.8;
  EXPECT_NEAR(AmbPlacementClearance(base.driveline, limits), -0.3, 1e-12);
}

TEST(ParametricBuilder, BucklingSafetyFactorIsTheLaminatesOwnAtTheDesignTorque) {
  const Design d = FmcTube();
  EvaluatorSettings s;
  s.design_torque_N_m = 488;
  const EvaluatorValue v =
      BuiltinEvaluators().Get("torsional_buckling_safety_factor").evaluate(d, s);
  ASSERT_TRUE(v.ok) << v.message;
  // Independent: the laminate study's governing torque for the same tube (section library).
  section::TorsionalBucklingOptions o;
  o.length_m = kLength;
  o.long_tube = section::LongTubeFormula::kLowerOfBoth;
  const material::Layup layup = material::reference::FmcLayup();
  const auto r = section::TorsionalBuckling(
      section::TubeSection{kOuterDiameter, layup.Thickness()},
      section::LaminatedWall(material::ComputeLaminateStiffness(layup)), o);
  EXPECT_DOUBLE_EQ(v.value, r.critical_Nm / 488);
  // Halving the torque doubles the factor.
  s.design_torque_N_m = 244;
  EXPECT_DOUBLE_EQ(BuiltinEvaluators().Get("torsional_buckling_safety_factor").evaluate(d, s).value,
                   2 * r.critical_Nm / 488);
}

// A segment-length variable on the first of two tubes in series: the second tube, its AMB, its
// far support and a disk at the joint end move by the change; a disk inside the first tube stays.
TEST(ParametricBuilder, SegmentLengthMovesWhatLiesBeyondItsEnd) {
  Design d;
  Driveline& dl = d.driveline;
  material::ShaftMaterial al;
  al.name = "Al";
  al.density_kg_m3 = 2800;
  al.youngs_modulus_Pa = 75e9;
  al.shear_modulus_Pa = 27e9;
  dl.materials = {al};
  for (int k = 0; k < 2; ++k) {
    model::SegmentSpec s;
    s.name = k == 0 ? "one" : "two";
    s.start_m = 2.0 * k;
    s.length_m = 2.0;
    s.num_elements = 8;
    dl.structure.segments.push_back(s);
    dl.walls.push_back({0, 0.1, 2e-3});
  }
  dl.structure.couplings.push_back({0, 1});
  dl.structure.constraints.push_back(
      {{0, 0.0},
       {model::Dof::kAxial, model::Dof::kLateralY, model::Dof::kLateralZ, model::Dof::kTorsion}});
  dl.structure.constraints.push_back({{1, 4.0}, {model::Dof::kLateralY, model::Dof::kLateralZ}});
  model::DiskSpec inside, at_end;
  inside.at = {0, 0.7};
  inside.mass_kg = 1;
  at_end.at = {0, 2.0};
  at_end.mass_kg = 1;
  dl.structure.disks = {inside, at_end};
  robust::AmbSite a;
  a.name = "AMB";
  a.at = {1, 3.0};
  dl.ambs = {a};
  const std::vector<DesignVariable> vars = {
      {"L1", VariableKind::kSegmentLength, "one", {}, 1.0, 3.0}};
  CheckVariables(d, vars);
  const Design moved = ApplyDesign(d, vars, {2.5});
  const model::RotorSpec& s = moved.driveline.structure;
  EXPECT_EQ(s.segments[0].length_m, 2.5);
  EXPECT_EQ(s.segments[1].start_m, 2.5);
  EXPECT_EQ(s.segments[1].length_m, 2.0);
  EXPECT_EQ(s.disks[0].at.x_m, 0.7);  // inside: stays
  EXPECT_EQ(s.disks[1].at.x_m, 2.5);  // on the far end: moves with it
  EXPECT_EQ(s.constraints[0].at.x_m, 0.0);
  EXPECT_EQ(s.constraints[1].at.x_m, 4.5);
  EXPECT_EQ(moved.driveline.ambs[0].at.x_m, 3.5);
  EXPECT_NO_THROW(StructureAt(moved.driveline, 0.0, true));  // a valid model
  // A lower bound that would leave the inside disk off the segment is refused.
  const std::vector<DesignVariable> too_short = {
      {"L1", VariableKind::kSegmentLength, "one", {}, 0.5, 3.0}};
  EXPECT_THROW(CheckVariables(d, too_short), InputError);
  // So is a length together with an AMB position.
  const std::vector<DesignVariable> with_amb = {
      {"L1", VariableKind::kSegmentLength, "one", {}, 1.0, 3.0},
      {"x", VariableKind::kAmbPosition, "AMB", {}, 2.8, 3.2}};
  EXPECT_THROW(CheckVariables(d, with_amb), InputError);
}

}  // namespace
}  // namespace design::parametric
