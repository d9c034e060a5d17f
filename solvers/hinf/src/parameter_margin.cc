#include "design/hinf/parameter_margin.h"

#include <cmath>

#include "design/core/error.h"
#include "design/hinf/norm.h"

namespace design::hinf {

bool ParameterMarginOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(relative_tolerance > 0 && relative_tolerance < 0.01)) {
    return fail("relative_tolerance must be in (0, 0.01)");
  }
  if (!(sweep_ratio > 1 && sweep_ratio <= 2)) return fail("sweep_ratio must be in (1, 2]");
  if (!(max_abs_parameter > 0 && std::isfinite(max_abs_parameter))) {
    return fail("max_abs_parameter must be > 0");
  }
  if (!(rank_tolerance > 0 && rank_tolerance < 1)) return fail("rank_tolerance must be in (0, 1)");
  return true;
}

namespace {

// The first δ > 0 along `sign` where A + sign·δ·A_T stops being stable, or +∞ up to max_abs.
// Everything below `start` is known stable (the small-gain bound).
double FirstCrossing(const Eigen::MatrixXd& A, const Eigen::MatrixXd& A_T, double sign,
                     double start, const ParameterMarginOptions& o, int* evaluations) {
  auto abscissa = [&](double d) {
    ++*evaluations;
    return SpectralAbscissa(A + sign * d * A_T);
  };
  double inside = start, outside = 0.0;
  for (double d = std::max(start, 1e-300); d <= o.max_abs_parameter * o.sweep_ratio;
       d *= o.sweep_ratio) {
    const double dd = std::min(d, o.max_abs_parameter);
    if (!(abscissa(dd) < 0)) {
      outside = dd;
      break;
    }
    inside = dd;
    if (dd == o.max_abs_parameter) break;
  }
  if (outside == 0.0) return std::numeric_limits<double>::infinity();
  while ((outside - inside) > o.relative_tolerance * inside) {
    const double mid = 0.5 * (inside + outside);
    (abscissa(mid) < 0 ? inside : outside) = mid;
  }
  return outside;
}

}  // namespace

ParameterMarginResult RealParameterMargin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& A_T,
                                          const ParameterMarginOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "RealParameterMargin: " + error);
  DESIGN_THROW_UNLESS(
      A.rows() == A.cols() && A.rows() > 0 && A_T.rows() == A.rows() && A_T.cols() == A.cols(),
      "RealParameterMargin: A and A_T must be square of the same size");
  DESIGN_THROW_UNLESS(A.allFinite() && A_T.allFinite(), "RealParameterMargin: non-finite entry");
  DESIGN_THROW_UNLESS(SpectralAbscissa(A) < 0,
                      "RealParameterMargin: the nominal closed loop A is not stable");
  ParameterMarginResult r;
  // SVD-balanced factorisation A_T = B_p C_q.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A_T, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  DESIGN_THROW_UNLESS(s.size() > 0 && s(0) > 0, "RealParameterMargin: A_T is zero");
  int rank = 0;
  while (rank < s.size() && s(rank) > options.rank_tolerance * s(0)) ++rank;
  const Eigen::VectorXd root = s.head(rank).cwiseSqrt();
  StateSpace g;
  g.A = A;
  g.B = svd.matrixU().leftCols(rank) * root.asDiagonal();
  g.C = root.asDiagonal() * svd.matrixV().leftCols(rank).transpose();
  g.D = Eigen::MatrixXd::Zero(rank, rank);
  r.factor_rank = rank;
  const HinfNormResult norm = HinfNorm(g);
  if (!norm.ok()) {
    r.message = "the norm of C_q (sI - A)^-1 B_p failed: " + norm.message;
    return r;
  }
  r.small_gain_bound = 1.0 / norm.norm;
  const double start = r.small_gain_bound * (1 - 1e-9);
  r.upper_margin = FirstCrossing(A, A_T, +1.0, start, options, &r.eigenvalue_evaluations);
  r.lower_margin = FirstCrossing(A, A_T, -1.0, start, options, &r.eigenvalue_evaluations);
  const double f = 10 * options.relative_tolerance;
  if (std::isfinite(r.upper_margin)) {
    r.upper_inside_abscissa = SpectralAbscissa(A + (1 - f) * r.upper_margin * A_T);
    r.upper_outside_abscissa = SpectralAbscissa(A + (1 + f) * r.upper_margin * A_T);
  }
  if (std::isfinite(r.lower_margin)) {
    r.lower_inside_abscissa = SpectralAbscissa(A - (1 - f) * r.lower_margin * A_T);
    r.lower_outside_abscissa = SpectralAbscissa(A - (1 + f) * r.lower_margin * A_T);
  }
  r.ok = true;
  r.message = "small-gain bound " + std::to_string(r.small_gain_bound) + ", exact margins +" +
              std::to_string(r.upper_margin) + " / -" + std::to_string(r.lower_margin);
  return r;
}

}  // namespace design::hinf
