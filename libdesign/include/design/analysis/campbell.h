#pragma once
// Campbell diagram: damped natural frequencies vs spin speed with mode tracking by eigenvector
// correlation (modal assurance criterion between consecutive speeds, not by sorting), and the
// crossings of the branches with the 1x..Nx running-speed order lines (critical speeds).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "design/analysis/modes.h"
#include "design/parallel/executor.h"

namespace design::analysis {

/// Options of CampbellDiagram.
struct CampbellOptions {
  int num_branches{8};  ///< branches tracked (the lowest at the first speed) [-]
  /// Candidates examined at each speed beyond num_branches, so that modes may enter the
  /// tracked set when branches cross [-].
  int extra_candidates{6};
  DampedModesOptions modes;             ///< eigen-solve options at each speed
  std::vector<int> orders{1, 2, 3, 4};  ///< running-speed order lines k x Omega [-]
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// One tracked branch of the diagram.
struct CampbellBranch {
  Eigen::VectorXd frequency_rad_s;  ///< damped frequency per speed [rad/s]
  Eigen::VectorXd damping_ratio;    ///< per speed [-]
  Eigen::VectorXd log_decrement;    ///< per speed [-]
  Eigen::VectorXd forward_index;    ///< per speed, +1 forward .. -1 backward [-]
  std::vector<Whirl> whirl;         ///< per speed
  Eigen::VectorXd min_mac;          ///< MAC with the previous speed (1 at the first) [-]
};

/// A crossing of branch `branch` with the order line order x Omega (a critical speed).
struct CriticalSpeed {
  int branch{0};                    ///< index into CampbellResult::branches
  int order{1};                     ///< k of the k x Omega line
  double speed_rad_s{0.0};          ///< spin speed at the crossing (linear interpolation) [rad/s]
  double frequency_rad_s{0.0};      ///< = order * speed_rad_s [rad/s]
  Whirl whirl{Whirl::kNotLateral};  ///< whirl of the branch at the nearer speed sample
  double damping_ratio{0.0};        ///< of the branch, interpolated [-]
};

/// The diagram.
struct CampbellResult {
  Status status{Status::kFailure};
  std::string message;                         ///< failure reason, or warnings (poor tracking)
  Eigen::VectorXd speeds_rad_s;                ///< the speed grid [rad/s]
  std::vector<CampbellBranch> branches;        ///< ordered by frequency at the first speed
  std::vector<CriticalSpeed> critical_speeds;  ///< ascending speed
};

/// Computes the Campbell diagram on `speeds_rad_s` (strictly increasing, >= 2 points; a fine
/// grid tracks better). Mode tracking: at each speed the candidates are matched to the
/// branches of the previous speed by greatest complex MAC |a^H b|^2 / (|a|^2 |b|^2), greedily
/// on the MAC table. Critical speeds: sign changes of f(Omega) - k Omega between samples.
///
/// The eigen-solves of the speeds are independent and run on `parallelism.num_threads` threads
/// (each speed's solve depends on its speed alone); the tracking, which chains the speeds, runs
/// afterwards on the caller. The result is therefore bit-identical for any thread count.
CampbellResult CampbellDiagram(const model::RotorModel& model, const Eigen::VectorXd& speeds_rad_s,
                               const CampbellOptions& options = {},
                               const parallel::Parallelism& parallelism = {});

/// Complex modal assurance criterion |a^H b|^2 / ((a^H a)(b^H b)) in [0, 1].
double Mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b);

}  // namespace design::analysis
