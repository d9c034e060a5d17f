// `[driveline]`: a key that must be a table is a table, and every refusal names file, line and
// key.

#include "design/study/driveline_input.h"

#include <gtest/gtest.h>

#include <string>

#include "study/expect_rejected.h"

namespace design::study {
namespace {

using testing::ExpectRejected;

// A one-segment shaft on one bearing whose body is `bearing` (line 16 on).
std::string OneBearing(const std::string& bearing) {
  return R"([driveline]
[[driveline.materials]]
name = "steel"
density_kg_m3 = 7800
youngs_modulus_GPa = 200
shear_modulus_GPa = 80
[[driveline.segments]]
name = "shaft"
start_m = 0.0
length_m = 2.0
outer_diameter_m = 0.05
material = "steel"
[[driveline.bearings]]
segment = "shaft"
x_m = 1.0
)" + bearing +
         "\n";
}

TEST(DrivelineInput, AnAmbPdThatIsNoTableIsRefusedNotDropped) {
  // Each used to validate, and the bearing became a zero-stiffness one (the AH-64 model's first
  // frequency fell from 80.4 Hz to 25.8 Hz).
  for (const char* value :
       {"nan", "1e308", "inf", "-inf", "\"\"", "[]", "[[1, 2], [3]]", "true", "7"}) {
    const auto in = StudyInput::Parse(OneBearing(std::string("amb_pd = ") + value), "b.toml");
    ExpectRejected([&] { ReadDriveline(in.Root().Subtable("driveline")); },
                   {"b.toml:16:1", "driveline.bearings[0].amb_pd", "expected a table"});
  }
}

TEST(DrivelineInput, AnAmbPdTableStillBuildsTheEquivalentBearing) {
  const auto in = StudyInput::Parse(
      OneBearing("amb_pd = { force_constant_N_m2_A2 = 9.1e-6, bias_current_A = 2.5, "
                 "gap_um = 500, kp_A_m = 15000, kd_A_s_m = 175 }"),
      "b.toml");
  const DrivelineInput d = ReadDriveline(in.Root().Subtable("driveline"));
  in.CheckAllKnown();
  ASSERT_EQ(d.spec.bearings.size(), 1u);
  // Thesis Eq. 2.72 by hand: k = 364 * 15000 - 1.82e6 = 3.64e6 N/m.
  EXPECT_NEAR(d.spec.bearings[0].stiffness_N_m(0, 0), 3.64e6, 1e-6);
}

}  // namespace
}  // namespace design::study

namespace design::study {
namespace {

// Lengths, diameters and masses beyond any driveline used to validate and fail only when run
// (a 9.2e18 m segment: "ModalReductionOptions.reference[0] names a fixed DOF").
TEST(DrivelineInput, LengthsDiametersAndMassesOutsidePhysicalRangesAreRefused) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string s = OneBearing("stiffness_N_m = 1e7");
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const std::pair<const char*, const char*> cases[] = {
      {"length_m = 2.0", "length_m = 9223372036854775807"},
      {"length_m = 2.0", "length_m = 1e-9"},
      {"outer_diameter_m = 0.05", "outer_diameter_m = 1e6"},
      {"start_m = 0.0", "start_m = 1e12"}};
  for (const auto& [from, to] : cases) {
    SCOPED_TRACE(to);
    const std::string key = std::string(to).substr(0, std::string(to).find(' '));
    const auto in = StudyInput::Parse(with(from, to), "r.toml");
    ExpectRejected([&] { ReadDriveline(in.Root().Subtable("driveline")); },
                   {"r.toml:", "driveline.segments[0]." + key, "out of range"});
  }
}

// A loss factor's reference frequency so low that xi = eta / (2 pi f) is inf was refused only by
// the material's own check, with no line (found by the long fuzz); it is refused at its key.
TEST(DrivelineInput, ALossFrequencyGivingAnInfiniteDampingIsRefusedAtItsLine) {
  for (const char* f : {"1e-320", "1e-9", "1e300"}) {
    SCOPED_TRACE(f);
    std::string s = OneBearing("stiffness_N_m = 1e7");
    s.replace(s.find("shear_modulus_GPa = 80"), 22,
              std::string("shear_modulus_GPa = 80\nloss_factor = 0.01\nloss_frequency_Hz = ") + f);
    const auto in = StudyInput::Parse(s, "loss.toml");
    ExpectRejected([&] { ReadDriveline(in.Root().Subtable("driveline")); },
                   {"loss.toml:8", "driveline.materials[0].loss_frequency_Hz", "out of range"});
  }
}

}  // namespace
}  // namespace design::study
