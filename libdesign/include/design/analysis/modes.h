#pragma once
// Natural frequencies and mode shapes of a design::model::RotorModel:
//  - undamped, non-gyroscopic modes (K - w^2 M) V = 0, mass-normalised (thesis Eq. 2.65);
//  - damped complex modes at a spin speed from the first-order form of
//    M q'' + C(Omega) q' + K(Omega) q = 0, with frequency, damping ratio, logarithmic decrement
//    and forward / backward whirl from the orbit of the v / w components at every rotating node.
//
// Dense LAPACK-style solvers (Eigen): O(n^3), fine for a few hundred DOFs. For thousands of
// DOFs a sparse shift-invert Lanczos / Arnoldi (SuiteSparse factorisation) would be needed.

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "design/model/rotor_model.h"

namespace design::analysis {

/// Status of an analysis result.
enum class Status { kSuccess, kFailure };

/// Options of UndampedModes.
struct UndampedModesOptions {
  int max_modes{0};                 ///< keep at most this many (0: all) [-]
  double max_frequency_rad_s{0.0};  ///< keep modes up to this frequency (0: no limit) [rad/s]
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// Undamped modes, ascending frequency.
struct UndampedModesResult {
  Status status{Status::kFailure};
  std::string message;                ///< why it failed, or a one-line summary
  Eigen::VectorXd frequencies_rad_s;  ///< omega_i >= 0 (rigid-body modes ~ 0) [rad/s]
  Eigen::MatrixXd shapes;             ///< reduced-DOF columns V_i, V_i^T M V_j = delta_ij
};

/// Undamped, non-gyroscopic modes of (model.stiffness() + model.load_stiffness(),
/// model.mass()). Massless DOFs (zero mass row, e.g. a shaft of zero density) are condensed
/// statically, which is exact for undamped modes; fails (status) if that is impossible.
UndampedModesResult UndampedModes(const model::RotorModel& model,
                                  const UndampedModesOptions& options = {});

/// Same, for explicit symmetric matrices (K, M) (used by the modal reduction).
UndampedModesResult UndampedModes(const Eigen::MatrixXd& stiffness, const Eigen::MatrixXd& mass,
                                  const UndampedModesOptions& options = {});

/// Whirl direction of a mode (orbit of v + i w at the rotating nodes).
enum class Whirl {
  kForward,     ///< every rotating node whirls with the spin (+y towards +z)
  kBackward,    ///< every rotating node whirls against the spin
  kMixed,       ///< some nodes forward, some backward
  kNotLateral,  ///< negligible lateral motion of the rotating nodes (axial / torsional mode)
};

/// Human-readable name of a Whirl value ("forward", ...).
const char* ToString(Whirl whirl);

/// One complex mode q(t) = Re(shape e^{lambda t}), Im(lambda) >= 0.
struct DampedMode {
  std::complex<double> eigenvalue;      ///< lambda = sigma + i omega_d [1/s]
  double frequency_rad_s{0.0};          ///< damped natural frequency omega_d = Im(lambda) [rad/s]
  double natural_frequency_rad_s{0.0};  ///< |lambda| [rad/s]
  double damping_ratio{0.0};            ///< zeta = -Re(lambda) / |lambda| [-]; < 0 unstable
  double log_decrement{0.0};            ///< delta = -2 pi Re(lambda) / Im(lambda) [-] (inf if real)
  Whirl whirl{Whirl::kNotLateral};      ///< whirl direction
  /// Lateral forward-whirl index: sum(r_f^2 - r_b^2) / sum(r_f^2 + r_b^2) over rotating nodes,
  /// r_f = |V + iW| / 2, r_b = |V - iW| / 2; +1 pure forward, -1 pure backward [-].
  double forward_index{0.0};
  Eigen::VectorXcd shape;  ///< reduced-DOF eigenvector, unit Euclidean norm
};

/// Options of DampedModes.
struct DampedModesOptions {
  int max_modes{0};                 ///< keep at most this many (0: all) [-]
  double max_frequency_rad_s{0.0};  ///< drop modes above this |lambda| (0: keep) [rad/s]
  /// Overdamped (real) eigenvalues are kept only if this is true.
  bool keep_real_eigenvalues{false};
  /// A node's orbit counts as forward / backward if r_f and r_b differ by more than this
  /// fraction of the larger; nodes with a radius below `lateral_threshold` of the largest
  /// are ignored [-].
  double whirl_tolerance{1e-6};
  double lateral_threshold{1e-3};  ///< see whirl_tolerance [-]
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// Complex modes at a spin speed, ascending damped frequency.
struct DampedModesResult {
  Status status{Status::kFailure};
  std::string message;            ///< failure reason or summary
  double speed_rad_s{0.0};        ///< the spin speed used [rad/s]
  std::vector<DampedMode> modes;  ///< ascending frequency_rad_s
};

/// Damped complex modes of model.MatricesAt(speed) from the state matrix
/// [[0, I], [-M^-1 K, -M^-1 C]] when M is positive definite, else (massless DOFs) from the QZ
/// decomposition of the pencil ([[0, I], [-K, -C]], [[I, 0], [0, M]]), dropping the infinite
/// eigenvalues. A nearly massless stiff DOF makes the state matrix ill-conditioned: model a
/// massless part with zero density rather than a tiny one.
DampedModesResult DampedModes(const model::RotorModel& model, double speed_rad_s,
                              const DampedModesOptions& options = {});

/// Classifies an eigenvector's whirl over the rotating nodes of `model` (see DampedMode).
/// `forward_index` receives the index if not null.
Whirl ClassifyWhirl(const model::RotorModel& model, const Eigen::VectorXcd& shape,
                    const DampedModesOptions& options, double* forward_index);

}  // namespace design::analysis
