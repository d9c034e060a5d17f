#pragma once
// Modal reduction (thesis Eq. 2.65-2.67): q = Phi eta with Phi the first N undamped,
// non-gyroscopic, mass-normalised modes. A driveline on AMBs is a mechanism without its
// bearings, so the basis may be taken from the structure with a reference stiffness added at
// given DOFs (the AMB actuator planes), optionally augmented with static correction modes
// (the static response to unit loads at those DOFs, made M-orthogonal to the retained modes).
// The augmented basis is re-diagonalised so that Phi^T M Phi = I and Phi^T K_basis Phi is
// diagonal. The reduced matrices are projections of the model's matrices (without the
// reference stiffness): M_r = Phi^T M Phi, etc.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "design/analysis/modes.h"

namespace design::analysis {

/// A reference spring of the basis problem: stiffness on one DOF to ground.
struct ReferenceSpring {
  model::Station at;                      ///< where
  model::Dof dof{model::Dof::kLateralY};  ///< which DOF
  double stiffness{0.0};                  ///< [N/m] or [N m/rad], > 0
};

/// Natural frequencies within this relative distance count as one repeated frequency, which a
/// truncation must keep or drop whole (ModalReduction throws InputError otherwise) [-].
inline constexpr double kRepeatedFrequencyTolerance = 1e-6;

/// Options of ModalReduction.
struct ModalReductionOptions {
  /// Retained undamped modes N [-]; must not split a repeated frequency (see
  /// kRepeatedFrequencyTolerance).
  int num_modes{10};
  std::vector<ReferenceSpring> reference;  ///< added to K for the basis only
  /// Add one static correction mode per reference spring (needs `reference`).
  bool static_correction{false};
  /// When num_modes would cut through a repeated frequency, keep the whole repeated group (the
  /// basis gets the group's end as its mode count) instead of refusing. For studies whose
  /// designs reorder the modes (moving an AMB moves a bending pair past a torsion mode), so that
  /// num_modes is the smallest count and no design is refused for its mode order.
  bool complete_repeated_groups{false};
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// The reduced model.
struct ModalReductionResult {
  Status status{Status::kFailure};
  std::string message;    ///< failure reason or summary
  Eigen::MatrixXd basis;  ///< Phi, reduced DOFs x modes
  /// Natural frequencies of the basis problem (K + K_ref, M) for each column of the basis
  /// (the static correction columns get the Rayleigh quotients after re-diagonalisation)
  /// [rad/s].
  Eigen::VectorXd basis_frequencies_rad_s;
  double highest_retained_frequency_rad_s{0.0};  ///< largest of the truncated modes [rad/s]
  double first_truncated_frequency_rad_s{0.0};   ///< the first mode left out (0 if none) [rad/s]
  Eigen::MatrixXd mass;                          ///< Phi^T M Phi (= I)
  Eigen::MatrixXd stiffness;                     ///< Phi^T K Phi (model K, without K_ref)
  Eigen::MatrixXd damping;                       ///< Phi^T C Phi
  Eigen::MatrixXd gyroscopic;                    ///< Phi^T G Phi
  Eigen::MatrixXd rotating_damping;              ///< Phi^T K_rd Phi
  Eigen::MatrixXd load_stiffness;                ///< Phi^T K_load Phi
};

/// Builds the modal basis and the projected matrices of `model`.
ModalReductionResult ModalReduction(const model::RotorModel& model,
                                    const ModalReductionOptions& options);

}  // namespace design::analysis
