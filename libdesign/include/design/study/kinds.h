#pragma once
// Factories of the study kinds shipped with the toolkit (collected by BuiltinStudies()).

#include <memory>

#include "design/study/study_kind.h"

namespace design::study {

/// `kind = "laminate"`: CLT engineering constants, loss factors, equivalent damping,
/// temperature law and torsional buckling of a composite tube wall, with a ply-angle sweep.
std::unique_ptr<StudyKind> MakeLaminateStudyKind();

/// `kind = "ncv_stability"`: thesis Ch. 3 nominal whirl speeds and Floquet stability maps of the
/// non-dimensional two-segment U-joint driveline (design/robust/two_segment_driveline.h).
std::unique_ptr<StudyKind> MakeNcvStabilityStudyKind();

/// `kind = "rotordynamics"`: modes, damped modes, Campbell diagram with critical speeds and
/// separation margins, unbalance response with API 684 amplification factors.
std::unique_ptr<StudyKind> MakeRotordynamicsStudyKind();

/// `kind = "floquet"`: multipliers, exponents and the verdict of a user's periodic system.
std::unique_ptr<StudyKind> MakeFloquetStudyKind();

/// `kind = "amb_frequency_response"`: AMB closed loop at a speed: FRFs, sensitivity per axis
/// with ISO 14839-3 zones, closed-loop modes, modal-reduction convergence.
std::unique_ptr<StudyKind> MakeAmbFrequencyResponseStudyKind();
/// Configuration I (thesis Ch. 4): AMB-NCV driveline under PID, robust Floquet stability.
std::unique_ptr<StudyKind> MakeAmbNcvRobustStudyKind();
/// `kind = "pid_optimization"`: Configuration I PID gains optimised for the robust margin.
std::unique_ptr<StudyKind> MakePidOptimizationStudyKind();
/// `kind = "design_optimization"`: named design variables of a parametric driveline (layup,
/// tube, AMB placement, controller) optimised for a named objective under named constraints.
std::unique_ptr<StudyKind> MakeDesignOptimizationStudyKind();
/// `kind = "avc"`: Configuration I under PID + MHAVC: convergence per operating point, robust
/// convergence and converged levels per effort weight (harmonic balance).
std::unique_ptr<StudyKind> MakeAvcStudyKind();
/// `kind = "avc_simulation"`: Configuration I under PID + sampled MHAVC in the time domain
/// (design/robust/avc_simulation_case.h): histories, orbits, harmonics, against the prediction.
std::unique_ptr<StudyKind> MakeAvcSimulationStudyKind();
/// `kind = "hinf"`: H∞ synthesis of a user's generalised plant (design/hinf/synthesis.h): γ,
/// the controller, the closed-loop norm checked two ways, the closed loop's singular values.
std::unique_ptr<StudyKind> MakeHinfStudyKind();
/// `kind = "config2_hinf"`: Configuration II (thesis Ch. 5.4) on a driveline file: the H∞
/// feedback minimising the temperature channel (design/parametric/config2_hinf.h), γ,
/// δT_stab = 1/γ, the exact temperature margins, and the controller's margins vs speed.
std::unique_ptr<StudyKind> MakeConfig2HinfStudyKind();

}  // namespace design::study
