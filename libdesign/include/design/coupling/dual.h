#pragma once
// Forward-mode automatic differentiation: a dual number carrying N directional derivatives.
//
// Why our own type and not Eigen's unsupported AutoDiffScalar: the coupling kinematics need
// second derivatives, i.e. a dual number nested once (Dual<Dual<double, N>, N>). With a
// compile-time N the nested type is a plain aggregate of (N+1)^2 doubles on the stack, with
// no heap allocation per operation, and nesting needs nothing beyond the recursive overloads
// below. AutoDiffScalar carries a (usually dynamic) Eigen vector of derivatives; nesting it
// allocates on every operation and relies on an unsupported module. The kinematics use only
// + - * /, sin, cos, sqrt and atan2, so the type stays small (after Ceres' Jet).
//
// Nesting: for x = Dual<Dual<double, N>, N>, seed x.a.v[i] = 1 (inner direction e_i) and
// x.v[j].a = 1 (outer direction e_j); after evaluating y = f(x):
//   y.a.a = f,  y.a.v[i] = df/dq_i,  y.v[j].a = df/dq_j,  y.v[j].v[i] = d2f/(dq_i dq_j).

#include <array>
#include <cmath>
#include <type_traits>

namespace design::coupling {

/// A forward-mode dual number: value `a` and N directional derivatives `v` (after Ceres' Jet).
/// T is double or another Dual (nesting once gives second derivatives).
template <typename T, int N>
struct Dual {
  static_assert(N >= 1, "Dual needs at least one derivative direction");

  T a{};               ///< value
  std::array<T, N> v;  ///< derivatives along the N seeded directions

  /// Zero value, zero derivatives.
  Dual() : a(0.0) { v.fill(T(0.0)); }
  /// A constant (all derivatives zero).
  Dual(const T& value) : a(value) { v.fill(T(0.0)); }  // NOLINT: implicit by design
  /// A constant from an arithmetic value, so nested duals accept plain doubles.
  template <typename S,
            typename = std::enable_if_t<std::is_arithmetic_v<S> && !std::is_same_v<T, S>>>
  Dual(S value) : a(static_cast<double>(value)) {  // NOLINT: implicit by design
    v.fill(T(0.0));
  }
  /// A variable: value with unit derivative along direction `direction`.
  static Dual Variable(const T& value, int direction) {
    Dual x(value);
    x.v[static_cast<std::size_t>(direction)] = T(1.0);
    return x;
  }

