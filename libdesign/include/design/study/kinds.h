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

}  // namespace design::study
