// Dual numbers against closed-form first and second derivatives.
#include "design/coupling/dual.h"

#include <gtest/gtest.h>

#include <cmath>

namespace design::coupling {
namespace {

using D1 = Dual<double, 2>;
using D2 = Dual<D1, 2>;

constexpr double kTol = 1e-14;  // closed forms are evaluated in the same double arithmetic

// Seeds (x, y) as nested variables: inner and outer direction 0 for x, 1 for y.
void Seed(double x0, double y0, D2* x, D2* y) {
  *x = D2(D1(x0));
  *y = D2(D1(y0));
  x->a.v[0] = 1.0;
  x->v[0].a = 1.0;
  y->a.v[1] = 1.0;
  y->v[1].a = 1.0;
}

// Checks value, gradient and Hessian of a nested evaluation against closed forms.
void ExpectDerivatives(const D2& r, double f, double fx, double fy, double fxx, double fxy,
                       double fyy) {
  const double scale = 1.0 + std::abs(f) + std::abs(fx) + std::abs(fy) + std::abs(fxx) +
                       std::abs(fxy) + std::abs(fyy);
  EXPECT_NEAR(r.a.a, f, kTol * scale);
  EXPECT_NEAR(r.a.v[0], fx, kTol * scale);
  EXPECT_NEAR(r.a.v[1], fy, kTol * scale);
  EXPECT_NEAR(r.v[0].a, fx, kTol * scale);  // outer and inner first derivatives agree
  EXPECT_NEAR(r.v[1].a, fy, kTol * scale);
  EXPECT_NEAR(r.v[0].v[0], fxx, kTol * scale);
  EXPECT_NEAR(r.v[0].v[1], fxy, kTol * scale);
  EXPECT_NEAR(r.v[1].v[0], fxy, kTol * scale);
  EXPECT_NEAR(r.v[1].v[1], fyy, kTol * scale);
}

TEST(CouplingDual, SinCosProductMatchesClosedForm) {
  const double x0 = 0.7, y0 = -1.3;
  D2 x, y;
  Seed(x0, y0, &x, &y);
  const D2 r = sin(x) * cos(y);
  ExpectDerivatives(r, std::sin(x0) * std::cos(y0), std::cos(x0) * std::cos(y0),
                    -std::sin(x0) * std::sin(y0), -std::sin(x0) * std::cos(y0),
                    -std::cos(x0) * std::sin(y0), -std::sin(x0) * std::cos(y0));
}

TEST(CouplingDual, Atan2MatchesClosedForm) {
  const double x0 = -0.4, y0 = 0.9;  // second quadrant: atan2's branch matters
  D2 x, y;
  Seed(x0, y0, &x, &y);
  const D2 r = atan2(y, x);
  const double r2 = x0 * x0 + y0 * y0;
  ExpectDerivatives(r, std::atan2(y0, x0), -y0 / r2, x0 / r2, 2.0 * x0 * y0 / (r2 * r2),
                    (y0 * y0 - x0 * x0) / (r2 * r2), -2.0 * x0 * y0 / (r2 * r2));
}

TEST(CouplingDual, QuotientAndSqrtMatchClosedForm) {
  const double x0 = 1.7, y0 = 0.6;
  D2 x, y;
  Seed(x0, y0, &x, &y);
  const D2 q = x / y;
  ExpectDerivatives(q, x0 / y0, 1.0 / y0, -x0 / (y0 * y0), 0.0, -1.0 / (y0 * y0),
                    2.0 * x0 / (y0 * y0 * y0));
  const D2 s = sqrt(x);
  ExpectDerivatives(s, std::sqrt(x0), 0.5 / std::sqrt(x0), 0.0, -0.25 / (x0 * std::sqrt(x0)), 0.0,
                    0.0);
}

TEST(CouplingDual, MixedScalarOperationsMatchClosedForm) {
  const double x0 = 0.3, y0 = 2.1;
  D2 x, y;
  Seed(x0, y0, &x, &y);
  // f = (2 − x)·(y + 1)/3 − 1/(x + y)
  const D2 r = (2.0 - x) * (y + 1.0) / 3.0 - 1.0 / (x + y);
  const double s = x0 + y0;
  ExpectDerivatives(r, (2.0 - x0) * (y0 + 1.0) / 3.0 - 1.0 / s, -(y0 + 1.0) / 3.0 + 1.0 / (s * s),
                    (2.0 - x0) / 3.0 + 1.0 / (s * s), -2.0 / (s * s * s),
                    -1.0 / 3.0 - 2.0 / (s * s * s), -2.0 / (s * s * s));
}

}  // namespace
}  // namespace design::coupling
