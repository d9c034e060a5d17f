#pragma once
// AMBs and their feedback chain in the `[driveline]` table of a study file: the structural model
// of design/study/driveline_input.h plus `[[driveline.ambs]]` (thesis Ch. 2.9, Table 4.2 / 6.2)
// and `[driveline.controller]` (the decentralised PID of Eq. 4.7 with the loop elements of
// Table 7.3), read into design::robust::AmbSite and design::control::AxisControllerOptions.
//
//   [[driveline.ambs]]
//   name = "AMB1"                        # default "AMB<k>"
//   segment = "shaft 1"                  # actuator (coil) plane: required
//   x_m = 1.33
//   gap_um = 500                         # every other field optional, defaults of
//   backup_gap_um = 200                  # control::AmbOptions (thesis Table 4.2)
//   bias_current_A = 2.5
//   saturation_current_A = 5.3
//   force_constant_N_m2_A2 = 9.1e-6
//   peak_force_N = 445
//   rms_force_N = 311
//   control_axis_angle_deg = 45
//   sensor_offset_mm = 25.4              # sensor plane at x_m + offset (same segment)
//   rotor_mass_kg = 0.645                # the AMB rotor, added to the shaft as a rigid disk
//   rotor_length_mm = 37.5
//   rotor_polar_inertia_kg_m2 = 0
//   rotor_transverse_inertia_kg_m2 = 0
//
//   [driveline.controller]               # the same chain on every AMB axis
//   kp_A_m = 15000                       # required
//   kd_A_s_m = 175                       # required
//   ki_A_m_s = 1000                      # required
//   derivative_rolloff_Hz = 0            # 0: pure derivative (Eq. 4.7)
//   delay = { sample_rate_Hz = 10000, computation_samples = 1, pade_order = 2 }
//                                        # or { delay_s = 1.5e-4, pade_order = 2 }
//   low_pass = { corner_Hz = 800, damping_ratio = 0.707 }
//   lead_lag = { zero_Hz = 100, pole_Hz = 200 }
//   amplifier = { bandwidth_Hz = 550 }
//
//   [driveline.ambs.controller]          # optional, inside an AMB's entry: that AMB's chain;
//   kp_A_m = 12000                       # keys given replace the shared chain's (a filter
//                                        # block replaces the shared block); with no shared
//                                        # chain every AMB gives a complete one
//
// A chain per AMB is read only where the study kind asks for it (AmbChains::kPerAmb: the kinds
// whose models take one, design_optimization, rotordynamics and amb_frequency_response); the
// others apply one chain to every AMB and refuse an AMB's own with the line it is on.
//
// The AMB rotors and the sensor-plane nodes are added to `spec` (robust::AddAmbsToSpec); the
// AMBs' forces are not: they come from the closed loop (control::AssembleClosedLoop), or, for
// the analyses of a structural model, from AmbEquivalentBearings. The `amb_pd` bearing shortcut
// of driveline_input.h stays available for structural studies that need nothing else.

#include <vector>

#include "design/control/axis_controller.h"
#include "design/model/rotor_model.h"
#include "design/robust/amb_sites.h"
#include "design/study/driveline_input.h"
#include "design/study/input.h"

namespace design::study {

/// A driveline on AMBs read from a study file.
struct AmbDrivelineInput {
  /// The structure; `driveline.spec` already carries the AMB rotors and the actuator and sensor
  /// stations (robust::AddAmbsToSpec), and no AMB forces.
  DrivelineInput driveline;
  /// The bearings, in file order (axis 2k, 2k+1 of the closed loop belong to ambs[k]).
  std::vector<robust::AmbSite> ambs;
  /// The shared chain of every control axis (only meaningful when `ambs` is non-empty).
  control::AxisControllerOptions controller{};
  /// False when the file has no `[driveline.controller]` (then `controller` is the default).
  bool has_controller{false};
  /// One chain per AMB, in the order of `ambs`, when any AMB gives its own
  /// (`[driveline.ambs.controller]`); empty when every AMB takes `controller`. Also in
  /// `driveline.baseline.amb_controllers`.
  std::vector<control::AxisControllerOptions> amb_controllers{};
};

/// Whether a study kind takes a feedback chain per AMB.
enum class AmbChains {
  kShared,  ///< one chain on every AMB: an AMB's own `controller` table is refused
  kPerAmb,  ///< an AMB may give its own chain (AmbDrivelineInput::amb_controllers)
};

/// Reads `[driveline]` (the table passed in) with ReadDriveline, then `[[driveline.ambs]]` and
/// `[driveline.controller]` (required when there are AMBs, unless each gives its own chain and
/// `chains` allows that), and adds the AMBs to the spec. Throws StudyFileError naming file,
/// line, key and the allowed range.
AmbDrivelineInput ReadAmbDriveline(const Table& driveline, AmbChains chains = AmbChains::kShared);

/// Reads a controller table (the keys of `[driveline.controller]` above). With `base`, every
/// key is optional and a missing one keeps `base`'s value (an AMB's own chain over the shared
/// one).
control::AxisControllerOptions ReadAxisController(
    const Table& controller, const control::AxisControllerOptions* base = nullptr);

/// The AMBs of `input` seen as linear bearings at their actuator planes, for the analyses of a
/// structural model (modes, Campbell, unbalance): the collocated PD equivalent of each AMB's
/// chain (its own, or the shared `controller`),
///   k = k_i k_p − k_x,   c = k_i k_d   (isotropic, thesis Eq. 2.72–2.73 with u = −k_p y − k_d ẏ),
/// which leaves out the integrator (it only acts far below the first mode), the filters, the
/// amplifier, the delay and the sensor offset. Throws InputError naming the AMB if
/// k_i k_p ≤ k_x (no levitation). Empty when there are no AMBs.
std::vector<model::BearingSpec> AmbEquivalentBearings(const AmbDrivelineInput& input);

}  // namespace design::study
