// `[static]`: load cases and misalignment influence coefficients, computed from static solves
// (checked against Euler-Bernoulli closed forms for the end slopes of a simply supported beam)
// or given directly (Table 4.3), into the same analysis::MisalignmentInfluence.

#include "design/study/static_input.h"

#include <gtest/gtest.h>

#include <cmath>

#include "study/expect_rejected.h"

namespace design::study {
namespace {

constexpr double kE = 200e9, kRho = 7800, kD = 0.05, kL = 1.0, kG = 9.80665;

std::string Beam(const std::string& extra) {
  return R"([driveline]
element = "euler_bernoulli"
[[driveline.materials]]
name = "steel"
density_kg_m3 = 7800
youngs_modulus_GPa = 200
shear_modulus_GPa = 80
[[driveline.segments]]
name = "beam"
start_m = 0.0
length_m = 1.0
outer_diameter_m = 0.05
material = "steel"
elements = 8
[[driveline.constraints]]
segment = "beam"
x_m = 0.0
dofs = ["axial", "lateral_y", "lateral_z", "torsion"]
[[driveline.constraints]]
segment = "beam"
x_m = 1.0
dofs = ["lateral_y", "lateral_z"]
)" + extra;
}

using testing::ExpectRejected;

const std::string kJoints = R"(
[[static.influence.joints]]
name = "A"
type = "slope"
segment = "beam"
x_m = 0.0
[[static.influence.joints]]
name = "C"
type = "slope"
segment = "beam"
x_m = 1.0
shaft_side = "input"
)";

TEST(StaticInput, ComputedInfluenceMatchesSimplySupportedClosedForms) {
  // Case 1: 1 g along -y. Case 2: 1000 N along -y at a = 0.25 m. Combined 1 : 2.
  const auto in = StudyInput::Parse(Beam(R"(
[static]
[[static.load_cases]]
name = "gravity"
gravity_direction = [0, -2, 0]
[[static.load_cases]]
name = "point"
[[static.load_cases.point_loads]]
segment = "beam"
x_m = 0.25
force_N = [0, -1000, 0]
[static.influence]
amplitudes = [1, 2]
)" + kJoints),
                                    "beam.toml");
  DrivelineInput d = ReadDriveline(in.Root().Subtable("driveline"));
  const StaticInput s = ReadStatic(in.Root(), &d);
  in.CheckAllKnown();
  ASSERT_TRUE(s.present && s.influence.present && !s.influence.given);
  ASSERT_EQ(s.load_cases.size(), 2u);
  EXPECT_NEAR(s.load_cases[0].gravity_direction.y(), -1.0, 1e-15);  // normalised
  const model::RotorModel m = model::BuildRotorModel(d.spec, d.build);
  const analysis::MisalignmentInfluence c = ResolveInfluence(m, s);
  // Euler-Bernoulli, simply supported: uniform q gives end slopes -/+ q L^3 / (24 EI); a point
  // load P at a (b = L - a) gives theta_0 = -P b (L^2 - b^2) / (6 L EI) and
  // theta_L = +P a (L^2 - a^2) / (6 L EI) (v positive along +y, loads along -y).
  const double EI = kE * M_PI * std::pow(kD, 4) / 64;
  const double q = kRho * M_PI * kD * kD / 4 * kG;
  const double a = 0.25, b = kL - a, P = 1000;
  const double th0 =
      -q * std::pow(kL, 3) / (24 * EI) - 2 * P * b * (kL * kL - b * b) / (6 * kL * EI);
  const double thL =
      q * std::pow(kL, 3) / (24 * EI) + 2 * P * a * (kL * kL - a * a) / (6 * kL * EI);
  const double jointA = th0, jointC = -thL;  // C: the shaft is the joint's input side
  const double overall = jointA + jointC;
  ASSERT_EQ(c.c_v.size(), 2u);
  // Hermite elements are nodally exact for polynomial loads in statics: tight tolerance.
  constexpr double kTol = 1e-9;
  EXPECT_NEAR(c.c_v[0], jointA / overall, kTol);
  EXPECT_NEAR(c.c_v[1], jointC / overall, kTol);
  std::cout << "[ achieved ] c_A error " << std::abs(c.c_v[0] - jointA / overall) << ", c_C error "
            << std::abs(c.c_v[1] - jointC / overall) << "\n";
  // No load in the x-z plane: zero coefficients, said in the source.
  EXPECT_EQ(c.c_w[0], 0.0);
  EXPECT_EQ(c.joints, (std::vector<std::string>{"A", "C"}));
}

TEST(StaticInput, GivenCoefficientsPassThroughUnchanged) {
  const auto in = StudyInput::Parse(Beam(R"(
[static]
[static.influence]
joints = ["A", "B", "C"]
c_v = [0.748, 0.498, 0.249]
c_w = [0.735, 0.458, 0.231]
source = "thesis Table 4.3"
)"),
                                    "given.toml");
  DrivelineInput d = ReadDriveline(in.Root().Subtable("driveline"));
  const StaticInput s = ReadStatic(in.Root(), &d);
  in.CheckAllKnown();
  const model::RotorModel m = model::BuildRotorModel(d.spec, d.build);
  const analysis::MisalignmentInfluence c = ResolveInfluence(m, s);
  EXPECT_EQ(c.c_v, (std::vector<double>{0.748, 0.498, 0.249}));
  EXPECT_EQ(c.c_w, (std::vector<double>{0.735, 0.458, 0.231}));
  EXPECT_EQ(c.source, "thesis Table 4.3");
  const auto j = c.JointMisalignments(0.1, 0.2);
  EXPECT_DOUBLE_EQ(j[1].x(), 0.0498);
  EXPECT_DOUBLE_EQ(j[1].y(), 0.0916);
}

TEST(StaticInput, Rejections) {
  auto read = [](const std::string& extra) {
    const auto in = StudyInput::Parse(Beam(extra), "bad.toml");
    DrivelineInput d = ReadDriveline(in.Root().Subtable("driveline"));
    ReadStatic(in.Root(), &d);
  };
  ExpectRejected([&] { read("[static]\n[static.influence]\nc_v = [1, 2]\nc_w = [1]\n"); },
                 {"static.influence.c_w", "allowed 2 to 2"});
  ExpectRejected(
      [&] {
        read(
            "[static]\n[[static.load_cases]]\nname = \"g\"\ngravity_direction = [0, -1, 0]\n"
            "[static.influence]\nload_case = \"wind\"\n" +
            kJoints);
      },
      {"static.influence.load_case", "g"});
  ExpectRejected([&] { read("[static]\n[[static.load_cases]]\nname = \"empty\"\n"); },
                 {"static.load_cases[0].name", "no load"});
  ExpectRejected(
      [&] {
        read("[static]\n[[static.load_cases]]\nname = \"g\"\ngravity_direction = [0, 0, 0]\n");
      },
      {"gravity_direction", "zero vector"});
  ExpectRejected(
      [&] {
        read(
            "[static]\n[[static.load_cases]]\nname = \"line\"\n"
            "[[static.load_cases.line_loads]]\nsegment = \"beam\"\nstart_m = 0.5\nend_m = 1.5\n"
            "start_N_m = [0, -1, 0]\n");
      },
      {"end_m", "[0, 1]"});
}

}  // namespace
}  // namespace design::study
