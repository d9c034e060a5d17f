// `[[driveline.ambs]]` and `[driveline.controller]`: values reach control::AmbOptions and
// control::AxisControllerOptions in SI, defaults are Table 4.2's, the AMB rotors and sensor planes
// reach the structural model, and every rejection names file, line, key and what is allowed.

#include "design/study/amb_input.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "design/control/amb.h"
#include "study/expect_rejected.h"

namespace design::study {
namespace {

// A one-segment shaft; `extra` is appended inside the document.
std::string Shaft(const std::string& extra) {
  return R"([driveline]
element = "rayleigh"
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
elements = 6
)" + extra;
}

const std::string kController = R"(
[driveline.controller]
kp_A_m = 15000
kd_A_s_m = 175
ki_A_m_s = 1000
)";

using testing::ExpectRejected;

TEST(AmbInput, ReadsEveryFieldInSI) {
  const auto in = StudyInput::Parse(Shaft(R"(
[[driveline.ambs]]
name = "rig AMB"
segment = "shaft"
x_m = 0.4
gap_um = 525
backup_gap_um = 225
bias_current_A = 1.0
saturation_current_A = 3.0
force_constant_N_m2_A2 = 2.104e-6
peak_force_N = 76
rms_force_N = 50
control_axis_angle_deg = 30
sensor_offset_mm = 21.5
rotor_mass_kg = 0.281
rotor_length_mm = 41.22
rotor_polar_inertia_kg_m2 = 4.3e-5
rotor_transverse_inertia_kg_m2 = 6.5e-5
coil_inductance_mH = 12.5
coil_resistance_ohm = 0.8
supply_voltage_V = 48
slew_rate_limit_A_per_ms = 2.5
control_power_limit_W = 120
[driveline.controller]
kp_A_m = 5000
kd_A_s_m = 4.0
ki_A_m_s = 1000
derivative_rolloff_Hz = 2000
delay = { sample_rate_Hz = 10000, pade_order = 3 }
low_pass = { corner_Hz = 800, damping_ratio = 0.707 }
lead_lag = { zero_Hz = 100, pole_Hz = 200 }
amplifier = { bandwidth_Hz = 550 }
)"),
                                    "rig.toml");
  const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"));
  in.CheckAllKnown();
  ASSERT_EQ(d.ambs.size(), 1u);
  const robust::AmbSite& s = d.ambs[0];
  constexpr double kTight = 1e-15;  // unit conversions are single products
  EXPECT_EQ(s.name, "rig AMB");
  EXPECT_EQ(s.at.segment, 0);
  EXPECT_DOUBLE_EQ(s.at.x_m, 0.4);
  EXPECT_NEAR(s.amb.gap_m, 525e-6, kTight);
  EXPECT_NEAR(s.amb.backup_gap_m, 225e-6, kTight);
  EXPECT_DOUBLE_EQ(s.amb.bias_current_A, 1.0);
  EXPECT_DOUBLE_EQ(s.amb.saturation_current_A, 3.0);
  EXPECT_DOUBLE_EQ(s.amb.force_constant_N_m2_A2, 2.104e-6);
  EXPECT_DOUBLE_EQ(s.amb.peak_force_N, 76);
  EXPECT_DOUBLE_EQ(s.amb.rms_force_N, 50);
  EXPECT_NEAR(s.amb.control_axis_angle_rad, M_PI / 6, kTight);
  EXPECT_NEAR(s.amb.sensor_offset_m, 21.5e-3, kTight);
  EXPECT_DOUBLE_EQ(s.amb.rotor_mass_kg, 0.281);
  EXPECT_NEAR(s.amb.rotor_length_m, 41.22e-3, kTight);
  EXPECT_DOUBLE_EQ(s.amb.rotor_polar_inertia_kg_m2, 4.3e-5);
  EXPECT_DOUBLE_EQ(s.amb.rotor_transverse_inertia_kg_m2, 6.5e-5);
  EXPECT_NEAR(s.amb.coil.inductance_H, 12.5e-3, kTight);
  EXPECT_DOUBLE_EQ(control::CoilInductance(s.amb), s.amb.coil.inductance_H);
  EXPECT_DOUBLE_EQ(s.amb.coil.resistance_ohm, 0.8);
  EXPECT_DOUBLE_EQ(s.amb.coil.supply_voltage_V, 48);
  EXPECT_NEAR(s.amb.coil.slew_rate_limit_A_s, 2500, 1e-12);
  EXPECT_DOUBLE_EQ(s.amb.coil.control_power_limit_W, 120);

  const control::AxisControllerOptions& c = d.controller;
  EXPECT_TRUE(d.has_controller);
  EXPECT_DOUBLE_EQ(c.pid.kp_A_m, 5000);
  EXPECT_DOUBLE_EQ(c.pid.kd_A_s_m, 4.0);
  EXPECT_DOUBLE_EQ(c.pid.ki_A_m_s, 1000);
  EXPECT_DOUBLE_EQ(c.pid.derivative_rolloff_hz, 2000);
  ASSERT_TRUE(c.delay && c.low_pass && c.lead_lag && c.amplifier);
  // 10 kHz with one sample of computation and the half sample of the zero-order hold.
  EXPECT_NEAR(c.delay->delay_s, 1.5e-4, kTight);
  EXPECT_EQ(c.delay->order, 3);
  EXPECT_DOUBLE_EQ(c.low_pass->natural_frequency_hz, 800);
  EXPECT_DOUBLE_EQ(c.low_pass->damping_ratio, 0.707);
  EXPECT_DOUBLE_EQ(c.lead_lag->zero_hz, 100);
  EXPECT_DOUBLE_EQ(c.lead_lag->pole_hz, 200);
  EXPECT_DOUBLE_EQ(c.amplifier->bandwidth_hz, 550);

  // The AMB rotor became a disk at the actuator plane; both planes are nodes of the model.
  ASSERT_EQ(d.driveline.spec.disks.size(), 1u);
  EXPECT_DOUBLE_EQ(d.driveline.spec.disks[0].mass_kg, 0.281);
  EXPECT_DOUBLE_EQ(d.driveline.spec.disks[0].at.x_m, 0.4);
  const model::RotorModel m = model::BuildRotorModel(d.driveline.spec, d.driveline.build);
  EXPECT_NO_THROW(m.FindNode({0, 0.4}));
  EXPECT_NO_THROW(m.FindNode({0, 0.4215}));
  const auto placements = robust::PlaceAmbs(m, d.ambs);
  ASSERT_EQ(placements.size(), 1u);
}

