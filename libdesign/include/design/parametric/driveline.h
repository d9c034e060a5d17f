#pragma once
// The baseline of a parametric driveline: the structure with each tube segment described by its
// material and geometry (not by a resolved section), the AMBs and the feedback chain. The
// builder (design/parametric/design_variables.h) changes a copy of it at a design point, and
// StructureAt turns it into a model::RotorSpec at an operating point's temperature deviation:
//
//   layup ──CLT (App. F)──► E*, G*, ξn ──Eq. 5.3 at δT──► E, G, ξ ──tube geometry──► BeamSection
//   AMB positions ──────────────────────────────────────► stations (nodes) + AMB rotor disks
//
// Every consumer of a driveline (studies, evaluators, the Configuration I/II closed loops) reads
// its structure through this one path, so that a ply angle or a temperature reaches the model
// the same way everywhere.

#include <optional>
#include <string>
#include <vector>

#include "design/control/axis_controller.h"
#include "design/control/closed_loop.h"
#include "design/material/shaft_material.h"
#include "design/model/rotor_model.h"
#include "design/robust/amb_sites.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/section/tube.h"

namespace design::parametric {

/// How a segment's section is obtained.
struct SegmentWall {
  /// Index into Driveline::materials; −1: the segment's section in `structure` is used as given
  /// (a foundation beam, or a section from another source).
  int material{-1};
  double outer_diameter_m{};  ///< tube outer diameter [m], > 0
  /// Wall thickness [m], (0, outer_diameter_m/2]; outer_diameter_m/2 is a solid shaft. For a
  /// laminated material the layup's thickness is used instead (this field is then ignored).
  double wall_thickness_m{};
};

/// The U-joint (NCV) couplings of a driveline whose dynamics are periodic under misalignment
/// and load torque (Configuration I, thesis Ch. 4): where the joints sit and how the reduced
/// periodic model is made. It is kept as an robust::NcvAmbDrivelineSpec whose `rotor`, `build`
/// and `ambs` stay empty (the driveline's own structure at the operating temperature, build
/// options and AMBs fill them, NcvSpecAt) and whose per-kelvin temperature sensitivities are
/// zero (the temperature law is the materials', Eq. 5.3).
struct NcvCouplings {
  robust::NcvAmbDrivelineSpec chain{};  ///< joints, J_L, torque law, retained modes, damping
};

/// The baseline driveline.
struct Driveline {
  /// Segments, couplings, disks, bearings, dampers, constraints, without the AMBs. The sections
  /// of segments whose wall names a material are recomputed by StructureAt.
  model::RotorSpec structure{};
  model::BuildOptions build{};                       ///< element theory, station tolerance
  std::vector<material::ShaftMaterial> materials{};  ///< referred to by SegmentWall::material
  std::vector<SegmentWall> walls{};                  ///< one per structure.segments
  std::vector<robust::AmbSite> ambs{};               ///< actuator planes and bearing data
  control::AxisControllerOptions controller{};       ///< the chain of every AMB axis
  /// Per-AMB chains, one per entry of `ambs` in order, where the AMBs differ (a per-AMB design
  /// variable fills it from `controller`); empty: every AMB runs `controller`.
  std::vector<control::AxisControllerOptions> amb_controllers{};
  /// The U-joint chain; absent: a driveline without NCV couplings (no periodic terms, and the
  /// Floquet evaluators refuse it).
  std::optional<NcvCouplings> ncv{};

  /// Index of the material called `name`; −1 when absent.
  int MaterialIndex(const std::string& name) const;
  /// Index of the segment called `name`; −1 when absent.
  int SegmentIndex(const std::string& name) const;
  /// Index of the AMB called `name`; −1 when absent.
  int AmbIndex(const std::string& name) const;
  /// Sizes agree, every wall's material exists and is valid, the geometry is a tube, the AMBs
  /// lie on rotating segments, the NCV joints (if any) name existing segments and the chain
  /// leaves rotor, AMBs and temperature sensitivities to the driveline. Names the bad entry in
  /// `error`.
  bool IsValid(std::string* error) const;
};

/// The tube of segment `segment` as built: the laminate's wall thickness for a laminated
/// material. Throws InputError if the wall names no material.
section::TubeSection SegmentTube(const Driveline& driveline, int segment);

/// The beam section of a tube of `tube` geometry made of a material in state `state`: area,
/// second and polar moments of the tube, E, G, ρ and ξ of the state, and Cowper's Timoshenko
/// shear coefficient with ν = state.BeamPoissonRatio() held inside Cowper's domain [−0.99, 0.5]
/// (a laminate's E*/(2G*) − 1 is not a Poisson ratio and can leave it; see driveline.cc).
model::BeamSection TubeBeamSection(const material::ShaftMaterialState& state,
                                   const section::TubeSection& tube);

/// The structure at a temperature deviation δT [K] (Eq. 5.3 applied to every material): the
/// sections recomputed from the materials, and, when `with_ambs`, the AMBs added
/// (robust::AddAmbsToSpec: actuator and sensor stations, AMB rotors as disks). Throws
/// InputError naming the bad entry.
model::RotorSpec StructureAt(const Driveline& driveline, double temperature_deviation_K = 0.0,
                             bool with_ambs = true);

/// The AMB–NCV driveline of `driveline` at a temperature deviation δT [K]: its NCV chain with
/// the structure at δT (StructureAt without AMBs), its build options and its AMBs (the model
/// adds their stations and rotors). Throws InputError if the driveline has no NCV couplings or
/// the result is not a valid robust::NcvAmbDrivelineSpec.
robust::NcvAmbDrivelineSpec NcvSpecAt(const Driveline& driveline,
                                      double temperature_deviation_K = 0.0);

/// The chain of every AMB of `driveline`, in the order of its `ambs` (`controller` for each
/// when `amb_controllers` is empty).
std::vector<control::AxisControllerOptions> AmbControllers(const Driveline& driveline);

/// The decentralised feedback of `driveline`'s AMBs at `placements` (one per AMB, in order):
/// AMB k's chain on both of its axes. With one shared chain it is control::UniformFeedback.
control::AmbFeedback DrivelineFeedback(const Driveline& driveline,
                                       const std::vector<control::AmbPlacement>& placements);

/// The parametric driveline of a reduced-model specification (e.g. study::ConfigurationOneSpec):
/// its structure with the sections as given (no named material, so nothing depends on
/// temperature), build options, AMBs and U-joint chain; `controller` as the shared chain. The
/// inverse of NcvSpecAt at δT = 0.
Driveline DrivelineFromNcvSpec(const robust::NcvAmbDrivelineSpec& spec,
                               const control::AxisControllerOptions& controller = {});

/// Mass of the rotating tube segments Σ ρ A L [kg] (the shafting of Table 7.4; AMB rotors,
/// disks and foundation beams excluded).
double ShaftMass(const Driveline& driveline);

}  // namespace design::parametric
