#pragma once
// Invariant (transmission) zeros of a state-space system: the finite λ where the system matrix
//   [ A − λI  B ]
//   [   C     D ]
// loses normal rank (SLICOT AB08ND: a regular pencil λB_f − A_f with the zeros as generalised
// eigenvalues, Emami-Naeini & Van Dooren, Automatica 18, 1982). For a minimal realisation the
// invariant zeros are the transmission zeros; for a square SISO system they are the roots of
// the numerator of G(s). They are where synchronous (SAVC) cancellation loses its authority
// (thesis Ch. 5.6: "transmission-zero critical speeds").

#include <complex>
#include <string>
#include <vector>

#include "design/hinf/state_space.h"

namespace design::hinf {

/// Options of TransmissionZeros.
struct ZerosOptions {
  /// Rank tolerance of AB08ND's reductions [-] (0: SLICOT's default √((n+p)(n+m))·eps).
  double rank_tolerance{0.0};
  bool balance{true};  ///< scale the compound matrix first (AB08ND's EQUIL = 'S')
  /// Checks the range, naming the bad field.
  bool IsValid(std::string* error) const;
};

/// The zeros and the structural data AB08ND reports.
struct ZerosResult {
  bool ok{false};
  std::string message;  ///< why not, when !ok
  /// Finite invariant zeros [1/s], sorted by real part then imaginary part.
  std::vector<std::complex<double>> zeros;
  int normal_rank{0};     ///< normal rank of G(s)
  int infinite_zeros{0};  ///< number of infinite zeros (Σ i·INFZ(i))
};

/// Finite invariant zeros of `system` (any shape). Throws InputError on invalid input.
ZerosResult TransmissionZeros(const StateSpace& system, const ZerosOptions& options = {});

}  // namespace design::hinf
