#pragma once
// The one search the Configuration II margins share (config2_hinf.cc, config2_savc.cc): the first
// δ > 0 where a property of the directly perturbed model stops holding, found near an estimate
// (the LFT's margin) by stepping geometrically to bracket it, then bisecting. Private to
// libdesign/src/parametric.

#include <limits>

#include "design/core/error.h"

namespace design::parametric::internal {

/// Steps of the search: bracket by factor `step` (> 1) from `start` (> 0) for at most
/// `max_steps`, then bisect until out − in ≤ relative_width × in.
struct MarginSearch {
  double step{1.02};
  int max_steps{200};
  double relative_width{1e-7};
};

/// The smallest bracketed δ where `holds(δ)` is false, from `start` on: returns the bracket's
/// outer end; +∞ when no change is bracketed or `holds` throws InputError (the model refuses δ,
/// e.g. a temperature law past its range).
template <class Holds>
double MarginNear(const Holds& holds, double start, const MarginSearch& s) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  try {
    double in = 0.0, out = kInf, d = start;
    for (int k = 0; k < s.max_steps; ++k) {
      if (holds(d)) {
        in = d;
        if (out < kInf) break;
        d *= s.step;
      } else {
        out = d;
        if (in > 0) break;
        d /= s.step;
      }
    }
    if (!(in > 0) || out == kInf) return kInf;
    while (out - in > s.relative_width * in) {
      const double mid = 0.5 * (in + out);
      (holds(mid) ? in : out) = mid;
    }
    return out;
  } catch (const InputError&) {
    return kInf;
  }
}

}  // namespace design::parametric::internal
