#include "balance.h"

#include <cmath>

namespace design::control::internal {

Eigen::VectorXd BalanceInPlace(Eigen::MatrixXd* f_ptr) {
  Eigen::MatrixXd& f = *f_ptr;
  const Eigen::Index n = f.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  constexpr double kRadix = 2.0;  // exact scaling: no rounding is introduced
  constexpr double kRadix2 = kRadix * kRadix;
  bool done = false;
  for (int sweep = 0; !done && sweep < 200; ++sweep) {
    done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = f.col(i).cwiseAbs().sum() - std::abs(f(i, i));
      double r = f.row(i).cwiseAbs().sum() - std::abs(f(i, i));
      if (c == 0.0 || r == 0.0) continue;
      const double s = c + r;
      double scale = 1.0;
      double g = r / kRadix;
      while (c < g) {
        scale *= kRadix;
        c *= kRadix2;
      }
      g = r * kRadix;
      while (c > g) {
        scale /= kRadix;
        c /= kRadix2;
      }
      if ((c + r) / scale < 0.95 * s) {
        done = false;
        d(i) *= scale;
        f.row(i) /= scale;
        f.col(i) *= scale;
      }
    }
  }
  return d;
}

}  // namespace design::control::internal
