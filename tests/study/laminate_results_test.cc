// The results.json form of a `laminate` study (ToJson(LaminateStudyResults)) is a faithful
// image of the typed value: every field, each given a distinct value here, under its key, and
// the design torque and safety factor only when a design torque is given.

#include <gtest/gtest.h>

#include "design/study/results/laminate.h"
#include "result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Strings = std::set<std::string>;

// Every number a different value, so that a field written under another's key shows.
LaminateStudyResults Distinct() {
  double next = 0.0;
  auto v = [&next] { return next += 1.0; };
  LaminateStudyResults r;
  LaminateLayupEvaluation& e = r.nominal_layup;
  material::EquivalentWall& w = e.wall;
  w.density_kg_m3 = v();
  w.youngs_modulus_Pa = v();
  w.shear_modulus_Pa = v();
  w.hoop_modulus_Pa = v();
  w.stiffness_damping_s = v();
  w.damping_reference_frequency_Hz = v();
  for (material::LossFactorResult* l : {&w.bending, &w.torsion}) {
    l->loss_factor = v();
    l->longitudinal_energy_fraction = v();
    l->transverse_energy_fraction = v();
    l->shear_energy_fraction = v();
  }
  material::LaminateAnalysis& lam = w.laminate;
  lam.stiffness.thickness_m = v();
  for (Eigen::Matrix3d* m : {&lam.stiffness.A, &lam.stiffness.B, &lam.stiffness.D}) {
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) (*m)(i, k) = v();
    }
  }
  for (material::EquivalentModuli* m : {&lam.membrane, &lam.free_curvature}) {
    m->axial_modulus_Pa = v();
    m->hoop_modulus_Pa = v();
    m->shear_modulus_Pa = v();
    m->axial_hoop_poisson = v();
  }
  lam.axial_modulus_relative_difference = v();
  lam.hoop_modulus_relative_difference = v();
  lam.shear_modulus_relative_difference = v();
  lam.couplings.symmetric = true;
  lam.couplings.balanced = false;
  lam.couplings.extension_bending = v();
  lam.couplings.extension_shear = v();
  lam.couplings.bending_twist = v();
  e.tube.mean_radius_m = v();
  e.tube.area_m2 = v();
  e.tube.second_moment_m4 = v();
  e.tube.polar_moment_m4 = v();
  e.mass_per_length_kg_m = v();
  e.first_pinned_bending_Hz = v();
  e.torsional_stiffness_Nm_rad = v();
  section::TorsionalBucklingResult& b = e.buckling;
  b.shell_long_drive_shaft_Nm = v();
  b.shell_long_classical_Nm = v();
  b.shell_Nm = v();
  b.greenhill_Nm = v();
  b.critical_Nm = v();
  b.governing = section::BucklingMode::kShell;
  b.message = "shell governs";
  return r;
}

nlohmann::json Rows(const Eigen::Matrix3d& m) {
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}

