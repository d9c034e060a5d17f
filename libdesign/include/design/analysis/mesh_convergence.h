#pragma once
// Mesh convergence of the natural frequencies: the model is rebuilt with increasing numbers of
// elements per segment, the first N flexible undamped modes are computed at each level, and
// the observed convergence order and a Richardson-extrapolated frequency per mode give the
// discretisation error of each level, so a mesh choice can be justified ("8 elements per
// segment: first 10 modes within 1e-4 of the extrapolated values, observed order 4").
//
// Modes are matched between levels by their rank in frequency (after dropping rigid-body
// modes); a level where close modes swap order shows as a non-monotone error in the report.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "design/analysis/modes.h"

namespace design::analysis {

/// Options of MeshConvergence.
struct MeshConvergenceOptions {
  /// The mesh levels: elements per segment, strictly increasing (>= 2 levels; >= 3 for the
  /// observed order and extrapolation) [-].
  std::vector<int> elements_per_segment{2, 4, 8, 16};
  /// If true, segment i gets max(1, round(n L_i / L_max)) elements at level n (uniform element
  /// size across segments of different lengths); otherwise every segment gets n.
  bool proportional_to_length{false};
  int num_modes{6};  ///< flexible modes compared, N [-]
  /// Modes at or below this frequency are rigid-body modes and skipped [rad/s].
  double rigid_body_frequency_rad_s{1e-2};
  /// A level is accepted when every compared mode is within this relative error of the
  /// reference (extrapolated, or the finest level) [-].
  double tolerance{1e-3};
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// Frequencies per mesh level and their estimated errors.
struct MeshConvergenceResult {
  Status status{Status::kFailure};
  std::string message;                    ///< failure reason or summary
  std::vector<int> elements_per_segment;  ///< the levels (as given)
  std::vector<int> num_dofs;              ///< reduced DOFs of each level
  Eigen::MatrixXd frequencies_rad_s;      ///< levels x modes [rad/s]
  /// Reference per mode: Richardson extrapolation of the last two levels with the observed
  /// order (>= 3 levels), else the finest level [rad/s].
  Eigen::VectorXd reference_rad_s;
  /// Observed order p per mode from the last three levels (NaN if not determinable: fewer
  /// than three levels, or differences not decreasing monotonically) [-].
  Eigen::VectorXd observed_order;
  Eigen::MatrixXd relative_error;  ///< levels x modes, |f - f_ref| / f_ref [-]
  /// Index of the coarsest level whose every mode is within the tolerance (-1 if none).
  int recommended_level{-1};
  /// One line per level: elements, DOFs, worst relative error; the observed orders.
  std::string BriefReport() const;
};

/// Rebuilds `spec` at every level (overriding SegmentSpec::num_elements; stations still add
/// nodes) and compares the first num_modes flexible undamped modes (UndampedModes). Fails
/// (status) if a level has fewer than num_modes flexible modes or an eigen-solve fails.
MeshConvergenceResult MeshConvergence(const model::RotorSpec& spec,
                                      const model::BuildOptions& build,
                                      const MeshConvergenceOptions& options = {});

}  // namespace design::analysis
