#pragma once
// Shared by the Floquet and driveline tests: how far a result's multipliers are from a
// reference's.
#include <algorithm>
#include <cmath>

#include "design/floquet/floquet.h"

namespace design::floquet::testing {

// max over the reference's watched multipliers (|mu| >= watch_radius) of the distance to the
// nearest multiplier of `result`.
inline double WorstWatchedMultiplierError(const FloquetResult& reference,
                                          const FloquetResult& result, double watch_radius) {
  double worst = 0;
  for (const auto& m : reference.multipliers) {
    if (std::abs(m.multiplier) < watch_radius) continue;
    double best = 1e300;
    for (const auto& k : result.multipliers)
      best = std::min(best, std::abs(k.multiplier - m.multiplier));
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace design::floquet::testing
