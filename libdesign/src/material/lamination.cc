#include "design/material/lamination.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "design/core/error.h"

namespace design::material {
namespace {

EquivalentModuli ModuliFromCompliance(const Eigen::Matrix3d& a, double thickness_m) {
  EquivalentModuli m;
  m.axial_modulus_Pa = 1.0 / (thickness_m * a(0, 0));
  m.hoop_modulus_Pa = 1.0 / (thickness_m * a(1, 1));
  m.shear_modulus_Pa = 1.0 / (thickness_m * a(2, 2));
  m.axial_hoop_poisson = -a(0, 1) / a(0, 0);
  return m;
}

void RequireValid(const Layup& layup) {
  std::string why;
  DESIGN_THROW_UNLESS(layup.IsValid(&why), "invalid layup: " + why);
}

// Relative threshold below which a coupling term counts as zero: far above the round-off of
// the z-weighted sums (~1e-16) and far below any physical coupling.
constexpr double kZeroCouplingTolerance = 1e-12;

}  // namespace

Eigen::Matrix3d ReducedStiffness(const OrthotropicPly& ply) {
  const double e1 = ply.longitudinal_modulus_Pa;
  const double e2 = ply.transverse_modulus_Pa;
  const double nu12 = ply.major_poisson_ratio;
  const double nu21 = ply.MinorPoissonRatio();
  const double denom = 1.0 - nu12 * nu21;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = e1 / denom;
  q(1, 1) = e2 / denom;
  q(0, 1) = q(1, 0) = nu12 * e2 / denom;
  q(2, 2) = ply.in_plane_shear_modulus_Pa;
  return q;
}

Eigen::Matrix3d StrainToPlyAxes(double angle_rad) {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  Eigen::Matrix3d t;
  t << c * c, s * s, c * s,  //
      s * s, c * c, -c * s,  //
      -2.0 * c * s, 2.0 * c * s, c * c - s * s;
  return t;
}

Eigen::Matrix3d TransformedReducedStiffness(const OrthotropicPly& ply, double angle_rad) {
  // Strain energy is frame independent: σ_wall · ε_wall = σ_ply · ε_ply with ε_ply = T ε_wall
  // gives σ_wall = Tᵀ σ_ply = Tᵀ Q T ε_wall.
  const Eigen::Matrix3d t = StrainToPlyAxes(angle_rad);
  return t.transpose() * ReducedStiffness(ply) * t;
}

Eigen::Matrix<double, 6, 6> LaminateStiffness::Abd() const {
  Eigen::Matrix<double, 6, 6> abd;
  abd << A, B, B, D;
  return abd;
}

Eigen::Matrix<double, 6, 6> LaminateStiffness::AbdCompliance() const {
  // The ABD matrix of a valid layup is symmetric positive definite: Cholesky is exact enough.
  return Abd().llt().solve(Eigen::Matrix<double, 6, 6>::Identity());
}

Eigen::Matrix3d LaminateStiffness::ReducedBendingStiffness() const {
  return D - B * A.llt().solve(B);
}

LaminateStiffness ComputeLaminateStiffness(const Layup& layup) {
  RequireValid(layup);
  LaminateStiffness s;
  s.thickness_m = layup.Thickness();
  double z_lo = -0.5 * s.thickness_m;
  for (const Ply& ply : layup.plies) {
    const double z_hi = z_lo + ply.thickness_m;
    const Eigen::Matrix3d qbar = TransformedReducedStiffness(ply.material, ply.angle_rad);
    s.A += qbar * (z_hi - z_lo);
    s.B += qbar * (0.5 * (z_hi * z_hi - z_lo * z_lo));
    s.D += qbar * ((z_hi * z_hi * z_hi - z_lo * z_lo * z_lo) / 3.0);
    z_lo = z_hi;
  }
  return s;
}

LaminateAnalysis AnalyzeLaminate(const Layup& layup) {
  LaminateAnalysis r;
  r.stiffness = ComputeLaminateStiffness(layup);
  r.density_kg_m3 = layup.Density();
  const LaminateStiffness& s = r.stiffness;
  const double t = s.thickness_m;

  const Eigen::Matrix3d a_membrane = s.A.llt().solve(Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d a_free = s.AbdCompliance().topLeftCorner<3, 3>();
  r.membrane = ModuliFromCompliance(a_membrane, t);
  r.free_curvature = ModuliFromCompliance(a_free, t);
  r.axial_modulus_relative_difference =
      r.free_curvature.axial_modulus_Pa / r.membrane.axial_modulus_Pa - 1.0;
  r.hoop_modulus_relative_difference =
      r.free_curvature.hoop_modulus_Pa / r.membrane.hoop_modulus_Pa - 1.0;
  r.shear_modulus_relative_difference =
      r.free_curvature.shear_modulus_Pa / r.membrane.shear_modulus_Pa - 1.0;

  const Eigen::Matrix3d& A = s.A;
  const Eigen::Matrix3d& D = s.D;
  const double scale_b = std::sqrt(A.diagonal().maxCoeff() * D.diagonal().maxCoeff());
  CouplingReport& c = r.couplings;
  c.extension_bending = s.B.cwiseAbs().maxCoeff() / scale_b;
  c.extension_shear = std::max(std::abs(A(0, 2)) / std::sqrt(A(0, 0) * A(2, 2)),
                               std::abs(A(1, 2)) / std::sqrt(A(1, 1) * A(2, 2)));
  c.bending_twist = std::max(std::abs(D(0, 2)) / std::sqrt(D(0, 0) * D(2, 2)),
                             std::abs(D(1, 2)) / std::sqrt(D(1, 1) * D(2, 2)));
  c.symmetric = c.extension_bending <= kZeroCouplingTolerance;
  c.balanced = c.extension_shear <= kZeroCouplingTolerance;
  return r;
}

}  // namespace design::material