TEST(AmbInput, DefaultsAreTable42AndTheDelayMayBeGivenDirectly) {
  const auto in = StudyInput::Parse(Shaft(R"(
[[driveline.ambs]]
segment = "shaft"
x_m = 1.0
[[driveline.ambs]]
segment = "shaft"
x_m = 1.5
[driveline.controller]
kp_A_m = 15000
kd_A_s_m = 175
ki_A_m_s = 0
delay = { delay_s = 2e-4 }
)"),
                                    "defaults.toml");
  const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"));
  in.CheckAllKnown();
  ASSERT_EQ(d.ambs.size(), 2u);
  EXPECT_EQ(d.ambs[0].name, "AMB1");
  EXPECT_EQ(d.ambs[1].name, "AMB2");
  // Table 4.2 of the thesis, restated in PARAMETERS.md.
  const control::AmbOptions& a = d.ambs[1].amb;
  EXPECT_NEAR(a.gap_m, 500e-6, 1e-15);
  EXPECT_NEAR(a.backup_gap_m, 200e-6, 1e-15);
  EXPECT_DOUBLE_EQ(a.bias_current_A, 2.5);
  EXPECT_DOUBLE_EQ(a.saturation_current_A, 5.3);
  EXPECT_DOUBLE_EQ(a.force_constant_N_m2_A2, 9.1e-6);
  EXPECT_DOUBLE_EQ(a.peak_force_N, 445);
  EXPECT_DOUBLE_EQ(a.rms_force_N, 311);
  EXPECT_NEAR(a.control_axis_angle_rad, M_PI / 4, 1e-15);
  EXPECT_NEAR(a.sensor_offset_m, 25.4e-3, 1e-15);
  EXPECT_DOUBLE_EQ(a.rotor_mass_kg, 0.645);
  EXPECT_NEAR(a.rotor_length_m, 37.5e-3, 1e-15);
  // The coil and amplifier data are stated assumptions (control::AmbCoilOptions): the
  // inductance follows the force law, 2 G_b / h_gap = 36.4 mH.
  EXPECT_EQ(a.coil.inductance_H, 0.0);
  EXPECT_NEAR(control::CoilInductance(a), 36.4e-3, 1e-12);
  EXPECT_DOUBLE_EQ(a.coil.resistance_ohm, 1.0);
  EXPECT_DOUBLE_EQ(a.coil.supply_voltage_V, 150);
  EXPECT_DOUBLE_EQ(a.coil.slew_rate_limit_A_s, 4000);
  EXPECT_DOUBLE_EQ(a.coil.control_power_limit_W, 500);
  EXPECT_EQ(d.ambs[1].at.x_m, 1.5);
  ASSERT_TRUE(d.controller.delay.has_value());
  EXPECT_DOUBLE_EQ(d.controller.delay->delay_s, 2e-4);
  EXPECT_EQ(d.controller.delay->order, control::PadeDelayOptions{}.order);
  EXPECT_FALSE(d.controller.low_pass || d.controller.lead_lag || d.controller.amplifier);
  EXPECT_EQ(d.driveline.spec.disks.size(), 2u);
}

