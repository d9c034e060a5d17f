// The shipped Configuration II drivelines name their laminate instead of copying its moduli: the
// laminate gives the values the files used to copy (Table 5.2's withheld En, Gn, xi_n to the
// five digits they were written with), and the model's modes agree with the copied-number model
// to the rounding of those numbers (and of the 3.089 mm wall, which is the 3.088 mm layup).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "design/analysis/modes.h"
#include "design/material/ply_strain.h"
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

// misalignment_max_ply_strain_ratio of the Configuration II shaft (one laminated segment) with the
// AMB line tilted 0.05 deg (fmc_codesign.toml's setting), at the Table 5.1 design and at the
// co-design's best design (docs/validation/design.md, its table's rounded values): the worst ply
// is the one material::WorstPlyStrain finds at the curvature misalignment_max_surface_strain
// gives (ε = κ r_o: the largest curvature of the only tube), a second evaluator's path.
TEST(ShippedLaminates, PlyStrainRatioOfTheConfigurationTwoShaft) {
  const StudyInput in = StudyInput::Load(Src("studies/drivelines/fmc_config2.toml"));
  parametric::Design table51;
  table51.driveline = ReadAmbDriveline(in.Root().Subtable("driveline")).driveline.baseline;
  parametric::Design codesign = table51;
  material::Layup& layup = codesign.driveline.materials[0].layup;
  const double deg = M_PI / 180;
  layup.plies[0].angle_rad = 41.6 * deg;
  layup.plies[1].angle_rad = -41.6 * deg;
  layup.plies[0].thickness_m = layup.plies[1].thickness_m = 0.454e-3;
  layup.plies[2].thickness_m = layup.plies[3].thickness_m = 0.528e-3;
  codesign.driveline.walls[0].outer_diameter_m = 0.090;
  const double x[] = {0.5, 2.5, 4.4};
  for (int k = 0; k < 3; ++k) codesign.driveline.ambs[k].at.x_m = x[k];

  parametric::EvaluatorSettings s;
  s.static_misalignment_angle_rad = 0.05 * deg;
  const parametric::EvaluatorRegistry r = parametric::BuiltinEvaluators();
  for (const auto& [name, d] :
       {std::pair<const char*, const parametric::Design&>{"Table 5.1", table51},
        {"co-design", codesign}}) {
    const parametric::EvaluatorValue ratio =
        r.Get("misalignment_max_ply_strain_ratio").evaluate(d, s);
    const parametric::EvaluatorValue strain =
        r.Get("misalignment_max_surface_strain").evaluate(d, s);
    ASSERT_TRUE(ratio.ok && strain.ok) << ratio.message << strain.message;
    const double ro = 0.5 * d.driveline.walls[0].outer_diameter_m;
    const material::PlyStrainResult hand =
        material::WorstPlyStrain(d.driveline.materials[0].layup, ro, strain.value / ro,
                                 d.driveline.materials[0].ply_strain_allowables);
    std::cout << "[ achieved ] " << name << " at 0.05 deg: surface strain " << strain.value
              << ", ply strain ratio " << ratio.value << " (" << ratio.message << "; eps1 "
              << hand.epsilon1 << ", eps2 " << hand.epsilon2 << ", gamma12 " << hand.gamma12
              << ")\n";
    EXPECT_NEAR(ratio.value, hand.ratio, 1e-12 * hand.ratio) << name;
    EXPECT_NE(ratio.message.find(hand.governing), std::string::npos) << ratio.message;
  }
}

// The plies' strain allowables: percent at the file edge, fractions inside; the defaults are
// material::PlyStrainAllowables' stated assumptions; a zero allowable is refused at its key.
TEST(ShippedLaminates, PlyStrainAllowablesReadInPercent) {
  auto file = [](const std::string& ply_extra) {
    const std::string name = testing::TempDir() + "/laminate_allowables.toml";
    std::ofstream out(name);
    out << "[driveline]\n"
           "[[driveline.laminates]]\nname = \"L\"\nangles_deg = [45, -45]\nply_thickness_mm = 1\n"
           "[driveline.laminates.ply]\ndensity_kg_m3 = 1650\nlongitudinal_modulus_GPa = 115\n"
           "transverse_modulus_GPa = 0.275\nshear_modulus_GPa = 0.25\nmajor_poisson_ratio = 0.38\n"
        << ply_extra
        << "[[driveline.segments]]\nname = \"s\"\nstart_m = 0\nlength_m = 1\n"
           "outer_diameter_m = 0.1\nmaterial = \"L\"\n";
    return name;
  };
  {
    const StudyInput in = StudyInput::Load(file(""));
    const DrivelineInput d = ReadDriveline(in.Root().Subtable("driveline"));
    const material::PlyStrainAllowables& a = d.baseline.materials[0].ply_strain_allowables;
    const material::PlyStrainAllowables def;
    EXPECT_EQ(a.fibre_tension, def.fibre_tension);
    EXPECT_EQ(a.in_plane_shear, def.in_plane_shear);
  }
  {
    const StudyInput in =
        StudyInput::Load(file("fibre_tension_strain_allowable_percent = 1.2\n"
                              "fibre_compression_strain_allowable_percent = 0.9\n"
                              "transverse_tension_strain_allowable_percent = 3\n"
                              "transverse_compression_strain_allowable_percent = 4\n"
                              "shear_strain_allowable_percent = 6\n"));
    const DrivelineInput d = ReadDriveline(in.Root().Subtable("driveline"));
    in.CheckAllKnown();
    const material::PlyStrainAllowables& a = d.baseline.materials[0].ply_strain_allowables;
    EXPECT_NEAR(a.fibre_tension, 0.012, 1e-15);
    EXPECT_NEAR(a.fibre_compression, 0.009, 1e-15);
    EXPECT_NEAR(a.transverse_tension, 0.03, 1e-15);
    EXPECT_NEAR(a.transverse_compression, 0.04, 1e-15);
    EXPECT_NEAR(a.in_plane_shear, 0.06, 1e-15);
  }
  const StudyInput in = StudyInput::Load(file("shear_strain_allowable_percent = 0\n"));
  try {
    (void)ReadDriveline(in.Root().Subtable("driveline"));
    ADD_FAILURE() << "accepted";
  } catch (const StudyFileError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("laminate_allowables.toml:12"), std::string::npos) << m;
    EXPECT_NE(m.find("shear_strain_allowable_percent"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace design::study
