#pragma once
// Study-file readers shared by the Configuration I kinds (`amb_ncv_robust`,
// `pid_optimization`; the nominal checks also by `design_optimization`): the AMB–NCV driveline (the
// built-in Configuration I with overrides, or a driveline of the user's from [driveline] +
// [[ncv.joints]]), the PID controller and the operating box (Eq. 4.26 plus temperature). Private to
// the study kinds.

#include "design/control/frequency_placement.h"
#include "design/control/synchronous_response.h"
#include "design/parametric/driveline.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/robust/robust_stability.h"
#include "design/study/driveline_input.h"
#include "design/study/input.h"

namespace design::study {

/// The driveline of a Configuration I study:
///  - `[driveline]` without `segments` (or absent): the built-in Configuration I
///    (ConfigurationOneSpec(), design/study/configuration_one.h) with the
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

/// `[ncv]` of a driveline read from a file (`driveline`): the U-joint chain `[[ncv.joints]]`
/// (name, input_end and output_end {segment, x_m}, phase_deg, influence_v, influence_w; ≥ 1)
/// and the model options modes, torsion_damping_ratio, load_inertia_kg_m2,
/// load_torque_speed_exponent — with `temperature_law` also the linear temperature
/// sensitivities — into `*spec` (other fields untouched).
void ReadNcvChain(const Table& ncv, const DrivelineInput& driveline, bool temperature_law,
                  robust::NcvAmbDrivelineSpec* spec);
/// `[ncv]` of a file-read parametric driveline (the chain without per-degree keys: the
/// temperature law is the materials'), set as `driveline->ncv`. The checks that need the model
/// (a modal truncation through a repeated frequency, a joint off the structure) fail at the key
/// that set it.
void ReadNcvCouplings(const Table& ncv, const DrivelineInput& input,
                      parametric::Driveline* driveline);
/// `[box]` speed_rpm, load_torque_Nm, misalignment_deg, temperature_deviation_degF? (each
/// {from, to, count} or an array), misalignment_plane_deg?; `*refine` from refine_speeds
/// (default true). Checked with OperatingBox::IsValid.
robust::OperatingBox ReadOperatingBox(const Table& box, bool* refine);

/// `[floquet]` multiplier_tolerance (1e-12 … 1e-3), method (floquet::MethodNames(), default
/// automatic) into `*options`; fields without a key keep their value.
void ReadFloquetOptions(const Table& floquet, floquet::FloquetOptions* options);

/// `[imbalance]`: midspan_eccentricity_m (Eq. 4.5) or grade_mm_s (ISO 21940-11) with
/// service_speed_rpm? (default `top_speed_rad_s`), segment_phases_deg?, uniform_speeds,
/// static_correction (when `static_correction` is not null) into the outputs; fields without a
/// key keep their value. The sweep's speeds are the caller's.
void ReadReferenceImbalance(const Table& imbalance, double top_speed_rad_s,
                            robust::ReferenceImbalance* reference,
                            control::SynchronousSweepOptions* sweep, bool* static_correction);

/// `[frequency_placement]`: operating_speed_rpm, band_percent, band_points, orders,
/// max_frequency_Hz (0: automatic), max_damping_ratio into `*options`.
void ReadFrequencyPlacement(const Table& placement, control::FrequencyPlacementOptions* options);

/// What a Floquet point of Configuration I costs, in CPU seconds, by shaft speed and
/// misalignment (bilinear in a measured table, constant beyond it): up to ~120x more at low
/// speed and large misalignment (a period pi/Omega holds many oscillations of the stiff AMB loop;
/// the coupling terms are strongly periodic) than at high speed without misalignment. The box
/// sweeps give it as SweepSpec::relative_cost so that they compute the costly points first.
double ConfigurationOnePointCost(const robust::DrivelineOperatingPoint& p);

class PointParts;

/// robust::EvaluateRobustStability of one design over its box with every box point evaluation
/// a journalled part of the sweep point being computed (SweepInParts, design/study/sweep.h):
/// part key 2 × box index + pass, values the exponent, its error estimate, the verdict, whether
/// it converged and whether it was decided early — all the box loop reads. A design of a
/// full-box map that was interrupted then resumes at its first unsaved box point, with the same
/// result bit for bit.
robust::RobustStabilityResult JournalledRobustStability(
    const robust::NcvAmbDriveline& driveline, const robust::OperatingBoxKinematics& kinematics,
    const control::AmbFeedback& feedback, const robust::RobustStabilityOptions& options,
    robust::StabilityWorkspace* workspace, PointParts* parts);

}  // namespace design::study
