// The Table 5.1 FMC layup [+45/−45/−90/+90] (4 × 0.772 mm, inner → outer): E*, G*, the loss
// factors and ξn that Table 5.2 withholds, checked against a hand calculation written out
// below with the explicit ±45° and 90° forms of Q̄ (not the library's Tᵀ Q T product).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "design/core/units.h"
#include "design/material/equivalent_wall.h"
#include "design/material/reference_data.h"
#include "design/material/temperature.h"

namespace design::material {
namespace {

// Hand-calculation round-off only: the two computations are algebraically identical.
constexpr double kHandCalcTolerance = 1e-12;

struct PlyEnergy {
  double u1 = 0, u2 = 0, u12 = 0;
};

struct Hand {
  double q11, q22, q12, q66;  // Q of the ply
  double p11, p12, p66, p16;  // Q̄ of the +45° ply (Q̄22 = Q̄11, Q̄26 = Q̄16)
  double a11, a22, a12, a66;  // A (A16 = A26 = 0)
  double b11, b16, d16, d11;  // a few B and D entries
  double t0, t;
};

Hand HandCalculation() {
  const double e1 = 115e9, e2 = 0.275e9, g12 = 0.250e9, nu12 = 0.38;
  Hand h{};
  h.t0 = 0.772e-3;
  h.t = 4 * h.t0;
  const double nu21 = nu12 * e2 / e1;
  const double den = 1 - nu12 * nu21;
  h.q11 = e1 / den;
  h.q22 = e2 / den;
  h.q12 = nu12 * e2 / den;
  h.q66 = g12;
  // θ = ±45°: c² = s² = cs = ½ (|cs|), c⁴ = s⁴ = c²s² = ¼.
  h.p11 = (h.q11 + h.q22 + 2 * h.q12 + 4 * h.q66) / 4;
  h.p12 = (h.q11 + h.q22 - 4 * h.q66) / 4 + h.q12 / 2;
  h.p66 = (h.q11 + h.q22 - 2 * h.q12) / 4;
  h.p16 = (h.q11 - h.q22) / 4;  // +45°; the −45° ply has −p16
  // θ = 90°: Q̄11 = Q22, Q̄22 = Q11, Q̄12 = Q12, Q̄66 = Q66, Q̄16 = Q̄26 = 0.
  h.a11 = h.t0 * (2 * h.p11 + 2 * h.q22);
  h.a22 = h.t0 * (2 * h.p11 + 2 * h.q11);
  h.a12 = h.t0 * (2 * h.p12 + 2 * h.q12);
  h.a66 = h.t0 * (2 * h.p66 + 2 * h.q66);
  // z: +45 in [−2t0, −t0], −45 in [−t0, 0], 90 in [0, t0] and [t0, 2t0].
  // ½(z_hi² − z_lo²) = −3/2, −1/2, +1/2, +3/2 (×t0²); ⅓(z_hi³ − z_lo³) = 7/3, 1/3, 1/3, 7/3 (×t0³).
  h.b11 = h.t0 * h.t0 * (-1.5 * h.p11 - 0.5 * h.p11 + 0.5 * h.q22 + 1.5 * h.q22);
  h.b16 = h.t0 * h.t0 * (-1.5 * h.p16 + 0.5 * h.p16);
  h.d16 = h.t0 * h.t0 * h.t0 * (7.0 / 3 * h.p16 - 1.0 / 3 * h.p16);
  h.d11 = h.t0 * h.t0 * h.t0 * (8.0 / 3 * h.p11 + 8.0 / 3 * h.q22);
  return h;
}

void AddPly(const Hand& h, double e1, double e2, double g12, PlyEnergy* u) {
  u->u1 += 0.5 * (h.q11 * e1 + h.q12 * e2) * e1 * h.t0;
  u->u2 += 0.5 * (h.q12 * e1 + h.q22 * e2) * e2 * h.t0;
  u->u12 += 0.5 * h.q66 * g12 * g12 * h.t0;
}

double Eta(const PlyEnergy& u) {
  return (0.0011 * u.u1 + 0.080 * u.u2 + 0.085 * u.u12) / (u.u1 + u.u2 + u.u12);
}

TEST(FmcTable51, EquivalentPropertiesMatchHandCalculation) {
  const Hand h = HandCalculation();
  const EquivalentWall w = ComputeEquivalentWall(reference::FmcLayup());
  const LaminateStiffness& s = w.laminate.stiffness;

  EXPECT_NEAR(s.A(0, 0) / h.a11, 1, kHandCalcTolerance);
  EXPECT_NEAR(s.A(1, 1) / h.a22, 1, kHandCalcTolerance);
  EXPECT_NEAR(s.A(0, 1) / h.a12, 1, kHandCalcTolerance);
  EXPECT_NEAR(s.A(2, 2) / h.a66, 1, kHandCalcTolerance);
  EXPECT_NEAR(s.A(0, 2) / h.a11, 0, kHandCalcTolerance);
  EXPECT_NEAR(s.A(1, 2) / h.a11, 0, kHandCalcTolerance);
  EXPECT_NEAR(s.B(0, 0) / h.b11, 1, kHandCalcTolerance);
  EXPECT_NEAR(s.B(0, 2) / h.b16, 1, kHandCalcTolerance);
  EXPECT_NEAR(s.D(0, 2) / h.d16, 1, kHandCalcTolerance);
  EXPECT_NEAR(s.D(0, 0) / h.d11, 1, kHandCalcTolerance);

  const double det = h.a11 * h.a22 - h.a12 * h.a12;
  const double e_star = det / (h.a22 * h.t);
  const double g_star = h.a66 / h.t;
  const double e_hoop = det / (h.a11 * h.t);
  EXPECT_NEAR(w.youngs_modulus_Pa / e_star, 1, kHandCalcTolerance);
  EXPECT_NEAR(w.shear_modulus_Pa / g_star, 1, kHandCalcTolerance);
  EXPECT_NEAR(w.hoop_modulus_Pa / e_hoop, 1, kHandCalcTolerance);
  EXPECT_NEAR(w.density_kg_m3, 1650.0, 1e-12);

  // Bending: N = (1, 0, 0) ⇒ εx = A22/det, εy = −A12/det, γxy = 0.
  const double ex = h.a22 / det, ey = -h.a12 / det;
  PlyEnergy ub;
  AddPly(h, (ex + ey) / 2, (ex + ey) / 2, -(ex - ey), &ub);  // +45
  AddPly(h, (ex + ey) / 2, (ex + ey) / 2, +(ex - ey), &ub);  // −45
  AddPly(h, ey, ex, 0.0, &ub);                               // −90
  AddPly(h, ey, ex, 0.0, &ub);                               // +90
  // Torsion: N = (0, 0, 1) ⇒ γxy = 1/A66. ±45: ε1 = ±γ/2, ε2 = ∓γ/2, γ12 = 0; 90: γ12 = −γ.
  const double g = 1 / h.a66;
  PlyEnergy ut;
  AddPly(h, g / 2, -g / 2, 0.0, &ut);
  AddPly(h, -g / 2, g / 2, 0.0, &ut);
  AddPly(h, 0.0, 0.0, -g, &ut);
  AddPly(h, 0.0, 0.0, -g, &ut);
  const double eta_b = Eta(ub), eta_t = Eta(ut);
  EXPECT_NEAR(w.bending.loss_factor / eta_b, 1, kHandCalcTolerance);
  EXPECT_NEAR(w.torsion.loss_factor / eta_t, 1, kHandCalcTolerance);
  const double xi = eta_b / (2 * units::kPi * 10.0);
  EXPECT_NEAR(w.stiffness_damping_s / xi, 1, kHandCalcTolerance);

  const LaminateAnalysis& a = w.laminate;
  EXPECT_FALSE(a.couplings.symmetric);
  EXPECT_TRUE(a.couplings.balanced);

  // The withheld Table 5.2 values, printed for the validation record.
  std::printf("FMC Table 5.1 layup [+45/-45/-90/+90], t = %.3f mm (inner -> outer)\n", 1e3 * h.t);
  std::printf("  E*  (membrane, App. F)    = %.6g GPa   (free curvature: %.6g GPa, %+.3f %%)\n",
              w.youngs_modulus_Pa / 1e9, a.free_curvature.axial_modulus_Pa / 1e9,
              100 * a.axial_modulus_relative_difference);
  std::printf("  G*  (membrane, App. F)    = %.6g GPa   (free curvature: %.6g GPa, %+.3f %%)\n",
              w.shear_modulus_Pa / 1e9, a.free_curvature.shear_modulus_Pa / 1e9,
              100 * a.shear_modulus_relative_difference);
  std::printf("  E*_hoop                   = %.6g GPa   (free curvature: %.6g GPa, %+.3f %%)\n",
              w.hoop_modulus_Pa / 1e9, a.free_curvature.hoop_modulus_Pa / 1e9,
              100 * a.hoop_modulus_relative_difference);
  std::printf("  nu_xy                     = %.6g\n", a.membrane.axial_hoop_poisson);
  std::printf("  eta bending               = %.6g (U1 %.4f, U2 %.4f, U12 %.4f)\n",
              w.bending.loss_factor, w.bending.longitudinal_energy_fraction,
              w.bending.transverse_energy_fraction, w.bending.shear_energy_fraction);
  std::printf("  eta torsion               = %.6g (U1 %.4f, U2 %.4f, U12 %.4f)\n",
              w.torsion.loss_factor, w.torsion.longitudinal_energy_fraction,
              w.torsion.transverse_energy_fraction, w.torsion.shear_energy_fraction);
  std::printf("  xi_n = eta_b/(2 pi 10 Hz) = %.6g s\n", w.stiffness_damping_s);
  std::printf("  couplings: extension-bending %.4g, extension-shear %.3g, bending-twist %.4g\n",
              a.couplings.extension_bending, a.couplings.extension_shear,
              a.couplings.bending_twist);
  const EquivalentWall wf = ComputeEquivalentWall(
      reference::FmcLayup(), EquivalentWallOptions{10.0, WallDeformation::kFreeCurvature});
  std::printf("  free curvature: eta_b = %.6g, eta_t = %.6g, xi_n = %.6g s\n",
              wf.bending.loss_factor, wf.torsion.loss_factor, wf.stiffness_damping_s);
  const TemperatureDeviationRange r = ValidTemperatureDeviationRange(MakeTemperatureDependent(
      w, reference::FmcTemperatureSensitivity(), reference::FmcNominalTemperature_K()));
  std::printf("  valid deviation range (%.6g, %.6g) K = (%.6g, %.6g) degF\n", r.lowest_K,
              r.highest_K, r.lowest_K * 1.8, r.highest_K * 1.8);
}

// The stacking order is not stated by the thesis: the membrane results (A) do not depend on it,
// only B, D and the free-curvature variants do.
TEST(FmcTable51, MembranePropertiesIndependentOfStackingOrder) {
  const EquivalentWall a = ComputeEquivalentWall(reference::FmcLayup());
  Layup reversed = reference::FmcLayup();
  std::swap(reversed.plies[0], reversed.plies[3]);
  std::swap(reversed.plies[1], reversed.plies[2]);
  const EquivalentWall b = ComputeEquivalentWall(reversed);
  EXPECT_NEAR(a.youngs_modulus_Pa / b.youngs_modulus_Pa, 1, 1e-14);
  EXPECT_NEAR(a.shear_modulus_Pa / b.shear_modulus_Pa, 1, 1e-14);
  EXPECT_NEAR(a.bending.loss_factor / b.bending.loss_factor, 1, 1e-14);
  EXPECT_NEAR(a.torsion.loss_factor / b.torsion.loss_factor, 1, 1e-14);
  // Reversing the stack flips the sign of B.
  EXPECT_NEAR(a.laminate.stiffness.B(0, 0), -b.laminate.stiffness.B(0, 0),
              1e-12 * std::abs(a.laminate.stiffness.B(0, 0)));
}

}  // namespace
}  // namespace design::material