TEST(AmbInput, PdEquivalentBearingMatchesHandComputedTable42Gains) {
  const auto in = StudyInput::Parse(Shaft(R"(
[[driveline.ambs]]
segment = "shaft"
x_m = 1.0
)" + kController),
                                    "pd.toml");
  const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"));
  const auto b = AmbEquivalentBearings(d);
  ASSERT_EQ(b.size(), 1u);
  // By hand from Eq. 2.72 with Gb = 9.1e-6, ib = 2.5 A, h = 500 um: k_x = 1.82e6 N/m,
  // k_i = 364 N/A; k = 364 * 15000 - 1.82e6 = 3.64e6 N/m, c = 364 * 175 = 63700 N s/m.
  constexpr double kRel = 1e-12;
  EXPECT_NEAR(b[0].stiffness_N_m(0, 0), 3.64e6, kRel * 3.64e6);
  EXPECT_NEAR(b[0].stiffness_N_m(1, 1), 3.64e6, kRel * 3.64e6);
  EXPECT_EQ(b[0].stiffness_N_m(0, 1), 0.0);
  EXPECT_NEAR(b[0].damping_N_s_m(0, 0), 63700, kRel * 63700);
  EXPECT_DOUBLE_EQ(b[0].at.x_m, 1.0);
}

