#pragma once
// The model parameters of a design that its design variables do not free and the source data
// often do not state — a damping ratio chosen by the modeller, a loss factor, AMB data, the load
// inertia, U-joint phases — by name, with a setter: what a sensitivity study perturbs
// (sensitivity.h) and what the uncertainty grid can take as axes (EvaluatorSettings::
// perturbations). Every AMB parameter moves all AMBs by the same factor. Names:
//   torsion_damping_ratio           ζ_φ of the U-joint chain's torsion modes [-]
//   material_damping:<material>     ξ of C = ξK of an isotropic material [s] (∝ loss factor)
//   material_density:<material>     ρ of an isotropic material [kg/m³]
//   amb_rotor_mass                  every AMB's rotor mass [kg] (scaled together)
//   amb_rotor_polar_inertia         every AMB's rotor polar inertia [kg·m²]
//   amb_rotor_transverse_inertia    every AMB's rotor transverse inertia [kg·m²]
//   amb_sensor_offset               every AMB's sensor offset from the coil plane [m]
//   amb_force_constant              every AMB's force constant G_b [N·m²/A²] (k_i, k_x ∝ G_b)
//   amb_bias_current                every AMB's bias current [A] (k_i ∝ i_b, k_x ∝ i_b²)
//   amb_gap                         every AMB's nominal air gap [m] (k_i ∝ 1/g², k_x ∝ 1/g³)
//   load_inertia                    J_L of the U-joint chain [kg·m²]
//   joint_phase:<joint>             ψ of a U-joint [rad] (absolute)

#include <functional>
#include <string>
#include <vector>

#include "design/parametric/design_variables.h"

namespace design::parametric {

/// One model parameter of a design.
struct ModelParameter {
  std::string name;  ///< as written in study files (see the file comment)
  std::string unit;  ///< SI unit of the value
  double nominal{0.0};
  /// Perturbed relatively (value = nominal (1 ± h)) or absolutely (nominal ± h).
  bool relative{true};
  /// Sets the value in a design (the nominal design's copy).
  std::function<void(Design*, double)> set{};
};

/// The names FindModelParameter understands (with ":<name>" where a material or joint is named).
std::vector<std::string> ModelParameterNames();

/// The parameter `name` of `design`. Throws InputError for an unknown name, a material or joint
/// that does not exist (or a laminate: its damping comes from the layup), a parameter the design
/// does not have (no U-joint chain, no AMBs) or a relative parameter whose value is 0.
ModelParameter FindModelParameter(const Design& design, const std::string& name);

}  // namespace design::parametric
