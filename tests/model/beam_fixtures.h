#pragma once
// Shared test fixtures: a steel shaft section and helpers that build planar (one bending plane)
// or full models of uniform beams with simple boundary conditions.

#include <cmath>
#include <vector>

#include "design/model/rotor_model.h"

namespace design::testing {

inline constexpr double kPi = 3.14159265358979323846;

/// Solid circular steel section of diameter d (kappa = 6(1+nu)/(7+6nu), Cowper 1966).
inline model::BeamSection SolidSteel(double d, double xi = 0.0) {
  const double nu = 0.3;
  model::BeamSection s;
  s.youngs_modulus_Pa = 2.1e11;
  s.shear_modulus_Pa = s.youngs_modulus_Pa / (2 * (1 + nu));
  s.density_kg_m3 = 7800;
  s.area_m2 = kPi * d * d / 4;
  s.area_moment_m4 = kPi * std::pow(d, 4) / 64;
  s.polar_moment_m4 = 2 * s.area_moment_m4;
  s.shear_coefficient = 6 * (1 + nu) / (7 + 6 * nu);
  s.structural_damping_s = xi;
  return s;
}

/// Which boundary condition at a beam end.
enum class End { kFree, kPinned, kClamped };

/// One uniform segment [0, L] with n elements; `planar` keeps only the v-plane bending DOFs
/// (v, th_z) by fixing u, w, phi, th_y at every node, so modes are single bending modes.
inline model::RotorSpec UniformBeam(const model::BeamSection& s, double L, int n, End left,
                                    End right, bool planar) {
  using model::Dof;
  model::RotorSpec spec;
  model::SegmentSpec seg;
  seg.name = "beam";
  seg.length_m = L;
  seg.section = s;
  seg.num_elements = n;
  spec.segments.push_back(seg);
  auto add_end = [&](double x, End e) {
    model::ConstraintSpec c;
    c.at = {0, x};
    if (e == End::kPinned) c.dofs = {Dof::kLateralY, Dof::kLateralZ};
    if (e == End::kClamped)
      c.dofs = {Dof::kLateralY, Dof::kLateralZ, Dof::kRotationY, Dof::kRotationZ};
    if (!c.dofs.empty()) spec.constraints.push_back(c);
  };
  add_end(0.0, left);
  add_end(L, right);
  if (planar) {
    for (int k = 0; k <= n; ++k) {
      model::ConstraintSpec c;
      c.at = {0, L * k / n};
      c.dofs = {Dof::kAxial, Dof::kLateralZ, Dof::kTorsion, Dof::kRotationY};
      spec.constraints.push_back(c);
    }
  }
  return spec;
}

}  // namespace design::testing
