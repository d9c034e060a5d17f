#pragma once
// A single-input single-output linear block in the form used by every controller element:
//
//   ẋ = A x + B w,     out = C x + D w + E ẇ,      G(s) = C (sI − A)⁻¹ B + D + E s.
//
// The E s term lets a *pure* derivative (the analog PID of thesis Eq. 4.7) be represented exactly
// without a descriptor (singular-E) state. It is realisable in the closed loop because the block's
// input is ultimately a sensor displacement y = P q whose derivative ẏ = P q̇ is a state of the
// mechanical system (displacements have relative degree two to the forces). At most one block in
// a series chain may carry such a derivative term (two would need ÿ, which depends on the forces).

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

namespace design::control {

/// SISO block ẋ = A x + B w, out = C x + D w + E ẇ (see the file comment).
struct SisoBlock {
  Eigen::MatrixXd A{};     ///< state matrix (n×n)
  Eigen::VectorXd B{};     ///< input vector (n)
  Eigen::RowVectorXd C{};  ///< output row (n)
  double D{0.0};           ///< feedthrough
  double E{0.0};           ///< derivative feedthrough (coefficient of s); 0 for a proper block

  /// Number of states.
  int num_states() const { return static_cast<int>(A.rows()); }
  /// True when the block has no derivative term (E = 0).
  bool IsProper() const { return E == 0.0; }
  /// Checks that A is square, B, C match it and every entry is finite; names the bad member.
  bool IsValid(std::string* error) const;
};

/// The unit gain (no states): G(s) = gain.
SisoBlock StaticGain(double gain);

/// Series connection, `first` then `second`: G(s) = G_second(s) G_first(s). States are stacked
/// [x_first; x_second]. Throws design::InputError if both blocks carry a derivative term.
SisoBlock Series(const SisoBlock& first, const SisoBlock& second);

/// Series connection of a list of blocks applied in order (an empty list is the unit gain).
SisoBlock SeriesChain(const std::vector<SisoBlock>& blocks);

/// G(s) at a complex frequency s, by a dense LU solve of (sI − A) z = B.
std::complex<double> Evaluate(const SisoBlock& block, std::complex<double> s);

/// G(jω) at each angular frequency ω [rad/s].
std::vector<std::complex<double>> FrequencyResponse(const SisoBlock& block,
                                                    const std::vector<double>& omega_rad_s);

}  // namespace design::control
