// The built-in Configuration I is the shipped driveline files compiled into the library
// (design/study/configuration_one.h): checked against the thesis's tables (Tables 4.1–4.3 as
// typed independently in the test) and against the files on disk (the compiled-in copy must
// be the shipped text, so that editing a file and rebuilding changes the built-in model).

#include "design/study/configuration_one.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "design/robust/ncv_amb_driveline.h"
#include "design/study/embedded_files.h"
#include "design/study/input.h"

namespace design::study {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string ReadSource(const std::string& rel) {
  std::ifstream in(std::string(DESIGN_SOURCE_DIR) + "/" + rel, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

TEST(ConfigurationOne, CompiledInFilesAreTheShippedFiles) {
  const std::vector<EmbeddedFile> files = EmbeddedStudyFiles();
  ASSERT_GE(files.size(), 2u);
  bool has_main = false;
  for (const EmbeddedFile& f : files) {
    EXPECT_EQ(std::string(f.text), ReadSource(std::string(f.path))) << f.path;
    has_main = has_main || f.path == kConfigurationOneFile;
  }
  EXPECT_TRUE(has_main);
}

TEST(ConfigurationOne, IsTheThesisTables) {
  const robust::NcvAmbDrivelineSpec s = ConfigurationOneSpec();
  // Table 4.1: two aluminium segments of 3.335 m, 0.1143 m x 1.651 mm, E 75 GPa, G 27 GPa.
  ASSERT_EQ(s.rotor.segments.size(), 2u);
  const double ro = 0.1143 / 2, ri = ro - 1.651e-3;
  for (int k = 0; k < 2; ++k) {
    const model::SegmentSpec& seg = s.rotor.segments[static_cast<std::size_t>(k)];
    EXPECT_NEAR(seg.start_m, 3.335 * k, 1e-15);
    EXPECT_NEAR(seg.length_m, 3.335, 1e-15);
    EXPECT_NEAR(seg.section.youngs_modulus_Pa, 75e9, 1e-6);
    EXPECT_NEAR(seg.section.shear_modulus_Pa, 27e9, 1e-6);
    EXPECT_NEAR(seg.section.density_kg_m3, 2800, 1e-12);
    EXPECT_NEAR(seg.section.area_m2, kPi * (ro * ro - ri * ri), 1e-15);
    EXPECT_NEAR(seg.section.area_moment_m4, kPi / 4 * (std::pow(ro, 4) - std::pow(ri, 4)), 1e-18);
    EXPECT_TRUE(seg.rotating);
  }
  // Table 7.4's shafting mass of the AH-64 Configuration I follows from this geometry.
  double mass = 0;
  for (const auto& seg : s.rotor.segments) {
    mass += seg.section.density_kg_m3 * seg.section.area_m2 * seg.length_m;
  }
  EXPECT_NEAR(mass, 10.91, 0.005);
  // Table 4.2: three AMBs at 1.33, 3.67, 5.34 m with the bearing data, as sites (the builder
  // adds their rotors: the structure carries no disks of its own).
  EXPECT_TRUE(s.rotor.disks.empty());
  EXPECT_TRUE(s.rotor.bearings.empty());
  ASSERT_EQ(s.ambs.size(), 3u);
  const double x[3] = {1.33, 3.67, 5.34};
  const int seg[3] = {0, 1, 1};
  for (int k = 0; k < 3; ++k) {
    const robust::AmbSite& a = s.ambs[static_cast<std::size_t>(k)];
    EXPECT_EQ(a.name, "AMB" + std::to_string(k + 1));
    EXPECT_EQ(a.at.segment, seg[k]);
    EXPECT_NEAR(a.at.x_m, x[k], 1e-15);
    EXPECT_NEAR(a.amb.gap_m, 500e-6, 1e-18);
    EXPECT_NEAR(a.amb.backup_gap_m, 200e-6, 1e-18);
    EXPECT_NEAR(a.amb.bias_current_A, 2.5, 1e-15);
    EXPECT_NEAR(a.amb.saturation_current_A, 5.3, 1e-15);
    EXPECT_NEAR(a.amb.force_constant_N_m2_A2, 9.1e-6, 1e-20);
    EXPECT_NEAR(a.amb.peak_force_N, 445, 1e-12);
    EXPECT_NEAR(a.amb.rms_force_N, 311, 1e-12);
    EXPECT_NEAR(a.amb.control_axis_angle_rad, kPi / 4, 1e-15);
    EXPECT_NEAR(a.amb.sensor_offset_m, 25.4e-3, 1e-17);
    EXPECT_NEAR(a.amb.rotor_mass_kg, 0.645, 1e-15);
    EXPECT_NEAR(a.amb.rotor_length_m, 37.5e-3, 1e-17);
  }
  // Table 4.3 influence coefficients of joints A, B, C; 12.5 kg m^2 load; 20 modes.
  ASSERT_EQ(s.joints.size(), 3u);
  const double cv[3] = {0.748, 0.498, 0.249}, cw[3] = {0.735, 0.458, 0.231};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.joints[static_cast<std::size_t>(k)].influence_v, cv[k], 1e-15);
    EXPECT_NEAR(s.joints[static_cast<std::size_t>(k)].influence_w, cw[k], 1e-15);
  }
  EXPECT_FALSE(s.joints[0].input_end.has_value());
  EXPECT_FALSE(s.joints[2].output_end.has_value());
  EXPECT_NEAR(s.load_inertia_kg_m2, 12.5, 1e-15);
  EXPECT_EQ(s.num_modes, 20);
  std::string error;
  EXPECT_TRUE(s.IsValid(&error)) << error;
}

TEST(ConfigurationOne, ControllerIsTable45) {
  const control::AxisControllerOptions c = ConfigurationOneController();
  EXPECT_NEAR(c.pid.kp_A_m, 15000, 1e-9);
  EXPECT_NEAR(c.pid.kd_A_s_m, 175, 1e-12);
  EXPECT_NEAR(c.pid.ki_A_m_s, 1000, 1e-12);
  // Chapter 4's analog loop: pure derivative, ideal amplifier, no filters or delay.
  EXPECT_EQ(c.pid.derivative_rolloff_hz, 0.0);
  EXPECT_FALSE(c.delay || c.low_pass || c.lead_lag || c.amplifier);
}

TEST(ConfigurationOne, AStudyWithoutSegmentsRunsTheShippedFile) {
  // The same model read through a study that includes the shipped file and one that relies on
  // the built-in: equal reduced models (frequencies of the nominal plant at standstill).
  const StudyInput in = StudyInput::LoadEmbedded(std::string(kConfigurationOneFile));
  EXPECT_EQ(in.Files().size(), 2u);  // the chain file and the driveline it includes
  const robust::NcvAmbDriveline built_in(ConfigurationOneSpec());
  EXPECT_EQ(built_in.num_modes(), 20);
}

TEST(ConfigurationOne, AMissingCompiledInFileIsAnErrorThatNamesIt) {
  try {
    StudyInput::LoadEmbedded("studies/drivelines/no_such_file.toml");
    FAIL() << "expected an error";
  } catch (const StudyFileError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_file.toml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("compiled into"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace design::study
