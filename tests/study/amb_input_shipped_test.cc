// The shipped driveline parameter sets: every driveline file reads (ReadAmbDriveline, no unknown
// key) and builds into a model, every study file using them passes `design validate`
// (ValidateStudyFile), and the shafting masses are Table 7.4's where they follow from the
// geometry (AH-64 Configurations I and II) and, as PARAMETERS.md says, not for the rig.

#include <gtest/gtest.h>

#include <string>

#include "design/section/tube.h"
#include "design/study/amb_input.h"
#include "design/study/kinds.h"
#include "design/study/runner.h"

namespace design::study {
namespace {

std::string Src(const std::string& rel) { return std::string(DESIGN_SOURCE_DIR) + "/" + rel; }

struct Shipped {
  const char* file;
  std::size_t ambs;
  double table_7_4_shaft_mass_kg;  // 0: not in the table
  bool mass_follows_from_geometry;
};

const Shipped kDrivelines[] = {
    {"studies/drivelines/ah64_config1.toml", 3, 10.91, true},
    {"studies/drivelines/fmc_config2.toml", 3, 11.88, true},
    {"studies/drivelines/fmc_config2_amb2_at_3p66.toml", 3, 11.88, true},
    {"studies/drivelines/rig_conventional.toml", 0, 1.222, false},
    {"studies/drivelines/rig_config1.toml", 3, 1.222, false},
    {"studies/drivelines/rig_config2.toml", 4, 0.316, false},
};

double ShaftMass(const model::RotorSpec& spec) {
  double m = 0;
  for (const auto& s : spec.segments) {
    if (s.rotating) m += s.section.density_kg_m3 * s.section.area_m2 * s.length_m;
  }
  return m;
}

TEST(ShippedDrivelines, ReadBuildAndMatchTable74WhereTheGeometryAllows) {
  for (const Shipped& s : kDrivelines) {
    SCOPED_TRACE(s.file);
    const StudyInput in = StudyInput::Load(Src(s.file));
    const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"));
    EXPECT_NO_THROW(in.CheckAllKnown());
    EXPECT_EQ(d.ambs.size(), s.ambs);
    const model::RotorModel m = model::BuildRotorModel(d.driveline.spec, d.driveline.build);
    EXPECT_GT(m.num_dofs(), 0);
    if (s.ambs > 0) {
      EXPECT_EQ(robust::PlaceAmbs(m, d.ambs).size(), s.ambs);
      EXPECT_EQ(AmbEquivalentBearings(d).size(), s.ambs);  // every AMB levitates as a PD bearing
    }
    const double mass = ShaftMass(d.driveline.spec);
    const double rel = std::abs(mass - s.table_7_4_shaft_mass_kg) / s.table_7_4_shaft_mass_kg;
    std::cout << "[ achieved ] " << s.file << ": shafting " << mass << " kg vs Table 7.4 "
              << s.table_7_4_shaft_mass_kg << " kg (" << rel * 100 << " %)\n";
    if (s.mass_follows_from_geometry) {
      EXPECT_LT(rel, 2e-3);  // Table 7.4 quotes 4 digits
    } else {
      EXPECT_GT(rel, 0.2) << "the rig's Table 7.4 mass includes unlisted hardware";
    }
  }
}

TEST(ShippedDrivelines, StudyFilesValidate) {
  const StudyRegistry registry = BuiltinStudies();
  for (const char* f :
       {"studies/rotordynamics/fmc_config2.toml",
        "studies/rotordynamics/fmc_config2_amb2_at_3p66.toml",
        "studies/rotordynamics/rig_conventional.toml", "studies/rotordynamics/rig_config1.toml",
        "studies/rotordynamics/rig_config2.toml", "studies/rotordynamics/ah64_config1.toml",
        "studies/frequency_response/ah64_config1_sensitivity.toml",
        "studies/frequency_response/ah64_config1_sensitivity_amplifier.toml",
        "studies/frequency_response/ah64_config1_sensitivity_per_amb.toml"}) {
    SCOPED_TRACE(f);
    EXPECT_NO_THROW(ValidateStudyFile(registry, Src(f)));
  }
}

// The per-AMB study reaches the model through two includes: AMB2 and AMB3 carry their own
// lead-lag over the included Table 4.5 chain and its amplifier, AMB1 the shared chain alone.
TEST(ShippedDrivelines, PerAmbChainsOfTheSensitivityStudyReachEachAmb) {
  const StudyInput in =
      StudyInput::Load(Src("studies/frequency_response/ah64_config1_sensitivity_per_amb.toml"));
  const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"), AmbChains::kPerAmb);
  ASSERT_EQ(d.amb_controllers.size(), 3u);
  EXPECT_FALSE(d.amb_controllers[0].lead_lag.has_value());
  for (std::size_t k : {1u, 2u}) {
    const control::AxisControllerOptions& c = d.amb_controllers[k];
    ASSERT_TRUE(c.lead_lag && c.amplifier);
    EXPECT_EQ(c.lead_lag->zero_hz, 1500);
    EXPECT_EQ(c.lead_lag->pole_hz, 4000);
    EXPECT_EQ(c.amplifier->bandwidth_hz, 550);
    EXPECT_EQ(c.pid.kp_A_m, d.controller.pid.kp_A_m);
    EXPECT_EQ(c.pid.kd_A_s_m, d.controller.pid.kd_A_s_m);
  }
}

}  // namespace
}  // namespace design::study
