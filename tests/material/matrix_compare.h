#pragma once
// Matrix comparison reporting the worst entry (shared by the material tests).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

namespace design::material::testing {

/// Succeeds if max|a − b| ≤ tol · scale; the failure message names the worst entry.
template <typename DerivedA, typename DerivedB>
::testing::AssertionResult MatricesNear(const Eigen::MatrixBase<DerivedA>& a,
                                        const Eigen::MatrixBase<DerivedB>& b, double tol,
                                        double scale) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "size mismatch";
  }
  double worst = 0.0;
  Eigen::Index wi = 0, wj = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const double d = std::abs(a(i, j) - b(i, j));
      if (d > worst) {
        worst = d;
        wi = i;
        wj = j;
      }
    }
  }
  if (worst <= tol * scale) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "worst entry (" << wi << "," << wj << "): " << a(wi, wj) << " vs " << b(wi, wj)
         << ", |diff|/scale = " << worst / scale << " > " << tol;
}

}  // namespace design::material::testing
