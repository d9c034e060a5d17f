// Ply strains of a bent laminated tube (material/ply_strain.h) against hand CLT:
//  - a balanced [θ/−θ/−θ/θ] wall: εy = −(Q̄12/Q̄22) εx from Jones's explicit Q̄ forms (Eq. 2.85),
//    γxy = 0, the ply strains by the hand strain transformation, each ply at its outer radius;
//  - a single off-axis ply (unbalanced: the wall shears, γxy ≠ 0): the uniaxial stress
//    σx = Ex εx (1/Ex of Jones Eq. 2.98), the ply stresses σ1 = c²σx, σ2 = s²σx, τ12 = −cs σx and
//    the ply compliance — the stress route, independent of the strain route the code takes;
//  - the ratio against the maximum-strain allowables, with the governing allowable named.

#include "design/material/ply_strain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/material/reference_data.h"

namespace design::material {
namespace {

constexpr double kRoundOff = 1e-12;  // relative

OrthotropicPly CarbonEpoxy() {
  OrthotropicPly p;
  p.density_kg_m3 = 1600;
  p.longitudinal_modulus_Pa = 140e9;
  p.transverse_modulus_Pa = 10e9;
  p.in_plane_shear_modulus_Pa = 5e9;
  p.major_poisson_ratio = 0.3;
  return p;
}

TEST(PlyStrain, BalancedAnglePlyEqualsTheHandStrainTransformation) {
  const OrthotropicPly p = CarbonEpoxy();
  const double theta = 30 * units::kDegToRad, t = 1e-3, r_o = 0.05, kappa = 0.02;
  const Layup layup = MakeLayup(p, {theta, -theta, -theta, theta}, t);
  // Hand Q and Q̄ (Jones Eq. 2.61, 2.85).
  const double nu21 = p.major_poisson_ratio * p.transverse_modulus_Pa / p.longitudinal_modulus_Pa;
  const double den = 1 - p.major_poisson_ratio * nu21;
  const double q11 = p.longitudinal_modulus_Pa / den, q22 = p.transverse_modulus_Pa / den;
  const double q12 = p.major_poisson_ratio * p.transverse_modulus_Pa / den;
  const double q66 = p.in_plane_shear_modulus_Pa;
  const double c = std::cos(theta), s = std::sin(theta);
  const double qb12 =
      (q11 + q22 - 4 * q66) * s * s * c * c + q12 * (std::pow(s, 4) + std::pow(c, 4));
  const double qb22 =
      q11 * std::pow(s, 4) + 2 * (q12 + 2 * q66) * s * s * c * c + q22 * std::pow(c, 4);
  const double nu = qb12 / qb22;  // εy = −ν εx under N_x alone (A16 = A26 = 0)
  PlyStrainAllowables allow;
  allow.fibre_tension = 0.012;
  allow.fibre_compression = 0.009;
  allow.transverse_tension = 0.004;
  allow.transverse_compression = 0.02;
  allow.in_plane_shear = 0.01;
  const PlyStrainResult r = WorstPlyStrain(layup, r_o, kappa, allow);
  // The outermost ply (+θ at r_o) sees the largest strains.
  const double ex = kappa * r_o, ey = -nu * ex;
  const double e1 = c * c * ex + s * s * ey, e2 = s * s * ex + c * c * ey;
  const double g12 = -2 * c * s * ex + 2 * c * s * ey;
  const double ratio =
      std::max({std::abs(e1) / std::min(allow.fibre_tension, allow.fibre_compression),
                std::abs(e2) / std::min(allow.transverse_tension, allow.transverse_compression),
                std::abs(g12) / allow.in_plane_shear});
  std::cout << "[ achieved ] [30/-30/-30/30], kappa r_o = " << ex << ": eps1 " << r.epsilon1
            << " (hand " << e1 << "), eps2 " << r.epsilon2 << " (hand " << e2 << "), gamma12 "
            << r.gamma12 << " (hand " << g12 << "); ratio " << r.ratio << " (hand " << ratio << ", "
            << r.governing << ", ply " << r.ply << ")\n";
  EXPECT_EQ(r.ply, 3);
  EXPECT_NEAR(r.epsilon1, e1, kRoundOff * ex);
  EXPECT_NEAR(r.epsilon2, e2, kRoundOff * ex);
  EXPECT_NEAR(r.gamma12, g12, kRoundOff * ex);
  EXPECT_NEAR(r.ratio / ratio, 1.0, kRoundOff);
  // ε2 < 0 on the tension side: its compression-side value −ε2 > 0 meets the 0.4 % tension
  // allowable, the one that governs here.
  EXPECT_LT(e2, 0.0);
  EXPECT_EQ(r.governing, std::abs(g12) / allow.in_plane_shear > std::abs(e2) / 0.004
                             ? "in-plane shear"
                             : "transverse tension");
  // Linear in the curvature; zero curvature, zero ratio.
  EXPECT_NEAR(WorstPlyStrain(layup, r_o, 2 * kappa, allow).ratio / r.ratio, 2.0, kRoundOff);
  EXPECT_EQ(WorstPlyStrain(layup, r_o, 0.0, allow).ratio, 0.0);
}

TEST(PlyStrain, OffAxisPlyEqualsTheHandStressRoute) {
  const OrthotropicPly p = CarbonEpoxy();
  for (double deg : {0.0, 20.0, 45.0, 70.0, 90.0}) {
    const double theta = deg * units::kDegToRad, r_o = 0.04, kappa = 0.01;
    const Layup layup = MakeLayup(p, {theta}, 2e-3);
    const PlyStrainResult r = WorstPlyStrain(layup, r_o, kappa);
    const double c = std::cos(theta), s = std::sin(theta);
    const double E1 = p.longitudinal_modulus_Pa, E2 = p.transverse_modulus_Pa;
    const double G12 = p.in_plane_shear_modulus_Pa, nu12 = p.major_poisson_ratio;
    const double inv_ex = std::pow(c, 4) / E1 + (1 / G12 - 2 * nu12 / E1) * s * s * c * c +
                          std::pow(s, 4) / E2;  // Jones Eq. 2.98
    const double sx = kappa * r_o / inv_ex;
    const double s1 = c * c * sx, s2 = s * s * sx, t12 = -c * s * sx;
    const double e1 = s1 / E1 - nu12 * s2 / E1, e2 = -nu12 * s1 / E1 + s2 / E2, g12 = t12 / G12;
    const double scale = kappa * r_o;
    EXPECT_NEAR(r.epsilon1, e1, kRoundOff * scale) << deg;
    EXPECT_NEAR(r.epsilon2, e2, kRoundOff * scale) << deg;
    EXPECT_NEAR(r.gamma12, g12, kRoundOff * scale) << deg;
  }
}

TEST(PlyStrain, BadInputIsRefused) {
  const Layup layup = reference::FmcLayup();
  PlyStrainAllowables bad;
  bad.in_plane_shear = 0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("in_plane_shear"), std::string::npos) << why;
  EXPECT_THROW(WorstPlyStrain(layup, 0.05, 0.01, bad), InputError);
  EXPECT_THROW(WorstPlyStrain(layup, 0.05, -0.01), InputError);
  EXPECT_THROW(WorstPlyStrain(layup, 1e-3, 0.01), InputError);  // thinner than the wall
}

}  // namespace
}  // namespace design::material
