#pragma once
// Static load cases and the coupling-misalignment influence coefficients in a study file
// (thesis Ch. 2.4, Eq. 2.9, 2.60-2.64, Table 4.3): gravity at a g-level and steady point and
// line loads, solved for the static equilibrium (design/analysis/static_equilibrium.h), and the
// influence coefficients either computed from one load case or a combination
// (design/analysis/misalignment.h) or given directly. Both paths give the same
// analysis::MisalignmentInfluence.
//
//   [static]
//   speed_rpm = 0                                   # K(Omega) of the solve
//   [[static.load_cases]]
//   name = "gravity"
//   gravity_direction = [0, -1, 0]                  # model axes; normalised
//   g_level = 1.0                                   # multiples of 9.80665 m/s^2
//   [[static.load_cases.point_loads]]  segment, x_m, force_N = [Fx, Fy, Fz], moment_Nm = [...]
//   [[static.load_cases.line_loads]]   segment, start_m, end_m, start_N_m = [...], end_N_m = [...]
//
//   [static.influence]                              # either computed ...
//   load_case = "gravity"                           # or amplitudes = [1.0, 0.5] (one per case)
//   [[static.influence.joints]]  name, type = "coupling" (from, to segment names)
//                                | "slope" (segment, x_m, shaft_side = "output" | "input": the
//                                shaft is the joint's output side, e.g. joint A, or its input
//                                side, e.g. joint C) | "relative" (from = {segment, x_m},
//                                to = {segment, x_m})
//   overall = { type = "chord", a = {segment, x_m}, b = {segment, x_m} }   # optional; default:
//                                                   # the sum of the joint angles
//   [static.influence]                              # ... or given (Table 4.3)
//   joints = ["A", "B", "C"]
//   c_v = [0.748, 0.498, 0.249]
//   c_w = [0.735, 0.458, 0.231]
//   source = "thesis Table 4.3"

#include <string>
#include <vector>

#include "design/analysis/misalignment.h"
#include "design/model/static_load.h"
#include "design/study/driveline_input.h"
#include "design/study/input.h"

namespace design::study {

/// How the influence coefficients are obtained.
struct InfluenceInput {
  bool present{false};  ///< false: no [static.influence]
  bool given{false};    ///< true: `given` holds them; false: computed from the load cases
  analysis::MisalignmentInfluence given_coefficients;
  /// Computed path: the joint and overall angle definitions (stations, not yet rows: the rows
  /// need the built model; see BuildAngles).
  struct Angle {
    std::string name;
    std::string type;  ///< "coupling" | "slope" | "relative" | "chord" | "" (sum of joints)
    int coupling{-1};
    bool negate{false};  ///< "slope" with shaft_side = "input": the angle is minus the slope
    model::Station a{}, b{};
  };
  std::vector<Angle> joints;
  Angle overall;
  Eigen::VectorXd amplitudes;  ///< one per load case
};

/// `[static]` of a study file.
struct StaticInput {
  bool present{false};
  double speed_rad_s{0};
  std::vector<model::StaticLoadCase> load_cases;
  InfluenceInput influence;
};

/// Reads `[static]` from `root` (absent: present = false). Adds the stations it names to
/// `driveline->spec.extra_stations`. Throws StudyFileError naming file, line and key.
StaticInput ReadStatic(const Table& root, DrivelineInput* driveline);

/// The angle observations of `influence` on a built model (joints, then overall).
std::vector<analysis::AngleObservation> BuildAngles(const model::RotorModel& model,
                                                    const InfluenceInput& influence,
                                                    analysis::AngleObservation* overall);

/// The influence coefficients: the given ones, or computed (Eq. 2.63-2.64) from the load cases
/// combined with `influence.amplitudes`. Throws InputError if the static solve fails.
analysis::MisalignmentInfluence ResolveInfluence(const model::RotorModel& model,
                                                 const StaticInput& input);

}  // namespace design::study
