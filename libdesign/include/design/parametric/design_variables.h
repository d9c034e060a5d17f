#pragma once
// Design variables of a parametric driveline and the builder that applies a design point to a
// baseline (thesis Ch. 5.5–5.6 and 8.2: layup, AMB placement and controller designed together).
//
// A variable names what it moves (a kind and a target: a material's plies, a segment's tube, an
// AMB, or the shared feedback chain), its bounds in SI units and its scale. Variables a study
// does not free keep the baseline's values. The builder is deterministic: the same baseline and
// values give a bit-identical Design.
//
//   std::vector<DesignVariable> vars = {
//       {"theta", VariableKind::kPlyAngle, "FMC", {0, 1}, 0.1745, 1.396},
//       {"x_amb2", VariableKind::kAmbPosition, "AMB2", {}, 2.5, 4.2}};
//   CheckVariables(baseline, vars, limits);              // throws InputError naming the variable
//   const Design d = ApplyDesign(baseline, vars, {0.9, 3.3});

#include <limits>
#include <string>
#include <vector>

#include "design/optimize/design_space.h"
#include "design/parametric/driveline.h"
#include "design/robust/harmonic_response.h"

namespace design::parametric {

/// What a design variable moves. Units are SI; the study-file edge converts.
enum class VariableKind {
  kPlyAngle,       ///< fibre angle of the listed plies [rad]; each keeps its baseline sign (±θ)
  kPlyThickness,   ///< thickness of each listed ply [m]
  kPlyCount,       ///< the listed (contiguous) plies repeated n times in place [-], integer
  kOuterDiameter,  ///< tube outer diameter of a segment [m]
  kWallThickness,  ///< wall of an isotropic tube segment [m]
  kAmbPosition,    ///< actuator plane of an AMB [m]; the sensor plane moves with it
  kSensorOffset,   ///< sensor-plane offset from the actuator plane [m]
  kProportionalGain,      ///< k_p of every axis, or of one AMB's two (target) [A/m]
  kDerivativeGain,        ///< k_d, likewise [A·s/m]
  kIntegralGain,          ///< k_I, likewise [A/(m·s)]
  kDerivativeRolloff,     ///< derivative roll-off corner, likewise [Hz]
  kAvcEffortWeight,       ///< w_eff of the adaptive vibration control (Eq. 4.23) [m²/A²]
  kAvcPerformanceWeight,  ///< w_perf of the adaptive vibration control [-]
  /// Length of a rotating segment [m]: the segments after it and everything on them (and on
  /// its far end) move with its far end; stations inside it keep their positions. Only for
  /// drivelines of rotating segments in series (no foundation beam), and not together with
  /// AMB-position variables (whose bounds are absolute positions).
  kSegmentLength,
  /// The regularising weights of the Configuration II H∞ synthesis (HinfWeights): ε_u on the
  /// control current and ε_w on the measurement noise [-], > 0. Shared (no target).
  kHinfControlWeight,
  kHinfNoiseWeight,
};

/// Name of a kind as written in study files ("ply_angle", "amb_position", ...).
const char* ToString(VariableKind kind);
/// Every kind's name, in enum order.
std::vector<std::string> VariableKindNames();
/// The kind called `name`; false if there is none.
bool VariableKindFromName(const std::string& name, VariableKind* kind);
/// The SI unit of a kind's values, for reports ("rad", "m", "A/m", ...).
const char* Unit(VariableKind kind);
/// False for the kinds that leave the structure (FE model, AMB sites, materials) unchanged:
/// controller gains, roll-off and the AVC weights. Models built from the structure may be
/// reused across designs that differ only in those (GridWorkspace).
bool IsStructural(VariableKind kind);

/// One design variable.
struct DesignVariable {
  std::string name;  ///< unique; the key in histories and reports
  VariableKind kind{VariableKind::kProportionalGain};
  /// What it moves: a material name (ply kinds), a segment name (tube kinds), an AMB name (AMB
  /// kinds, and the chain kinds k_p, k_d, k_I, roll-off of one AMB); empty for the chain every
  /// AMB shares and for the AVC weights.
  std::string target;
  std::vector<int> plies;  ///< ply kinds: indices into the material's layup, inner = 0
  double lower{0.0};       ///< lower bound [SI unit of the kind]
  double upper{1.0};       ///< upper bound, > lower (integers: inclusive)
  optimize::Scaling scaling{optimize::Scaling::kLinear};  ///< how a driver sees it
  /// Value of the first start; NaN: the baseline's value (clamped to the bounds is NOT done: a
  /// baseline outside the bounds is rejected so that nothing is silently moved).
  double initial{std::numeric_limits<double>::quiet_NaN()};
};

/// Physical limits the builder holds a design to (positions, spacing).
struct PlacementLimits {
  /// Smallest distance of an AMB actuator plane from a segment end that carries a coupling or a
  /// constraint (a joint or a support) [m], ≥ 0.
  double min_joint_clearance_m{0.1};
  /// Smallest distance between two AMB actuator planes [m], ≥ 0.
  double min_amb_spacing_m{0.2};
};

/// The AVC weights of a design (used by the adaptive-vibration-control evaluators).
using AvcWeights = robust::AvcWeights;

/// The regularising weights of the Configuration II H∞ problem (thesis Ch. 5.4; the defaults
/// are Config2SynthesisDefaults's, design/parametric/config2_hinf.h): the design-layer hinf_*
/// and savc_* evaluators synthesise each design's controller with these. ε_u prices control
/// current against the temperature channel, ε_w is the sensor noise (in measurement units).
struct HinfWeights {
  double control{1e-4};            ///< ε_u [-], > 0
  double measurement_noise{1e-4};  ///< ε_w [-], > 0
};

/// A resolved design point: the driveline it describes, its AVC weights and the weights of
/// its H∞ synthesis (Configuration II).
struct Design {
  Driveline driveline{};
  AvcWeights avc{};
  HinfWeights hinf{};
};

/// The baseline's value of `variable` (for ply kinds: of the first listed ply; count: 1).
/// Throws InputError if the target does not exist.
double BaselineValue(const Design& baseline, const DesignVariable& variable);

/// Checks the variables against the baseline before anything is computed: unique names, known
/// targets, ply indices in range, bounds finite, ordered and physical (angles within ±90°,
/// thicknesses and diameters positive, counts ≥ 1, gains ≥ 0 and > 0 for log scaling, an AMB's
/// bounds on its segment and at least `limits.min_joint_clearance_m` from its joints), and the
/// baseline value (or `initial`) inside the bounds. Throws design::InputError naming the
/// variable, the field and the allowed range.
void CheckVariables(const Design& baseline, const std::vector<DesignVariable>& variables,
                    const PlacementLimits& limits = {});

/// The design at `values` (one per variable, in order, in SI units; counts rounded to the
/// nearest integer). Throws InputError if a value is outside its bounds or the design is not a
/// valid driveline (e.g. a wall thicker than the radius).
Design ApplyDesign(const Design& baseline, const std::vector<DesignVariable>& variables,
                   const std::vector<double>& values);

/// The optimisation space of `variables`: ply counts as discrete parameters (every integer of
/// the bounds), the others continuous, in variable order within each group.
optimize::DesignSpace MakeDesignSpace(const Design& baseline,
                                      const std::vector<DesignVariable>& variables);

/// The per-variable values of an optimisation point of MakeDesignSpace(variables).
std::vector<double> VariableValues(const std::vector<DesignVariable>& variables,
                                   const optimize::DesignPoint& point);

/// The optimisation point of MakeDesignSpace(variables) holding `values` (one per variable, in
/// order): the inverse of VariableValues.
optimize::DesignPoint MakeDesignPoint(const std::vector<DesignVariable>& variables,
                                      const std::vector<double>& values);

/// Smallest clearance of the AMB actuator planes: min over AMBs of the distance to the nearest
/// joint or support end of its segment and to every other AMB on the same shaft line, minus the
/// corresponding limit [m]; ≥ 0 means the placement respects `limits`. +∞ without AMBs.
double AmbPlacementClearance(const Driveline& driveline, const PlacementLimits& limits);
/// The same for AMB sites on any rotor structure (e.g. a robust::NcvAmbDrivelineSpec's).
double AmbPlacementClearance(const model::RotorSpec& structure,
                             const std::vector<robust::AmbSite>& ambs,
                             const PlacementLimits& limits);

}  // namespace design::parametric
