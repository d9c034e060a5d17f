#include "design/study/results/laminate.h"

#include <cmath>

namespace design::study {
namespace {

nlohmann::json ModuliJson(const material::EquivalentModuli& m) {
  return {{"axial_modulus_Pa", m.axial_modulus_Pa},
          {"hoop_modulus_Pa", m.hoop_modulus_Pa},
          {"shear_modulus_Pa", m.shear_modulus_Pa},
          {"axial_hoop_poisson", m.axial_hoop_poisson}};
}

nlohmann::json LossJson(const material::LossFactorResult& r) {
  return {{"loss_factor", r.loss_factor},
          {"longitudinal_energy_fraction", r.longitudinal_energy_fraction},
          {"transverse_energy_fraction", r.transverse_energy_fraction},
          {"shear_energy_fraction", r.shear_energy_fraction}};
}

nlohmann::json MatrixJson(const Eigen::Matrix3d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return j;
}

}  // namespace

nlohmann::json ToJson(const LaminateStudyResults& r) {
  const LaminateLayupEvaluation& e = r.nominal_layup;
  const auto& w = e.wall;
  const auto& lam = w.laminate;
  nlohmann::json out;
  nlohmann::json& j = out["nominal_layup"];
  j["thickness_m"] = lam.stiffness.thickness_m;
  j["density_kg_m3"] = w.density_kg_m3;
  j["equivalent_isotropic"] = {
      {"youngs_modulus_Pa", w.youngs_modulus_Pa},
      {"shear_modulus_Pa", w.shear_modulus_Pa},
      {"hoop_modulus_Pa", w.hoop_modulus_Pa},
      {"stiffness_damping_s", w.stiffness_damping_s},
      {"damping_reference_frequency_Hz", w.damping_reference_frequency_Hz},
      {"note",
       "E* = 1/(t (A^-1)11), G* = 1/(t (A^-1)66) as thesis App. F; xi_n = "
       "eta_bending / (2 pi f_ref), the coefficient of C = xi K (Eq. A.3)"}};
  j["moduli_membrane"] = ModuliJson(lam.membrane);
  j["moduli_free_curvature"] = ModuliJson(lam.free_curvature);
  j["cost_of_neglecting_couplings"] = {
      {"axial_modulus_relative_difference", lam.axial_modulus_relative_difference},
      {"hoop_modulus_relative_difference", lam.hoop_modulus_relative_difference},
      {"shear_modulus_relative_difference", lam.shear_modulus_relative_difference}};
  j["couplings"] = {{"mid_plane_symmetric", lam.couplings.symmetric},
                    {"balanced", lam.couplings.balanced},
                    {"extension_bending", lam.couplings.extension_bending},
                    {"extension_shear", lam.couplings.extension_shear},
                    {"bending_twist", lam.couplings.bending_twist}};
  j["A_N_m"] = MatrixJson(lam.stiffness.A);
  j["B_N"] = MatrixJson(lam.stiffness.B);
  j["D_Nm"] = MatrixJson(lam.stiffness.D);
  j["loss_factor_bending"] = LossJson(w.bending);
  j["loss_factor_torsion"] = LossJson(w.torsion);
  j["tube"] = {{"mean_radius_m", e.tube.mean_radius_m},
               {"area_m2", e.tube.area_m2},
               {"second_moment_m4", e.tube.second_moment_m4},
               {"polar_moment_m4", e.tube.polar_moment_m4},
               {"mass_per_length_kg_m", e.mass_per_length_kg_m},
               {"first_pinned_bending_Hz", e.first_pinned_bending_Hz},
               {"torsional_stiffness_Nm_rad", e.torsional_stiffness_Nm_rad}};
  const auto& b = e.buckling;
  j["torsional_buckling"] = {
      {"shell_long_drive_shaft_Nm", b.shell_long_drive_shaft_Nm},
      {"shell_long_classical_Nm", b.shell_long_classical_Nm},
      {"shell_Nm", b.shell_Nm},
      {"greenhill_Nm", b.greenhill_Nm},
      {"critical_Nm", b.critical_Nm},
      {"governing", b.governing == section::BucklingMode::kShell ? "shell" : "greenhill"},
      {"summary", b.message}};
  if (std::isfinite(r.design_torque_Nm)) {
    j["torsional_buckling"]["design_torque_Nm"] = r.design_torque_Nm;
    j["torsional_buckling"]["safety_factor"] = r.safety_factor;
  }
  return out;
}

}  // namespace design::study