// A chain per AMB: AMB2's own table changes kp and adds a delay over the shared chain, AMB1 and
// AMB3 take the shared chain; the merged values reach the baseline driveline of the design
// layer, and the PD-equivalent bearing of each AMB follows its own kp, kd (Eq. 2.72 by hand).
TEST(AmbInput, AnAmbsOwnChainOverridesTheSharedOne) {
  const auto in = StudyInput::Parse(Shaft(R"(
[[driveline.ambs]]
segment = "shaft"
x_m = 0.5
[[driveline.ambs]]
segment = "shaft"
x_m = 1.0
[driveline.ambs.controller]
kp_A_m = 12000
kd_A_s_m = 90
delay = { delay_s = 2e-4 }
[[driveline.ambs]]
segment = "shaft"
x_m = 1.5
[driveline.controller]
kp_A_m = 15000
kd_A_s_m = 175
ki_A_m_s = 1000
low_pass = { corner_Hz = 800, damping_ratio = 0.5 }
)"),
                                    "per_amb.toml");
  const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"), AmbChains::kPerAmb);
  in.CheckAllKnown();
  ASSERT_EQ(d.amb_controllers.size(), 3u);
  const control::AxisControllerOptions& own = d.amb_controllers[1];
  EXPECT_EQ(own.pid.kp_A_m, 12000);
  EXPECT_EQ(own.pid.kd_A_s_m, 90);
  EXPECT_EQ(own.pid.ki_A_m_s, 1000);  // not given: the shared chain's
  ASSERT_TRUE(own.delay && own.low_pass);
  EXPECT_EQ(own.delay->delay_s, 2e-4);
  EXPECT_EQ(own.low_pass->damping_ratio, 0.5);  // the shared chain's filter block
  for (std::size_t k : {0u, 2u}) {
    EXPECT_EQ(d.amb_controllers[k].pid.kp_A_m, 15000);
    EXPECT_EQ(d.amb_controllers[k].pid.kd_A_s_m, 175);
    EXPECT_FALSE(d.amb_controllers[k].delay.has_value());
    ASSERT_TRUE(d.amb_controllers[k].low_pass.has_value());
  }
  ASSERT_EQ(d.driveline.baseline.amb_controllers.size(), 3u);
  EXPECT_EQ(d.driveline.baseline.amb_controllers[1].pid.kp_A_m, 12000);
  const auto b = AmbEquivalentBearings(d);
  ASSERT_EQ(b.size(), 3u);
  // k_i = 364 N/A, k_x = 1.82e6 N/m (the test above): AMB2 k = 364 * 12000 - 1.82e6,
  // c = 364 * 90; the others 3.64e6 N/m and 63700 N s/m.
  constexpr double kRel = 1e-12;
  EXPECT_NEAR(b[1].stiffness_N_m(0, 0), 2.548e6, kRel * 2.548e6);
  EXPECT_NEAR(b[1].damping_N_s_m(1, 1), 32760, kRel * 32760);
  EXPECT_NEAR(b[0].stiffness_N_m(0, 0), 3.64e6, kRel * 3.64e6);
  EXPECT_NEAR(b[2].damping_N_s_m(0, 0), 63700, kRel * 63700);
}

TEST(AmbInput, EveryAmbMayGiveItsOwnCompleteChainWithoutASharedOne) {
  const std::string two = R"(
[[driveline.ambs]]
segment = "shaft"
x_m = 0.5
[driveline.ambs.controller]
kp_A_m = 15000
kd_A_s_m = 175
ki_A_m_s = 0
[[driveline.ambs]]
segment = "shaft"
x_m = 1.5
)";
  // The second AMB has no chain at all: refused at its entry.
  const auto missing = StudyInput::Parse(Shaft(two), "missing.toml");
  ExpectRejected(
      [&] { ReadAmbDriveline(missing.Root().Subtable("driveline"), AmbChains::kPerAmb); },
      {"missing.toml:", "driveline.ambs", "AMB2", "has no chain"});
  const auto both = StudyInput::Parse(Shaft(two + R"([driveline.ambs.controller]
kp_A_m = 9000
kd_A_s_m = 100
ki_A_m_s = 0
)"),
                                      "both.toml");
  const AmbDrivelineInput d =
      ReadAmbDriveline(both.Root().Subtable("driveline"), AmbChains::kPerAmb);
  EXPECT_FALSE(d.has_controller);
  ASSERT_EQ(d.amb_controllers.size(), 2u);
  EXPECT_EQ(d.amb_controllers[0].pid.kp_A_m, 15000);
  EXPECT_EQ(d.amb_controllers[1].pid.kp_A_m, 9000);
  // Without a shared chain an AMB's own table is complete: kd_A_s_m is required.
  const auto partial = StudyInput::Parse(Shaft(two + R"([driveline.ambs.controller]
kp_A_m = 9000
ki_A_m_s = 0
)"),
                                         "partial.toml");
  ExpectRejected(
      [&] { ReadAmbDriveline(partial.Root().Subtable("driveline"), AmbChains::kPerAmb); },
      {"partial.toml:", "kd_A_s_m"});
}

