#pragma once
// Static coupling misalignments from the deflection of the foundation (tail boom) and the
// driveline under steady loads, and the flexible-coupling misalignment influence coefficients
// of thesis Eq. 2.9 / 4.4 (Ch. 2.4, Fig. 2.7-2.8), computed as in Eq. 2.63-2.64:
//
//   q_bar = K^-1 F                       (static equilibrium, Eq. 2.63)
//   delta = C_delta q_bar,  theta = C_theta q_bar                 (Eq. 2.64)
//   c_P = delta_P / theta  per plane  (delta_3 = c_Av theta_v, ..., Eq. 2.9)
//
// The joint angles are linear in the load, so per unit amplitude of a load case they are the
// sensitivities d(angle)/d(load amplitude); the coefficients c are their ratios to the overall
// driveline misalignment theta and do not depend on the amplitude. Both this path and
// coefficients given directly (the thesis's Table 4.3) produce a MisalignmentInfluence, which
// design::coupling::SetMisalignmentFromInfluenceCoefficients consumes:
//
//   const auto s = ComputeMisalignmentSensitivity(model, {flight_load}, joints, overall);
//   const MisalignmentInfluence c = InfluenceCoefficients(s, 0);        // computed
//   const MisalignmentInfluence t{{"A", "B", "C"}, {0.748, 0.498, 0.249},
//                                 {0.735, 0.458, 0.231}, "thesis Table 4.3"};  // given
//   coupling::SetMisalignmentFromInfluenceCoefficients(theta_v, theta_w, c.c_v, c.c_w, &chain);
//
// Angle conventions follow design/coupling/ncv_kinematics.h: in the n1-n2 (x-y) plane the
// angle is the slope dv/dx (= th_z), in the n1-n3 (x-z) plane dw/dx (= -th_y); a joint's
// misalignment is the output-side slope minus the input-side slope (positive tilts the output
// axis towards +y / +z). Slopes are the section rotations of the FE model (with shear, the
// section rotation, which carries the coupling yoke, not dv/dx of the centre line).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "design/analysis/static_equilibrium.h"

namespace design::analysis {

/// An angle in each lateral plane as a linear function of the reduced DOFs (a row of C_delta
/// or C_theta in Eq. 2.64).
struct AngleObservation {
  std::string name;          ///< for reports ("A", "tail gearbox", ...)
  Eigen::RowVectorXd v_row;  ///< n1-n2 (x-y) plane angle = v_row q [rad per DOF unit]
  Eigen::RowVectorXd w_row;  ///< n1-n3 (x-z) plane angle = w_row q
};

/// Misalignment across coupling `coupling` (index into RotorSpec::couplings): slope of the
/// to-segment's first node minus that of the from-segment's last node. Zero rows for a rigid
/// coupling (its rotations are tied).
AngleObservation CouplingAngle(const model::RotorModel& model, int coupling,
                               const std::string& name = "");

/// Slope at a station relative to the undeformed axis: the misalignment of a joint whose other
/// side is fixed to ground (e.g. coupling A at a fuselage gearbox that does not move).
AngleObservation SlopeAngle(const model::RotorModel& model, const model::Station& at,
                            const std::string& name = "");

/// Slope at `to` minus slope at `from` (two nodes of any segments).
AngleObservation RelativeSlopeAngle(const model::RotorModel& model, const model::Station& from,
                                    const model::Station& to, const std::string& name = "");

/// Slope of the chord between the centre-line points at `a` and `b` (x_b != x_a):
/// (d_b - d_a) / (x_b - x_a) with d = v or w (e.g. the line through two hanger bearings).
AngleObservation ChordAngle(const model::RotorModel& model, const model::Station& a,
                            const model::Station& b, const std::string& name = "");

/// The sum of several angles (e.g. the total bend of a chain: output axis relative to input).
AngleObservation SumOfAngles(const std::vector<AngleObservation>& angles,
                             const std::string& name = "");

/// The flexible-coupling misalignment influence coefficients of Eq. 2.9 (Table 4.3): joint P of
/// the chain has the static misalignment (c_v[P] theta_v, c_w[P] theta_w) at the overall
/// driveline misalignment (theta_v, theta_w).
struct MisalignmentInfluence {
  std::vector<std::string> joints;  ///< joint names in chain order (A, B, C); may be empty
  std::vector<double> c_v;          ///< n1-n2 plane coefficients, one per joint [-]
  std::vector<double> c_w;          ///< n1-n3 plane coefficients, one per joint [-]
  std::string source;               ///< provenance ("thesis Table 4.3", "computed: ...")
  /// c_v and c_w of equal, non-zero length, finite; joints empty or of that length.
  bool IsValid(std::string* error) const;
  /// Joint misalignments (theta_v,P, theta_w,P) at an overall misalignment [rad].
  std::vector<Eigen::Vector2d> JointMisalignments(double overall_v_rad, double overall_w_rad) const;
};

/// Joint misalignments per unit amplitude of each load case, from static solves.
struct MisalignmentSensitivity {
  Status status{Status::kFailure};
  std::string message;                  ///< failure reason (naming the load case) or summary
  std::vector<std::string> joints;      ///< names of the joint observations
  std::vector<std::string> load_cases;  ///< names of the load cases
  /// d(joint angle)/d(amplitude of load case j), joints x load cases, per plane [rad].
  Eigen::MatrixXd v_rad, w_rad;
  /// Overall misalignment theta per unit amplitude of each load case, per plane [rad].
  Eigen::VectorXd overall_v_rad, overall_w_rad;
  /// The static solutions, one column per load case (reduced DOFs) [m, rad].
  Eigen::MatrixXd displacements;
};

/// Solves the static equilibrium of every load case and observes the joint angles and the
/// overall angle (Eq. 2.63-2.64). An `overall` with empty rows means the sum of the joints
/// (the output axis relative to the input axis).
MisalignmentSensitivity ComputeMisalignmentSensitivity(
    const model::RotorModel& model, const std::vector<model::StaticLoadCase>& load_cases,
    const std::vector<AngleObservation>& joints, const AngleObservation& overall = {},
    const StaticOptions& options = {});

/// Influence coefficients of a combination of the load cases with amplitudes `amplitudes`
/// (one per case): c = (S a) / (theta . a) per plane. A plane with no overall misalignment
/// (|theta| below 1e-12 of the largest angle in either plane) gets zero coefficients, said in
/// `source`.
/// Throws InputError if the sensitivity failed or the sizes differ.
MisalignmentInfluence InfluenceCoefficients(const MisalignmentSensitivity& sensitivity,
                                            const Eigen::VectorXd& amplitudes);

/// Influence coefficients of load case `load_case` alone.
MisalignmentInfluence InfluenceCoefficients(const MisalignmentSensitivity& sensitivity,
                                            int load_case);

}  // namespace design::analysis
