#pragma once
// Helpers shared by the design::control tests: eigenvalues of a descriptor pair, matching of two
// eigenvalue sets, and matrix comparisons that report the worst entry.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace design::control::testing {

/// Prints an achieved error so the validation table (docs/validation/control.md) can quote it.
inline void ReportAchieved(const std::string& what, double value) {
  std::printf("[ achieved ] %s = %.3e\n", what.c_str(), value);
}

/// The three roots of c3 s³ + c2 s² + c1 s + c0 by Cardano's formula (complex arithmetic), each
/// polished by two Newton steps on the polynomial itself: independent of any eigensolver.
inline Eigen::VectorXcd CubicRoots(double c3, double c2, double c1, double c0) {
  using C = std::complex<double>;
  const double a = c2 / c3, b = c1 / c3, c = c0 / c3;
  // s = t − a/3: t³ + p t + q = 0.
  const double p = b - a * a / 3.0;
  const double q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const C disc = std::sqrt(C(q * q / 4.0 + p * p * p / 27.0));
  C u = std::pow(C(-q / 2.0) + disc, 1.0 / 3.0);
  if (std::abs(u) < 1e-300) u = std::pow(C(-q / 2.0) - disc, 1.0 / 3.0);
  const C omega(-0.5, std::sqrt(3.0) / 2.0);
  Eigen::VectorXcd roots(3);
  for (int k = 0; k < 3; ++k) {
    const C uk = u * std::pow(omega, k);
    const C t = std::abs(uk) > 0.0 ? uk - p / (3.0 * uk) : C(0.0);
    C s = t - a / 3.0;
    for (int it = 0; it < 2; ++it) {
      const C f = ((s + a) * s + b) * s + c;
      const C df = (3.0 * s + 2.0 * a) * s + b;
      if (std::abs(df) > 0.0) s -= f / df;
    }
    roots(k) = s;
  }
  return roots;
}

/// Matches every entry of `b` to a distinct nearest entry of `a` (greedy on sorted distances) and
/// returns the worst |a − b| / max(|b|, floor). Fails loudly if the sizes differ.
inline double WorstMatchedRelativeError(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b,
                                        double floor, std::string* where = nullptr) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(a.size(), false);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    Eigen::Index best = -1;
    double best_d = 0.0;
    for (Eigen::Index j = 0; j < a.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(a(j) - b(i));
      if (best < 0 || d < best_d) {
        best = j;
        best_d = d;
      }
    }
    used[best] = true;
    const double rel = best_d / std::max(std::abs(b(i)), floor);
    if (rel > worst) {
      worst = rel;
      if (where != nullptr) {
        std::ostringstream os;
        os << "reference " << b(i) << " vs " << a(best);
        *where = os.str();
      }
    }
  }
  return worst;
}

/// ‖a − b‖ entrywise relative to max|b| (or `floor`), reporting the worst entry.
inline ::testing::AssertionResult MatricesNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                               double rel_tol, double floor = 0.0) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure()
           << "size " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
  }
  if (a.size() == 0) return ::testing::AssertionSuccess();
  const double scale = std::max(b.cwiseAbs().maxCoeff(), floor);
  Eigen::Index i = 0;
  Eigen::Index j = 0;
  const double worst = (a - b).cwiseAbs().maxCoeff(&i, &j) / (scale > 0.0 ? scale : 1.0);
  if (worst <= rel_tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "worst entry (" << i << "," << j << "): " << a(i, j) << " vs " << b(i, j)
         << ", relative " << worst << " > " << rel_tol;
}

}  // namespace design::control::testing
