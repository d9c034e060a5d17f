#pragma once
// Golden-section search for the maximum of a unimodal function on a bracket.

#include <cmath>

namespace design {

/// Where GoldenSectionMaximize stopped.
struct GoldenSectionResult {
  double x{0.0};      ///< the better of the two interior points at the end
  double value{0.0};  ///< f(x)
  double lower{0.0};  ///< the final bracket [lower, upper]
  double upper{0.0};  ///< see lower
};

/// Maximises `f` on [a, b] by golden-section search (Kiefer, Proc. AMS 4 (1953) 502-506; Press
/// et al., Numerical Recipes, 3rd ed., Sec. 10.2): two interior points at the golden ratio, one
/// new evaluation of `f` per iteration, the bracket shrinking by 0.618 each time, until
/// `done(lower, upper)` holds or after `max_iterations` iterations. On ties the left part is
/// kept. For a function that is not unimodal on [a, b] the result is a local maximum.
template <class F, class Done>
GoldenSectionResult GoldenSectionMaximize(F&& f, double a, double b, int max_iterations,
                                          Done&& done) {
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < max_iterations && !done(a, b); ++it) {
    if (f1 >= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - ratio * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + ratio * (b - a);
      f2 = f(x2);
    }
  }
  return f1 >= f2 ? GoldenSectionResult{x1, f1, a, b} : GoldenSectionResult{x2, f2, a, b};
}

}  // namespace design
