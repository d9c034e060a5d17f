#pragma once
// Static levitation check (issue 7): under proportional feedback alone the equilibrium holds only
// if the total static stiffness
//
//   K_s(k_p) = K + K_AMB + k_p Q_AMB P_AMB          (structure, AMB negative stiffness, k_i k_p)
//
// has no eigenvalue in the closed left half plane. The levitation limit is the smallest uniform
// k_p above which that holds; at it K_s is singular. For a collocated rigid rotor it is the
// classical k_p = k_x / k_i per bearing. With non-collocated sensors Q_AMB P_AMB is not symmetric;
// "positive" then means every eigenvalue of K_s has a positive real part (positive definite in
// the symmetric case).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "design/control/amb_placement.h"

namespace design::control {

/// K_s(k_p) = K + K_AMB + k_p Q_AMB P_AMB (n×n), `structural_stiffness` being K at the speed of
/// interest (usually the static, Ω = 0, stiffness of shaft, couplings and foundation).
Eigen::MatrixXd StaticStiffness(const Eigen::MatrixXd& structural_stiffness,
                                const std::vector<AmbPlacement>& ambs, double kp_A_m);

/// The outcome of FindLevitationLimit.
struct LevitationLimit {
  enum class Status {
    kFound,           ///< kp_A_m is the limit
    kPositiveAtZero,  ///< K + K_AMB is already positive: no feedback needed (kp_A_m = 0)
    kNotReachable,    ///< no k_p ≥ 0 makes K_s positive (e.g. an unobserved unstable direction)
  };
  Status status{Status::kNotReachable};  ///< see Status
  double kp_A_m{0.0};                    ///< the levitation limit [A/m]
  /// Dimension of the directions in which K_s is singular for every k_p (rigid-body modes that
  /// neither the structure nor the AMBs restrain, e.g. torsion and axial motion of a free rotor
  /// on radial AMBs). They are removed before the check and reported here.
  int num_unrestrained_directions{0};
  /// All k_p > 0 at which K_s is singular, ascending [A/m].
  std::vector<double> singular_gains_A_m{};
  std::string message{};  ///< human-readable summary
};

/// Finds the levitation limit: the singular gains are the real positive generalised eigenvalues
/// of the pencil (K + K_AMB, −Q_AMB P_AMB) after deflating the common null space of the two
/// matrices; the limit is the smallest of them above which K_s is positive (checked between
/// consecutive singular gains and beyond the last).
LevitationLimit FindLevitationLimit(const Eigen::MatrixXd& structural_stiffness,
                                    const std::vector<AmbPlacement>& ambs);

}  // namespace design::control