TEST(LaminateResults, EveryFieldOfTheNominalLayupIsWrittenUnderItsKey) {
  const LaminateStudyResults r = Distinct();
  const LaminateLayupEvaluation& e = r.nominal_layup;
  const material::EquivalentWall& w = e.wall;
  const material::LaminateAnalysis& lam = w.laminate;
  const nlohmann::json all = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(all), (Strings{"nominal_layup"}));
  const nlohmann::json& j = all["nominal_layup"];
  EXPECT_EQ(Keys(j), (Strings{"A_N_m", "B_N", "D_Nm", "cost_of_neglecting_couplings", "couplings",
                              "density_kg_m3", "equivalent_isotropic", "loss_factor_bending",
                              "loss_factor_torsion", "moduli_free_curvature", "moduli_membrane",
                              "thickness_m", "torsional_buckling", "tube"}));
  EXPECT_EQ(j["thickness_m"], lam.stiffness.thickness_m);
  EXPECT_EQ(j["density_kg_m3"], w.density_kg_m3);
  const nlohmann::json& iso = j["equivalent_isotropic"];
  EXPECT_EQ(Keys(iso), (Strings{"youngs_modulus_Pa", "shear_modulus_Pa", "hoop_modulus_Pa",
                                "stiffness_damping_s", "damping_reference_frequency_Hz", "note"}));
  EXPECT_EQ(iso["youngs_modulus_Pa"], w.youngs_modulus_Pa);
  EXPECT_EQ(iso["shear_modulus_Pa"], w.shear_modulus_Pa);
  EXPECT_EQ(iso["hoop_modulus_Pa"], w.hoop_modulus_Pa);
  EXPECT_EQ(iso["stiffness_damping_s"], w.stiffness_damping_s);
  EXPECT_EQ(iso["damping_reference_frequency_Hz"], w.damping_reference_frequency_Hz);
  const std::vector<std::pair<const char*, const material::EquivalentModuli*>> moduli = {
      {"moduli_membrane", &lam.membrane}, {"moduli_free_curvature", &lam.free_curvature}};
  for (const auto& [key, m] : moduli) {
    EXPECT_EQ(j[key], (nlohmann::json{{"axial_modulus_Pa", m->axial_modulus_Pa},
                                      {"hoop_modulus_Pa", m->hoop_modulus_Pa},
                                      {"shear_modulus_Pa", m->shear_modulus_Pa},
                                      {"axial_hoop_poisson", m->axial_hoop_poisson}}))
        << key;
  }
  EXPECT_EQ(j["cost_of_neglecting_couplings"],
            (nlohmann::json{
                {"axial_modulus_relative_difference", lam.axial_modulus_relative_difference},
                {"hoop_modulus_relative_difference", lam.hoop_modulus_relative_difference},
                {"shear_modulus_relative_difference", lam.shear_modulus_relative_difference}}));
  EXPECT_EQ(j["couplings"], (nlohmann::json{{"mid_plane_symmetric", true},
                                            {"balanced", false},
                                            {"extension_bending", lam.couplings.extension_bending},
                                            {"extension_shear", lam.couplings.extension_shear},
                                            {"bending_twist", lam.couplings.bending_twist}}));
  EXPECT_EQ(j["A_N_m"], Rows(lam.stiffness.A));
  EXPECT_EQ(j["B_N"], Rows(lam.stiffness.B));
  EXPECT_EQ(j["D_Nm"], Rows(lam.stiffness.D));
  const std::vector<std::pair<const char*, const material::LossFactorResult*>> losses = {
      {"loss_factor_bending", &w.bending}, {"loss_factor_torsion", &w.torsion}};
  for (const auto& [key, l] : losses) {
    EXPECT_EQ(j[key],
              (nlohmann::json{{"loss_factor", l->loss_factor},
                              {"longitudinal_energy_fraction", l->longitudinal_energy_fraction},
                              {"transverse_energy_fraction", l->transverse_energy_fraction},
                              {"shear_energy_fraction", l->shear_energy_fraction}}))
        << key;
  }
  EXPECT_EQ(j["tube"],
            (nlohmann::json{{"mean_radius_m", e.tube.mean_radius_m},
                            {"area_m2", e.tube.area_m2},
                            {"second_moment_m4", e.tube.second_moment_m4},
                            {"polar_moment_m4", e.tube.polar_moment_m4},
                            {"mass_per_length_kg_m", e.mass_per_length_kg_m},
                            {"first_pinned_bending_Hz", e.first_pinned_bending_Hz},
                            {"torsional_stiffness_Nm_rad", e.torsional_stiffness_Nm_rad}}));
  const section::TorsionalBucklingResult& b = e.buckling;
  // Without a design torque: no design_torque_Nm and no safety_factor.
  EXPECT_EQ(j["torsional_buckling"],
            (nlohmann::json{{"shell_long_drive_shaft_Nm", b.shell_long_drive_shaft_Nm},
                            {"shell_long_classical_Nm", b.shell_long_classical_Nm},
                            {"shell_Nm", b.shell_Nm},
                            {"greenhill_Nm", b.greenhill_Nm},
                            {"critical_Nm", b.critical_Nm},
                            {"governing", "shell"},
                            {"summary", "shell governs"}}));
}

TEST(LaminateResults, ADesignTorqueAddsItAndTheSafetyFactor) {
  LaminateStudyResults r = Distinct();
  r.nominal_layup.buckling.governing = section::BucklingMode::kGreenhill;
  r.design_torque_Nm = 2000.0;
  r.safety_factor = 1.75;
  const nlohmann::json b = AsWritten(ToJson(r))["nominal_layup"]["torsional_buckling"];
  EXPECT_EQ(b["governing"], "greenhill");
  EXPECT_EQ(b["design_torque_Nm"], 2000.0);
  EXPECT_EQ(b["safety_factor"], 1.75);
  EXPECT_EQ(b.size(), 9u);
}

}  // namespace
}  // namespace design::study
