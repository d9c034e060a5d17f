#pragma once
// The `[driveline]` table of a study file: the structural model (segments, materials, couplings,
// disks, bearings, dampers, constraints) as design::model::RotorSpec, read and validated with
// file/line messages. Shared by every study kind that needs a rotor, and usually kept in a file
// of its own that studies `include`.
//
//   [driveline]
//   element = "rayleigh"                 # euler_bernoulli | rayleigh | timoshenko (default)
//   [[driveline.materials]]              # isotropic; or [[driveline.laminates]], whose plies
//   name = "aluminium"                   # give E*, G*, xi by CLT (design/study/laminate_input.h)
//   density_kg_m3 = 2800
//   youngs_modulus_GPa = 75
//   shear_modulus_GPa = 27
//   stiffness_damping_s = 0              # xi of C = xi K; or loss_factor at loss_frequency_Hz
//   [[driveline.segments]]
//   name = "shaft 1"                     # referred to by couplings, disks, bearings
//   start_m = 0.0
//   length_m = 3.335
//   outer_diameter_m = 0.1143
//   wall_mm = 1.651                      # omit for a solid shaft; never for a laminate (its
//   material = "aluminium"               # layup is the wall)
//   elements = 8
//   rotating = true                      # false: a foundation (tail boom) beam
//   [[driveline.couplings]]  from = "shaft 1", to = "shaft 2", type = "pinned" | "rigid" |
//   "flexible"
//   [[driveline.disks]]      segment, x_m, mass_kg, polar_inertia_kg_m2, transverse_inertia_kg_m2
//   [[driveline.bearings]]   segment, x_m, stiffness_N_m (or stiffness_yy/zz/yz/zy_N_m),
//                            damping_N_s_m (likewise), axial_stiffness_N_m,
//                            torsional_stiffness_Nm_rad
//   [[driveline.dampers]]    segment, x_m, damping_N_s_m
//   [[driveline.constraints]] segment, x_m, dofs = ["axial", "torsion", "lateral_y", ...]

#include <string>
#include <vector>

#include "design/model/rotor_model.h"
#include "design/parametric/driveline.h"
#include "design/study/input.h"

namespace design::study {

/// A driveline read from a study file.
struct DrivelineInput {
  model::RotorSpec spec;  ///< the structure, sections at the nominal temperature
  model::BuildOptions build;
  /// The same driveline as a parametric baseline: materials (isotropic or laminated), each
  /// tube's geometry, and (filled by ReadAmbDriveline) the AMBs and their chain. `spec` is
  /// parametric::StructureAt(baseline, 0, false) as read (bit-identical).
  parametric::Driveline baseline;
  std::vector<std::string> segment_names;  ///< index = segment index of `spec`

  /// Segment index by name; -1 when absent.
  int SegmentIndex(const std::string& name) const;
};

/// Reads `[driveline]` (the table passed in). Throws StudyFileError naming file, line and key.
DrivelineInput ReadDriveline(const Table& driveline);

/// Reads a station `{segment = "...", x_m = ...}` from `table` (keys `segment`, `x_m`), checking
/// that the position lies on the segment.
model::Station ReadStation(const Table& table, const DrivelineInput& driveline);

/// Parses a DOF name ("axial", "lateral_y", "lateral_z", "torsion", "rotation_y", "rotation_z").
model::Dof ReadDof(const Table& table, std::string_view key);

}  // namespace design::study