TEST(AmbInput, AKindWithOneChainRefusesAnAmbsOwnWithItsLine) {
  const auto in = StudyInput::Parse(Shaft(R"(
[[driveline.ambs]]
segment = "shaft"
x_m = 0.5
[driveline.ambs.controller]
kp_A_m = 12000
)" + kController),
                                    "shared.toml");
  ExpectRejected([&] { ReadAmbDriveline(in.Root().Subtable("driveline")); },
                 {"shared.toml:", "driveline.ambs", "controller", "one feedback chain to every AMB",
                  "[driveline.controller]"});
}

TEST(AmbInput, NoAmbsNoController) {
  const auto in = StudyInput::Parse(Shaft(""), "plain.toml");
  const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"));
  in.CheckAllKnown();
  EXPECT_TRUE(d.ambs.empty());
  EXPECT_FALSE(d.has_controller);
  EXPECT_TRUE(AmbEquivalentBearings(d).empty());
}

// A study that moves an included AMB so that its sensor plane falls off the segment: the
// error points at the study's x_m and names where the offset came from (it used to point at
// the included file's sensor_offset_mm, a line the user did not write).
TEST(AmbInput, ASensorPlaneMovedOffTheSegmentByAnOverrideNamesBothKeys) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("design_amb_override_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "driveline.toml") << Shaft(
      "\n[[driveline.ambs]]\nname = \"A\"\nsegment = \"shaft\"\nx_m = 1\n"
      "sensor_offset_mm = 25.4\n" +
      kController);
  std::ofstream(dir / "study.toml")
      << "include = [\"driveline.toml\"]\n[[driveline.ambs]]\nname = \"A\"\nx_m = 1.99\n";
  const auto in = StudyInput::Load((dir / "study.toml").string());
  ExpectRejected([&] { ReadAmbDriveline(in.Root().Subtable("driveline")); },
                 {"study.toml:4", "driveline.ambs[0].x_m", "outside segment",
                  "sensor_offset_mm at " + (dir / "driveline.toml").string() + ":20"});
  std::filesystem::remove_all(dir);
}

TEST(AmbInput, RejectionsNameFileLineKeyAndAllowedRange) {
  auto read = [](const std::string& extra) {
    const auto in = StudyInput::Parse(Shaft(extra), "bad.toml");
    ReadAmbDriveline(in.Root().Subtable("driveline"));
  };
  // The shaft takes lines 1-14; `extra` opens with a blank line 15, so [[driveline.ambs]] is
  // line 16.
  ExpectRejected(
      [&] { read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 2.5\n" + kController); },
      {"bad.toml:18", "driveline.ambs[0].x_m", "[0, 2]"});
  ExpectRejected([&] { read("\n[[driveline.ambs]]\nsegment = \"shft\"\nx_m = 1\n" + kController); },
                 {"bad.toml:17", "driveline.ambs[0].segment", "shaft"});
  ExpectRejected(
      [&] {
        read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\nbackup_gap_um = 600\n" +
             kController);
      },
      {"bad.toml:19", "backup_gap_um", "(0, gap_um]"});
  ExpectRejected(
      [&] {
        read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\nsaturation_current_A = 2\n" +
             kController);
      },
      {"saturation_current_A", "bias_current_A = 2.5"});
  ExpectRejected(
      [&] {
        read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1.99\nsensor_offset_mm = 25.4\n" +
             kController);
      },
      {"bad.toml:19", "sensor_offset_mm", "outside segment"});
  ExpectRejected([&] { read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\n"); },
                 {"driveline.controller", "required"});
  ExpectRejected(
      [&] {
        read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\nsupply_voltage_V = 0\n" +
             kController);
      },
      {"bad.toml:19", "driveline.ambs[0].supply_voltage_V", "[0.001, 100000]"});
  ExpectRejected(
      [&] {
        read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\nslew_rate_limit_A_per_ms = -1\n" +
             kController);
      },
      {"bad.toml:19", "slew_rate_limit_A_per_ms"});
  ExpectRejected(
      [&] {
        read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\ncoil_inductance_mH = 0\n" +
             kController);
      },
      {"bad.toml:19", "coil_inductance_mH"});
  ExpectRejected(
      [&] {
        read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\n" + kController +
             "delay = { sample_rate_Hz = 1e4, delay_s = 1e-4 }\n");
      },
      {"delay", "exactly one"});
  ExpectRejected(
      [&] {
        read("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\n" + kController +
             "low_pass = { corner_Hz = -800 }\n");
      },
      {"driveline.controller.low_pass.corner_Hz", "allowed > 0"});
  ExpectRejected(
      [&] {
        read(
            "\n[[driveline.ambs]]\nname = \"A\"\nsegment = \"shaft\"\nx_m = 1\n"
            "[[driveline.ambs]]\nname = \"A\"\nsegment = \"shaft\"\nx_m = 1.2\n" +
            kController);
      },
      {"driveline.ambs[1].name", "twice"});
  // A controller key outside the schema is reported as unknown once everything was read.
  ExpectRejected(
      [&] {
        const auto in =
            StudyInput::Parse(Shaft("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\n" +
                                    kController + "kp_A_mm = 3\n"),
                              "bad.toml");
        ReadAmbDriveline(in.Root().Subtable("driveline"));
        in.CheckAllKnown();
      },
      {"kp_A_mm"});
}

