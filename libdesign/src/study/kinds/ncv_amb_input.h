#pragma once
// Study-file readers shared by the Configuration I kinds (`amb_ncv_robust`,
// `pid_optimization`): the AMB–NCV driveline (the built-in Configuration I with overrides, or a
// driveline of the user's from [driveline] + [[ncv.joints]]), the PID controller and the
// operating box (Eq. 4.26 plus temperature). Private to the study kinds.

#include "design/robust/ncv_amb_driveline.h"
#include "design/robust/robust_stability.h"
#include "design/study/input.h"

namespace design::study {

/// The driveline of a Configuration I study:
///  - `[driveline]` without `segments` (or absent): robust::ConfigurationOneSpec() with the
///    overrides modes, torsion_damping_ratio, load_inertia_kg_m2, load_torque_speed_exponent,
///    sensor_offset_mm and the temperature sensitivities
///    bending/torsion_stiffness_percent_per_degF, damping_percent_per_degF;
///  - `[driveline]` with `segments`: the structure, `[[driveline.ambs]]` and an optional
///    `[driveline.controller]` (ReadAmbDriveline), the U-joint chain `[[ncv.joints]]` (name,
///    input_end and output_end {segment, x_m}, phase_deg, influence_v, influence_w) and the
///    model options above in `[ncv]`.
/// `*controller` is the study's PID controller: `[controller]` (kp_A_m > 0, kd_A_s_m,
/// ki_A_m_s ≥ 0: a pure PID with ideal amplifier) when the file has one or when the driveline
/// brings none, otherwise the driveline's `[driveline.controller]`.
robust::NcvAmbDrivelineSpec ReadNcvAmbDriveline(const Table& root,
                                                control::AxisControllerOptions* controller);

/// `[box]` speed_rpm, load_torque_Nm, misalignment_deg, temperature_deviation_degF? (each
/// {from, to, count} or an array), misalignment_plane_deg?; `*refine` from refine_speeds
/// (default true). Checked with OperatingBox::IsValid.
robust::OperatingBox ReadOperatingBox(const Table& box, bool* refine);

/// `[floquet]` multiplier_tolerance (1e-12 … 1e-3), method (floquet::MethodNames(), default
/// automatic) into `*options`; fields without a key keep their value.
void ReadFloquetOptions(const Table& floquet, floquet::FloquetOptions* options);

}  // namespace design::study
