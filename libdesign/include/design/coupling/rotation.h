#pragma once
// Small 3x3 rotation algebra templated on the scalar, for the NCV coupling kinematics.
//
// The kinematics run on plain doubles and on (nested) dual numbers; Eigen would need NumTraits
// and mixed-scalar traits for the dual type, so this header carries the dozen lines it needs.
// Matrices are column-major frames: the columns of a frame matrix are its unit vectors
// expressed in the inertial frame n = [n1 n2 n3] (n1 along the nominal driveline axis).
//
// The one rotation sequence used everywhere (docs/ncv-conventions.md): a section frame is
// the static frame of its shaft, tilted without roll onto the elastically bent axis, then
// spun about that axis:
//   section = static · Tilt(v', w') · Spin(angle),
//   Tilt(v', w') = exp([ (0, −w', v') ]×)  (shortest-arc tilt, rotation vector ⊥ the axis).
// To second order Tilt equals the symmetric small-rotation matrix of thesis Eq. 2.5–2.6.

#include <array>
#include <cmath>

namespace design::coupling {

/// A 3x3 matrix of scalar T, row-major storage m[3 * row + col].
template <typename T>
struct Mat3 {
  std::array<T, 9> m{};

  /// Entry (row, col).
  T& operator()(int r, int c) { return m[static_cast<std::size_t>(3 * r + c)]; }
  /// Entry (row, col).
  const T& operator()(int r, int c) const { return m[static_cast<std::size_t>(3 * r + c)]; }

  /// The identity.
  static Mat3 Identity() {
    Mat3 a;
    for (int i = 0; i < 9; ++i) a.m[static_cast<std::size_t>(i)] = T(0.0);
    a(0, 0) = T(1.0);
    a(1, 1) = T(1.0);
    a(2, 2) = T(1.0);
    return a;
  }
  /// Converts a double matrix (e.g. a static frame) to this scalar.
  static Mat3 From(const Mat3<double>& b) {
    Mat3 a;
    for (int i = 0; i < 9; ++i)
      a.m[static_cast<std::size_t>(i)] = T(b.m[static_cast<std::size_t>(i)]);
    return a;
  }
};

/// Matrix product a·b.
template <typename T>
Mat3<T> operator*(const Mat3<T>& a, const Mat3<T>& b) {
  Mat3<T> c;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      T s = a(i, 0) * b(0, j);
      s = s + a(i, 1) * b(1, j);
      s = s + a(i, 2) * b(2, j);
      c(i, j) = s;
    }
  }
  return c;
}

/// Transpose (the inverse of a rotation).
template <typename T>
Mat3<T> Transpose(const Mat3<T>& a) {
  Mat3<T> t;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t(i, j) = a(j, i);
  }
  return t;
}

/// Spin about the first axis by `angle` (right-handed): columns e1, (0, c, s), (0, −s, c).
template <typename T>
Mat3<T> Spin(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  Mat3<T> r = Mat3<T>::Identity();
  r(1, 1) = c;
  r(1, 2) = -s;
  r(2, 1) = s;
  r(2, 2) = c;
  return r;
}

/// Rotation by the rotation vector ω = (0, −w, v) (Rodrigues), i.e. the shortest-arc tilt
/// of the first axis towards the second axis by v and towards the third axis by w, without
/// roll: Tilt(v, w)·e1 = (cos ρ, v sin ρ/ρ, w sin ρ/ρ), ρ = sqrt(v² + w²). Smooth (and
/// differentiable with dual numbers) at ρ = 0: sin ρ/ρ and (1 − cos ρ)/ρ² are evaluated as
/// series in ρ² below ρ² = 1e-2.
template <typename T>
Mat3<T> Tilt(const T& v, const T& w) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T rho2 = v * v + w * w;
  T sinc;       // sin ρ / ρ
  T one_m_cos;  // (1 − cos ρ) / ρ²
  if (rho2 < 1e-2) {
    // Alternating series in s = ρ²; 8 terms leave a remainder below 1e-2^8/17! ~ 3e-31.
    T term_a(1.0);
    T term_b(0.5);
    sinc = term_a;
    one_m_cos = term_b;
    for (int k = 1; k < 8; ++k) {
      term_a = term_a * rho2 * (-1.0 / ((2.0 * k) * (2.0 * k + 1.0)));
      term_b = term_b * rho2 * (-1.0 / ((2.0 * k + 1.0) * (2.0 * k + 2.0)));
      sinc = sinc + term_a;
      one_m_cos = one_m_cos + term_b;
    }
  } else {
    const T rho = sqrt(rho2);
    sinc = sin(rho) / rho;
    one_m_cos = (1.0 - cos(rho)) / rho2;
  }
  // K = [ω]× with ω = (0, ω2, ω3) = (0, −w, v); K² = ω ωᵀ − ρ² I.
  const T w2 = -w;
  const T w3 = v;
  Mat3<T> r = Mat3<T>::Identity();
  // I + sinc·K
  r(0, 1) = r(0, 1) - sinc * w3;
  r(0, 2) = r(0, 2) + sinc * w2;
  r(1, 0) = r(1, 0) + sinc * w3;
  r(2, 0) = r(2, 0) - sinc * w2;
  // + one_m_cos·K²; K² = [[−ρ², 0, 0], [0, ω2² − ρ², ω2ω3], [0, ω2ω3, ω3² − ρ²]]
  r(0, 0) = r(0, 0) - one_m_cos * rho2;
  r(1, 1) = r(1, 1) + one_m_cos * (w2 * w2 - rho2);
  r(1, 2) = r(1, 2) + one_m_cos * (w2 * w3);
  r(2, 1) = r(2, 1) + one_m_cos * (w2 * w3);
  r(2, 2) = r(2, 2) + one_m_cos * (w3 * w3 - rho2);
  return r;
}

}  // namespace design::coupling