// A controller delay that is no finite time (sample_rate_Hz = 1e-320 gives (n + 1/2) / fs = inf)
// aborted validate on an invariant (found by the long fuzz); it is refused at its line.
TEST(AmbInput, AControllerDelayThatIsNoFiniteTimeIsRefusedAtItsLine) {
  auto read = [](const std::string& delay) {
    const auto in = StudyInput::Parse(
        Shaft("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\n" + kController + delay),
        "delay.toml");
    ReadAmbDriveline(in.Root().Subtable("driveline"));
  };
  // The shaft takes lines 1-14, the AMB 16-18, the controller 20-23: the delay is line 24.
  for (const char* fs : {"1e-320", "1e-6", "1e300"}) {
    SCOPED_TRACE(fs);
    ExpectRejected([&] { read(std::string("delay = { sample_rate_Hz = ") + fs + " }\n"); },
                   {"delay.toml:24", "driveline.controller.delay.sample_rate_Hz", "out of range"});
  }
  ExpectRejected(
      [&] { read("delay = { sample_rate_Hz = 1e4, computation_samples = 1e308 }\n"); },
      {"delay.toml:24", "driveline.controller.delay.computation_samples", "out of range"});
  ExpectRejected([&] { read("delay = { delay_s = 1e300 }\n"); },
                 {"delay.toml:24", "driveline.controller.delay.delay_s", "out of range"});
  EXPECT_NO_THROW(read("delay = { sample_rate_Hz = 1e4, computation_samples = 1 }\n"));
}

TEST(AmbInput, ARotorMassOutsideOneGramToTenTonnesIsRefused) {
  // Each used to validate and then fail the run's modal reduction (0, no rotor, stays allowed:
  // the frequency-response tests use it).
  for (const char* mass : {"1e-320", "1e-6", "9.2e18", "-1"}) {
    const auto in = StudyInput::Parse(Shaft("\n[[driveline.ambs]]\nsegment = \"shaft\"\nx_m = 1\n"
                                            "rotor_mass_kg = " +
                                            std::string(mass) + "\n" + kController),
                                      "m.toml");
    ExpectRejected([&] { ReadAmbDriveline(in.Root().Subtable("driveline")); },
                   {"m.toml:19", "driveline.ambs[0].rotor_mass_kg", "out of range", "kilograms"});
  }
}

TEST(AmbInput, EquivalentBearingRefusesAnAmbThatCannotLevitate) {
  const auto in = StudyInput::Parse(Shaft(R"(
[[driveline.ambs]]
name = "weak"
segment = "shaft"
x_m = 1.0
[driveline.controller]
kp_A_m = 4000
kd_A_s_m = 175
ki_A_m_s = 0
)"),
                                    "weak.toml");
  const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"));
  // k_x / k_i = 1.82e6 / 364 = 5000 A/m > 4000 A/m.
  try {
    AmbEquivalentBearings(d);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("weak"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5000"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace design::study
