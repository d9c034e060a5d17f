// The shipped Configuration II drivelines name their laminate instead of copying its moduli: the
// laminate gives the values the files used to copy (Table 5.2's withheld En, Gn, xi_n to the
// five digits they were written with), and the model's modes agree with the copied-number model
// to the rounding of those numbers (and of the 3.089 mm wall, which is the 3.088 mm layup).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "design/analysis/modes.h"
#include "design/parametric/evaluators.h"
#include "design/section/tube.h"
#include "design/study/amb_input.h"

namespace design::study {
namespace {

std::string Src(const std::string& rel) { return std::string(DESIGN_SOURCE_DIR) + "/" + rel; }

// The old file's numbers are 5 significant digits; the wall moved by 1 um in 3.089 mm.
constexpr double kCopiedRounding = 5e-5;
constexpr double kModeTolerance = 2e-4;

TEST(ShippedLaminates, FmcDrivelineGivesTheModesOfTheCopiedNumbers) {
  const StudyInput in = StudyInput::Load(Src("studies/drivelines/fmc_config2.toml"));
  const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"));
  ASSERT_EQ(d.driveline.baseline.materials.size(), 1u);
  const material::ShaftMaterial& m = d.driveline.baseline.materials[0];
  ASSERT_TRUE(m.IsLaminate());
  const material::ShaftMaterialState st = material::EvaluateShaftMaterial(m);
  EXPECT_NEAR(st.youngs_modulus_Pa / 11.839e9, 1, kCopiedRounding);
  EXPECT_NEAR(st.shear_modulus_Pa / 14.513e9, 1, kCopiedRounding);
  EXPECT_NEAR(st.stiffness_damping_s / 5.450e-5, 1, 1e-3);  // written with 4 digits
  EXPECT_NEAR(st.wall_thickness_m, 3.088e-3, 1e-12);

  // The model as the file used to define it.
  model::RotorSpec copied = d.driveline.spec;
  const section::TubeSection old_tube{0.1143, 3.089e-3};
  const section::TubeProperties p = section::ComputeTubeProperties(old_tube);
  auto& s = copied.segments[0].section;
  s.youngs_modulus_Pa = 11.839e9;
  s.shear_modulus_Pa = 14.513e9;
  s.structural_damping_s = 5.450e-5;
  s.area_m2 = p.area_m2;
  s.area_moment_m4 = p.second_moment_m4;
  s.polar_moment_m4 = p.polar_moment_m4;

  const auto bearings = AmbEquivalentBearings(d);
  auto frequencies = [&](model::RotorSpec spec) {
    for (const auto& b : bearings) spec.bearings.push_back(b);
    return analysis::UndampedModes(model::BuildRotorModel(spec, d.driveline.build))
        .frequencies_rad_s;
  };
  const Eigen::VectorXd now = frequencies(d.driveline.spec);
  const Eigen::VectorXd before = frequencies(copied);
  double worst = 0;
  for (int k = 0; k < 20; ++k) worst = std::max(worst, std::abs(now(k) / before(k) - 1));
  std::cout << "[ achieved ] first 20 modes: worst relative difference " << worst << "\n";
  EXPECT_LT(worst, kModeTolerance);
}

TEST(ShippedLaminates, SpecIsTheParametricStructureBitForBit) {
  for (const char* f :
       {"studies/drivelines/fmc_config2.toml", "studies/drivelines/rig_config2.toml",
        "studies/drivelines/ah64_config1.toml"}) {
    SCOPED_TRACE(f);
    const StudyInput in = StudyInput::Load(Src(f));
    const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"));
    const model::RotorSpec rebuilt = parametric::StructureAt(d.driveline.baseline, 0.0, true);
    ASSERT_EQ(rebuilt.segments.size(), d.driveline.spec.segments.size());
    for (std::size_t k = 0; k < rebuilt.segments.size(); ++k) {
      const auto& a = rebuilt.segments[k].section;
      const auto& b = d.driveline.spec.segments[k].section;
      EXPECT_EQ(a.youngs_modulus_Pa, b.youngs_modulus_Pa);
      EXPECT_EQ(a.shear_modulus_Pa, b.shear_modulus_Pa);
      EXPECT_EQ(a.density_kg_m3, b.density_kg_m3);
      EXPECT_EQ(a.area_m2, b.area_m2);
      EXPECT_EQ(a.area_moment_m4, b.area_moment_m4);
      EXPECT_EQ(a.shear_coefficient, b.shear_coefficient);
      EXPECT_EQ(a.structural_damping_s, b.structural_damping_s);
    }
    EXPECT_EQ(rebuilt.disks.size(), d.driveline.spec.disks.size());
    EXPECT_EQ(rebuilt.extra_stations.size(), d.driveline.spec.extra_stations.size());
  }
}

TEST(ShippedLaminates, AWallGivenForALaminateIsRefused) {
  const std::string file = testing::TempDir() + "/laminate_wall.toml";
  {
    std::ofstream out(file);
    out << "[driveline]\n"
           "[[driveline.laminates]]\nname = \"L\"\nangles_deg = [45, -45]\nply_thickness_mm = 1\n"
           "ply = { density_kg_m3 = 1650, longitudinal_modulus_GPa = 115, "
           "transverse_modulus_GPa = 0.275, shear_modulus_GPa = 0.25, major_poisson_ratio = 0.38 "
           "}\n"
           "[[driveline.segments]]\nname = \"s\"\nstart_m = 0\nlength_m = 1\n"
           "outer_diameter_m = 0.1\nwall_mm = 2\nmaterial = \"L\"\n";
  }
  const StudyInput in = StudyInput::Load(file);
  try {
    (void)ReadDriveline(in.Root().Subtable("driveline"));
    ADD_FAILURE() << "accepted";
  } catch (const StudyFileError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("laminate_wall.toml:12"), std::string::npos) << m;
    EXPECT_NE(m.find("wall_mm"), std::string::npos) << m;
    EXPECT_NE(m.find("is its layup (2.000000 mm)"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace design::study