  Dual& operator+=(const Dual& y) { return *this = *this + y; }
  Dual& operator-=(const Dual& y) { return *this = *this - y; }
  Dual& operator*=(const Dual& y) { return *this = *this * y; }
  Dual& operator/=(const Dual& y) { return *this = *this / y; }
};

/// The innermost real value of a (possibly nested) dual number.
inline double ScalarValue(double x) { return x; }
/// The innermost real value of a (possibly nested) dual number.
template <typename T, int N>
double ScalarValue(const Dual<T, N>& x) {
  return ScalarValue(x.a);
}

// --- Arithmetic --------------------------------------------------------------------------

template <typename T, int N>
Dual<T, N> operator-(const Dual<T, N>& x) {
  Dual<T, N> r;
  r.a = -x.a;
  for (int i = 0; i < N; ++i) r.v[i] = -x.v[i];
  return r;
}
template <typename T, int N>
Dual<T, N> operator+(const Dual<T, N>& x, const Dual<T, N>& y) {
  Dual<T, N> r;
  r.a = x.a + y.a;
  for (int i = 0; i < N; ++i) r.v[i] = x.v[i] + y.v[i];
  return r;
}
template <typename T, int N>
Dual<T, N> operator-(const Dual<T, N>& x, const Dual<T, N>& y) {
  Dual<T, N> r;
  r.a = x.a - y.a;
  for (int i = 0; i < N; ++i) r.v[i] = x.v[i] - y.v[i];
  return r;
}
template <typename T, int N>
Dual<T, N> operator*(const Dual<T, N>& x, const Dual<T, N>& y) {
  Dual<T, N> r;
  r.a = x.a * y.a;
  for (int i = 0; i < N; ++i) r.v[i] = x.a * y.v[i] + x.v[i] * y.a;
  return r;
}
template <typename T, int N>
Dual<T, N> operator/(const Dual<T, N>& x, const Dual<T, N>& y) {
  Dual<T, N> r;
  const T inv = T(1.0) / y.a;
  r.a = x.a * inv;
  // d(x/y) = (dx - (x/y) dy) / y
  for (int i = 0; i < N; ++i) r.v[i] = (x.v[i] - r.a * y.v[i]) * inv;
  return r;
}

// Mixed with a plain double: cheaper than promoting the double to a constant Dual.
template <typename T, int N>
Dual<T, N> operator+(const Dual<T, N>& x, double s) {
  Dual<T, N> r = x;
  r.a = x.a + s;
  return r;
}
template <typename T, int N>
Dual<T, N> operator+(double s, const Dual<T, N>& x) {
  return x + s;
}
template <typename T, int N>
Dual<T, N> operator-(const Dual<T, N>& x, double s) {
  Dual<T, N> r = x;
  r.a = x.a - s;
  return r;
}
template <typename T, int N>
Dual<T, N> operator-(double s, const Dual<T, N>& x) {
  Dual<T, N> r = -x;
  r.a = s - x.a;
  return r;
}
template <typename T, int N>
Dual<T, N> operator*(const Dual<T, N>& x, double s) {
  Dual<T, N> r;
  r.a = x.a * s;
  for (int i = 0; i < N; ++i) r.v[i] = x.v[i] * s;
  return r;
}
template <typename T, int N>
Dual<T, N> operator*(double s, const Dual<T, N>& x) {
  return x * s;
}
template <typename T, int N>
Dual<T, N> operator/(const Dual<T, N>& x, double s) {
  return x * (1.0 / s);
}
template <typename T, int N>
Dual<T, N> operator/(double s, const Dual<T, N>& x) {
  return Dual<T, N>(T(s)) / x;
}

// Comparisons look at the value only (used for branch selection, never differentiated).
template <typename T, int N>
bool operator<(const Dual<T, N>& x, double s) {
  return ScalarValue(x) < s;
}
template <typename T, int N>
bool operator>(const Dual<T, N>& x, double s) {
  return ScalarValue(x) > s;
}

// --- Elementary functions (found by argument-dependent lookup; recursive for nesting) -----

/// sin with derivative cos(a)·v.
template <typename T, int N>
Dual<T, N> sin(const Dual<T, N>& x) {
  using std::cos;
  using std::sin;
  Dual<T, N> r;
  r.a = sin(x.a);
  const T c = cos(x.a);
  for (int i = 0; i < N; ++i) r.v[i] = c * x.v[i];
  return r;
}
/// cos with derivative −sin(a)·v.
template <typename T, int N>
Dual<T, N> cos(const Dual<T, N>& x) {
  using std::cos;
  using std::sin;
  Dual<T, N> r;
  r.a = cos(x.a);
  const T s = -sin(x.a);
  for (int i = 0; i < N; ++i) r.v[i] = s * x.v[i];
  return r;
}
/// sqrt with derivative v / (2 sqrt(a)); not differentiable at 0 (callers avoid it).
template <typename T, int N>
Dual<T, N> sqrt(const Dual<T, N>& x) {
  using std::sqrt;
  Dual<T, N> r;
  r.a = sqrt(x.a);
  const T h = 0.5 / r.a;
  for (int i = 0; i < N; ++i) r.v[i] = h * x.v[i];
  return r;
}
/// atan2(y, x) with derivative (x dy − y dx) / (x² + y²).
template <typename T, int N>
Dual<T, N> atan2(const Dual<T, N>& y, const Dual<T, N>& x) {
  using std::atan2;
  Dual<T, N> r;
  r.a = atan2(y.a, x.a);
  const T inv_r2 = T(1.0) / (x.a * x.a + y.a * y.a);
  for (int i = 0; i < N; ++i) r.v[i] = (x.a * y.v[i] - y.a * x.v[i]) * inv_r2;
  return r;
}

}  // namespace design::coupling
