#pragma once
// A misaligned driveline held by its AMBs, statically: where a rigidly coupled shaft (the
// one-piece FMC driveline of thesis Ch. 5) has no flexible couplings to take a misalignment, the
// shaft bends through the AMBs (thesis Ch. 8, Fig. 8.1). Each AMB stator sits off the couplings'
// line: its coil plane by δ_j, and, tilted by β_j, its sensor plane (d_j beyond) by
// δ_j + β_j d_j; with integral action in the loop the static sensor error is zero, so the rotor
// sits on the stator's line at the sensor plane, and the AMBs supply whatever static force that
// takes.
//
// Unknowns q (the FE model's reduced DOFs) and the static control currents i_j (two per AMB):
//   K q = Σ_j A_jᵀ (k_i i_j + k_x (A_j q − δ_j))      (the AMB force law, Eq. 2.72; i_j in
//                                                      model axes, rotated to the control axes)
//   S_j q = δ_j + β_j d_j                              (integral action: no sensor error)
// with A_j, S_j the actuator- and sensor-plane rows. Reported per AMB: the static force, the
// control current, the rotor's offset from its stator at the coil plane (non-zero where the
// shaft is curved between the sensor and coil planes: the internal clearance Fig. 8.1 shows
// being used up although the sensor sees none), and the shaft curvature there; over the shaft
// the largest curvature and surface bending strain κ r_o (r_o of the circular tube from the
// section's A and I). Linear statics: gravity and other loads are not included (superpose them).
//
//   const StaticAlignment a = SolveStaticAlignment(model, sites, placements, offsets);
//   a.ambs[1].control_current_A.cwiseAbs().maxCoeff();   // AMB2's static current

#include <Eigen/Core>
#include <vector>

#include "design/control/amb_placement.h"
#include "design/model/rotor_model.h"
#include "design/robust/amb_sites.h"

namespace design::robust {

/// Where an AMB's stator sits against the couplings' line (y and z components).
struct StatorPosition {
  Eigen::Vector2d offset_m{Eigen::Vector2d::Zero()};  ///< of the coil plane [m]
  Eigen::Vector2d slope{Eigen::Vector2d::Zero()};     ///< of the stator's axis [rad]
};

/// One AMB's static state (y and z components).
struct AmbStaticState {
  Eigen::Vector2d force_N{Eigen::Vector2d::Zero()};  ///< on the rotor, coil plane
  /// Static control current i_c of each control axis (b2, b3 of control::AmbOptions) [A].
  Eigen::Vector2d control_current_A{Eigen::Vector2d::Zero()};
  Eigen::Vector2d coil_plane_offset_m{Eigen::Vector2d::Zero()};  ///< rotor − stator, coil plane
  double curvature_per_m{0.0};  ///< |κ| of the shaft at the coil plane's node
};

/// The static solution.
struct StaticAlignment {
  std::vector<AmbStaticState> ambs;  ///< in site order
  Eigen::VectorXd displacement;      ///< q [reduced DOFs]
  double max_curvature_per_m{0.0};   ///< over every element end of the rotating shaft
  double max_surface_strain{0.0};    ///< κ r_o there [-]
  double max_strain_x_m{0.0};        ///< where the largest surface strain is [m]
  /// Per segment of the model: the largest curvature over its element ends [1/m] (0 for a
  /// segment that does not rotate).
  std::vector<double> segment_max_curvature_per_m;
};

/// The stators of an AMB line misaligned against the couplings' line, along model y: tilted by
/// `angle_rad` about x = 0 and offset by `offset_m` (δ_j = offset + angle · x_j with x_j the
/// coil plane, slope β_j = angle).
std::vector<StatorPosition> MisalignedStators(const std::vector<AmbSite>& sites, double angle_rad,
                                              double offset_m);

/// Solves the static alignment of `model` with the AMBs `sites` at `placements` (FE DOFs, from
/// PlaceAmbs) whose stators are at `stators` (one per site). Throws InputError
/// for mismatched sizes or a singular system (no static equilibrium: e.g. a mechanism the AMBs
/// do not hold).
StaticAlignment SolveStaticAlignment(const model::RotorModel& model,
                                     const std::vector<AmbSite>& sites,
                                     const std::vector<control::AmbPlacement>& placements,
                                     const std::vector<StatorPosition>& stators);

}  // namespace design::robust
