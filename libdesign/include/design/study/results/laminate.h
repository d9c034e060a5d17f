#pragma once
// The typed result of a `laminate` study (what classical lamination theory says about a tube
// wall, thesis Ch. 5.2, App. F) and its results.json form, written once. The ply-angle sweep
// goes to ply_angle_sweep.csv, not here.

#include <limits>
#include <nlohmann/json.hpp>

#include "design/material/equivalent_wall.h"
#include "design/section/torsional_buckling.h"
#include "design/section/tube.h"

namespace design::study {

/// Everything the study reports for one layup on the study's tube.
struct LaminateLayupEvaluation {
  material::EquivalentWall wall{};              ///< the laminate and its equivalent isotropic wall
  section::TubeProperties tube{};               ///< the tube's section properties
  section::TorsionalBucklingResult buckling{};  ///< shell and Greenhill buckling torques
  double mass_per_length_kg_m{};                ///< ρ A [kg/m]
  /// First pinned–pinned Euler–Bernoulli bending frequency (π / 2L²) √(EI / ρA) [Hz].
  double first_pinned_bending_Hz{};
  double torsional_stiffness_Nm_rad{};  ///< G* J / L [N·m/rad]
};

/// What a `laminate` study found for its nominal layup.
struct LaminateStudyResults {
  LaminateLayupEvaluation nominal_layup{};  ///< the layup as given
  /// The design torque as given, NaN when the study gives none [N·m].
  double design_torque_Nm{std::numeric_limits<double>::quiet_NaN()};
  /// critical buckling torque / design torque, NaN without a design torque [-].
  double safety_factor{std::numeric_limits<double>::quiet_NaN()};
};

/// {nominal_layup: {thickness_m, density_kg_m3, equivalent_isotropic {...}, moduli_membrane,
/// moduli_free_curvature, cost_of_neglecting_couplings, couplings, A_N_m, B_N, D_Nm (3x3 rows),
/// loss_factor_bending, loss_factor_torsion, tube {...}, torsional_buckling {..., and
/// design_torque_Nm, safety_factor when a design torque is given}}}.
nlohmann::json ToJson(const LaminateStudyResults& r);

}  // namespace design::study
