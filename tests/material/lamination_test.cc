// Classical lamination theory against closed forms, Jones's explicit transformation formulas,
// the Tsai–Pagano invariants and structural invariants.

#include "design/material/lamination.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "design/core/units.h"
#include "material/matrix_compare.h"

namespace design::material {
namespace {

using testing::MatricesNear;
constexpr double kDeg = units::kDegToRad;
// Round-off of sums of a few products of O(1e11) numbers: relative 1e-12 is generous.
constexpr double kRoundOff = 1e-12;

// A carbon/epoxy ply (T300/5208-like; the values only need to be orthotropic and valid).
OrthotropicPly CarbonEpoxy() {
  OrthotropicPly p;
  p.density_kg_m3 = 1600.0;
  p.longitudinal_modulus_Pa = 181e9;
  p.transverse_modulus_Pa = 10.3e9;
  p.in_plane_shear_modulus_Pa = 7.17e9;
  p.major_poisson_ratio = 0.28;
  return p;
}

// Q from inverting the plane-stress compliance S (Jones 1975 Eq. 2.60), a second route to Q.
Eigen::Matrix3d QFromCompliance(const OrthotropicPly& p) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s(0, 0) = 1.0 / p.longitudinal_modulus_Pa;
  s(1, 1) = 1.0 / p.transverse_modulus_Pa;
  s(0, 1) = s(1, 0) = -p.major_poisson_ratio / p.longitudinal_modulus_Pa;
  s(2, 2) = 1.0 / p.in_plane_shear_modulus_Pa;
  return s.inverse();
}

// Jones 1975 Eq. 2.85, the explicit trigonometric form of Q̄ (independent of the matrix
// product used by the library).
Eigen::Matrix3d JonesQbar(const Eigen::Matrix3d& q, double th) {
  const double c = std::cos(th), s = std::sin(th);
  const double q11 = q(0, 0), q22 = q(1, 1), q12 = q(0, 1), q66 = q(2, 2);
  Eigen::Matrix3d r;
  r(0, 0) = q11 * std::pow(c, 4) + 2 * (q12 + 2 * q66) * s * s * c * c + q22 * std::pow(s, 4);
  r(1, 1) = q11 * std::pow(s, 4) + 2 * (q12 + 2 * q66) * s * s * c * c + q22 * std::pow(c, 4);
  r(0, 1) = (q11 + q22 - 4 * q66) * s * s * c * c + q12 * (std::pow(s, 4) + std::pow(c, 4));
  r(2, 2) =
      (q11 + q22 - 2 * q12 - 2 * q66) * s * s * c * c + q66 * (std::pow(s, 4) + std::pow(c, 4));
  r(0, 2) = (q11 - q12 - 2 * q66) * s * std::pow(c, 3) + (q12 - q22 + 2 * q66) * std::pow(s, 3) * c;
  r(1, 2) = (q11 - q12 - 2 * q66) * std::pow(s, 3) * c + (q12 - q22 + 2 * q66) * s * std::pow(c, 3);
  r(1, 0) = r(0, 1);
  r(2, 0) = r(0, 2);
  r(2, 1) = r(1, 2);
  return r;
}

TEST(Lamination, ReducedStiffnessEqualsInverseCompliance) {
  const OrthotropicPly p = CarbonEpoxy();
  const Eigen::Matrix3d q = ReducedStiffness(p);
  EXPECT_TRUE(MatricesNear(q, QFromCompliance(p), kRoundOff, q.cwiseAbs().maxCoeff()));
}

TEST(Lamination, TransformedStiffnessMatchesJonesExplicitFormulas) {
  const OrthotropicPly p = CarbonEpoxy();
  const Eigen::Matrix3d q = ReducedStiffness(p);
  for (double deg : {-90.0, -60.0, -45.0, -10.0, 0.0, 15.0, 30.0, 45.0, 72.0, 90.0, 135.0}) {
    SCOPED_TRACE(deg);
    const Eigen::Matrix3d qbar = TransformedReducedStiffness(p, deg * kDeg);
    EXPECT_TRUE(MatricesNear(qbar, JonesQbar(q, deg * kDeg), kRoundOff, q(0, 0)));
  }
}

TEST(Lamination, PlyAngleIsDefinedModuloPi) {
  const OrthotropicPly p = CarbonEpoxy();
  const double scale = p.longitudinal_modulus_Pa;
  EXPECT_TRUE(MatricesNear(TransformedReducedStiffness(p, -90 * kDeg),
                           TransformedReducedStiffness(p, 90 * kDeg), kRoundOff, scale));
  EXPECT_TRUE(MatricesNear(TransformedReducedStiffness(p, 30 * kDeg),
                           TransformedReducedStiffness(p, 210 * kDeg), kRoundOff, scale));
}

TEST(Lamination, UnidirectionalPlyReturnsPlyConstants) {
  const OrthotropicPly p = CarbonEpoxy();
  const double t = 1e-3;
  {
    const LaminateAnalysis a = AnalyzeLaminate(MakeLayup(p, {0.0}, t));
    EXPECT_NEAR(a.membrane.axial_modulus_Pa / p.longitudinal_modulus_Pa, 1.0, kRoundOff);
    EXPECT_NEAR(a.membrane.hoop_modulus_Pa / p.transverse_modulus_Pa, 1.0, kRoundOff);
    EXPECT_NEAR(a.membrane.shear_modulus_Pa / p.in_plane_shear_modulus_Pa, 1.0, kRoundOff);
    EXPECT_NEAR(a.membrane.axial_hoop_poisson, p.major_poisson_ratio, kRoundOff);
    EXPECT_TRUE(a.couplings.symmetric);
    EXPECT_TRUE(a.couplings.balanced);
  }
  {
    const LaminateAnalysis a = AnalyzeLaminate(MakeLayup(p, {90 * kDeg}, t));
    EXPECT_NEAR(a.membrane.axial_modulus_Pa / p.transverse_modulus_Pa, 1.0, kRoundOff);
    EXPECT_NEAR(a.membrane.hoop_modulus_Pa / p.longitudinal_modulus_Pa, 1.0, kRoundOff);
    EXPECT_NEAR(a.membrane.shear_modulus_Pa / p.in_plane_shear_modulus_Pa, 1.0, kRoundOff);
    EXPECT_NEAR(a.membrane.axial_hoop_poisson / p.MinorPoissonRatio(), 1.0, kRoundOff);
  }
}

// Two-ply cross-ply [0/90] of ply thickness h (0° inner at z ∈ [−h, 0], 90° outer at [0, h]):
// A = h(Q0 + Q90), B = ½h²(Q90 − Q0), D = ⅓h³(Q0 + Q90), derived by hand from Jones Eq. 4.24.
TEST(Lamination, CrossPlyMatchesClosedForm) {
  const OrthotropicPly p = CarbonEpoxy();
  const double h = 0.5e-3;
  const LaminateStiffness s = ComputeLaminateStiffness(MakeLayup(p, {0.0, 90 * kDeg}, h));
  const Eigen::Matrix3d q0 = QFromCompliance(p);
  Eigen::Matrix3d q90 = q0;
  std::swap(q90(0, 0), q90(1, 1));
  const Eigen::Matrix3d a = h * (q0 + q90);
  const Eigen::Matrix3d b = 0.5 * h * h * (q90 - q0);
  const Eigen::Matrix3d d = h * h * h / 3.0 * (q0 + q90);
  EXPECT_TRUE(MatricesNear(s.A, a, 1e-10, a.cwiseAbs().maxCoeff()));
  EXPECT_TRUE(MatricesNear(s.B, b, 1e-10, b.cwiseAbs().maxCoeff()));
  EXPECT_TRUE(MatricesNear(s.D, d, 1e-10, d.cwiseAbs().maxCoeff()));
  EXPECT_DOUBLE_EQ(s.thickness_m, 2 * h);
  // B11 = ½h²(Q22 − Q11) < 0 and B22 = −B11: extension–bending coupling, no shear coupling.
  EXPECT_LT(s.B(0, 0), 0.0);
  EXPECT_NEAR(s.B(1, 1), -s.B(0, 0), kRoundOff * std::abs(s.B(0, 0)));
  const LaminateAnalysis an = AnalyzeLaminate(MakeLayup(p, {0.0, 90 * kDeg}, h));
  EXPECT_FALSE(an.couplings.symmetric);
  EXPECT_TRUE(an.couplings.balanced);
  EXPECT_GT(an.couplings.extension_bending, 0.1);
  EXPECT_LT(an.couplings.bending_twist, kRoundOff);
  // Free curvature softens the axial response.
  EXPECT_LT(an.axial_modulus_relative_difference, 0.0);
}

// [0/45/−45/90]s is quasi-isotropic: A = t·(isotropic), with the Tsai–Pagano invariants
// U1 = (3Q11 + 3Q22 + 2Q12 + 4Q66)/8 and U4 = (Q11 + Q22 + 6Q12 − 4Q66)/8 giving
// A11 = A22 = U1 t, A12 = U4 t, A66 = (U1 − U4)/2 t, E_iso = (U1² − U4²)/U1
// (Tsai & Pagano 1968; Jones 1975 §2.7, Eq. 2.97).
TEST(Lamination, QuasiIsotropicLaminateIsIsotropicInPlane) {
  const OrthotropicPly p = CarbonEpoxy();
  const double h = 0.125e-3;
  const std::vector<double> base = {0.0, 45.0, -45.0, 90.0, 90.0, -45.0, 45.0, 0.0};
  const Eigen::Matrix3d q = QFromCompliance(p);
  const double u1 = (3 * q(0, 0) + 3 * q(1, 1) + 2 * q(0, 1) + 4 * q(2, 2)) / 8;
  const double u4 = (q(0, 0) + q(1, 1) + 6 * q(0, 1) - 4 * q(2, 2)) / 8;
  const double e_iso = (u1 * u1 - u4 * u4) / u1;
  for (double rotation_deg : {0.0, 10.0, 22.5, 37.0, 60.0}) {
    SCOPED_TRACE(rotation_deg);
    std::vector<double> angles;
    for (double a : base) angles.push_back((a + rotation_deg) * kDeg);
    const Layup layup = MakeLayup(p, angles, h);
    const LaminateAnalysis an = AnalyzeLaminate(layup);
    const Eigen::Matrix3d& A = an.stiffness.A;
    const double t = an.stiffness.thickness_m;
    const double scale = A(0, 0);
    EXPECT_NEAR(A(0, 0), u1 * t, 1e-12 * scale);
    EXPECT_NEAR(A(1, 1), u1 * t, 1e-12 * scale);
    EXPECT_NEAR(A(0, 1), u4 * t, 1e-12 * scale);
    EXPECT_NEAR(A(2, 2), 0.5 * (A(0, 0) - A(0, 1)), 1e-12 * scale);
    EXPECT_NEAR(A(0, 2), 0.0, 1e-12 * scale);
    EXPECT_NEAR(A(1, 2), 0.0, 1e-12 * scale);
    EXPECT_TRUE(an.couplings.symmetric);
    EXPECT_TRUE(an.couplings.balanced);
    EXPECT_NEAR(an.membrane.axial_modulus_Pa / e_iso, 1.0, 1e-12);
    EXPECT_NEAR(an.membrane.hoop_modulus_Pa / e_iso, 1.0, 1e-12);
    EXPECT_NEAR(an.membrane.shear_modulus_Pa / (0.5 * (u1 - u4)), 1.0, 1e-12);
  }
}

// Structural invariants on seeded random layups: A and D symmetric positive definite; B = 0
// for mid-plane symmetric stacks; A16 = A26 = 0 for balanced ones; for symmetric stacks the
// free-curvature moduli equal the membrane moduli.
TEST(Lamination, InvariantsHoldForRandomLayups) {
  const OrthotropicPly p = CarbonEpoxy();
  std::mt19937 rng(20050101);
  std::uniform_real_distribution<double> angle(-90.0, 90.0);
  std::uniform_real_distribution<double> thick(0.1e-3, 1.0e-3);
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE(trial);
    // Half stack, then mirrored (symmetric); and a balanced one (+θ, −θ pairs, unsymmetric).
    Layup half, symmetric, balanced;
    const int n = 1 + trial % 4;
    for (int k = 0; k < n; ++k) half.plies.push_back(Ply{p, angle(rng) * kDeg, thick(rng)});
    symmetric = half;
    for (int k = n - 1; k >= 0; --k) symmetric.plies.push_back(half.plies[k]);
    for (const Ply& ply : half.plies) {
      balanced.plies.push_back(ply);
      balanced.plies.push_back(Ply{p, -ply.angle_rad, ply.thickness_m});
    }
    for (const Layup* l : {&half, &symmetric, &balanced}) {
      const LaminateStiffness s = ComputeLaminateStiffness(*l);
      EXPECT_TRUE(MatricesNear(s.A, s.A.transpose(), kRoundOff, s.A.cwiseAbs().maxCoeff()));
      EXPECT_TRUE(MatricesNear(s.D, s.D.transpose(), kRoundOff, s.D.cwiseAbs().maxCoeff()));
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s.A).eigenvalues().minCoeff(), 0.0);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s.D).eigenvalues().minCoeff(), 0.0);
      using Matrix6d = Eigen::Matrix<double, 6, 6>;
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(s.Abd()).eigenvalues().minCoeff(), 0.0);
    }
    // D* = D − B A⁻¹ B is the inverse of the bending block of the full compliance.
    const LaminateStiffness sh = ComputeLaminateStiffness(half);
    const Eigen::Matrix3d d_star = sh.AbdCompliance().bottomRightCorner<3, 3>().inverse();
    EXPECT_TRUE(
        MatricesNear(sh.ReducedBendingStiffness(), d_star, 1e-9, sh.D.cwiseAbs().maxCoeff()));
    const LaminateAnalysis sym = AnalyzeLaminate(symmetric);
    EXPECT_TRUE(sym.couplings.symmetric) << sym.couplings.extension_bending;
    EXPECT_NEAR(sym.axial_modulus_relative_difference, 0.0, 1e-10);
    EXPECT_NEAR(sym.shear_modulus_relative_difference, 0.0, 1e-10);
    const LaminateAnalysis bal = AnalyzeLaminate(balanced);
    EXPECT_TRUE(bal.couplings.balanced) << bal.couplings.extension_shear;
  }
}

}  // namespace
}  // namespace design::material
