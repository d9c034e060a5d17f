#pragma once
// AMBs on a driveline finite-element model: where their actuator and sensor planes are, the AMB
// rotors they add to the shaft, and the placement matrices (design::control::AmbPlacement) that
// the closed-loop assembly takes, in FE DOFs or in modal coordinates q = Φ η (thesis Ch. 2.9,
// Eq. 2.73–2.75, Table 4.2: the coil–sensor offset d_sens makes the loop non-collocated).
//
// Usage:
//   std::vector<AmbSite> sites = {{"AMB1", {0, 1.33}, control::AmbOptions{}}, ...};
//   AddAmbsToSpec(sites, &spec);                 // sensor-plane nodes + AMB rotors as disks
//   const model::RotorModel model = model::BuildRotorModel(spec);
//   const auto placements = PlaceAmbs(model, sites);          // FE DOFs
//   const auto modal = PlaceAmbs(model, sites, reduction.basis);  // modal coordinates

#include <Eigen/Core>
#include <string>
#include <vector>

#include "design/control/amb_placement.h"
#include "design/model/rotor_model.h"

namespace design::robust {

/// One radial AMB on a driveline model.
struct AmbSite {
  std::string name;           ///< for messages and reports ("AMB1")
  model::Station at;          ///< actuator (coil) plane on a rotating segment
  control::AmbOptions amb{};  ///< bearing data; amb.sensor_offset_m places the sensor plane

  /// Sensor plane: `at` moved by amb.sensor_offset_m along +x (same segment).
  model::Station SensorStation() const { return {at.segment, at.x_m + amb.sensor_offset_m}; }
  /// Checks the AMB data and that both planes lie on segment `at.segment` of `spec`; names the
  /// site and the bad field.
  bool IsValid(const model::RotorSpec& spec, std::string* error) const;
};

/// Adds to `spec` what the AMBs bring to the structure: a node at every actuator and sensor
/// plane (RotorSpec::extra_stations) and each AMB rotor as a rigid disk at its actuator plane
/// (amb.rotor_mass_kg, rotor_polar_inertia_kg_m2, rotor_transverse_inertia_kg_m2). Throws
/// InputError naming the site if a site is invalid.
void AddAmbsToSpec(const std::vector<AmbSite>& sites, model::RotorSpec* spec);

/// The placements of `sites` on `model`: actuator rows DofRow(at, kLateralY / kLateralZ) and
/// sensor rows at SensorStation(), both multiplied by `basis` when it is non-empty (modal
/// coordinates q = Φ η; basis is num_dofs × n_modes). Throws InputError if a plane has no node
/// (call AddAmbsToSpec before building the model) or the basis has the wrong number of rows.
std::vector<control::AmbPlacement> PlaceAmbs(const model::RotorModel& model,
                                             const std::vector<AmbSite>& sites,
                                             const Eigen::MatrixXd& basis = {});

}  // namespace design::robust
