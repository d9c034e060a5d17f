// Torsional buckling: the AH-64 tube against Table 4.1 (3359 N·m), the formulas against their
// closed forms written out here, regime continuity, the orthotropic → isotropic reduction and
// Greenhill buckling.

#include "design/section/torsional_buckling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/material/lamination.h"
#include "design/material/reference_data.h"

namespace design::section {
namespace {

constexpr double kPi = units::kPi;
constexpr double kRoundOff = 1e-12;

// Table 4.1: AH-64 tail-rotor shaft segment.
constexpr double kOd = 0.1143, kWall = 1.651e-3, kLength = 3.335, kE = 75e9, kG = 27e9;
constexpr double kThesisBucklingTorque = 3359.0;  // N·m, Table 4.1
const double kNu = kE / (2 * kG) - 1;             // 0.3889, implied by E and G

TEST(TorsionalBuckling, Ah64TubeReproducesTable41) {
  const TubeSection s{kOd, kWall};
  TorsionalBucklingOptions o;
  o.length_m = kLength;
  const TorsionalBucklingResult r = TorsionalBuckling(s, IsotropicWall(kE, kNu, kWall), o);
  std::printf("AH-64 tube: %s\n", r.message.c_str());
  std::printf(
      "  drive-shaft 0.272 formula %.1f N*m (%+.2f %% vs 3359), classical %.1f N*m "
      "(%+.2f %%), Batdorf moderate-length %.1f N*m, Z = %.0f, Z_long = %.0f\n",
      r.shell_long_drive_shaft_Nm, 100 * (r.shell_long_drive_shaft_Nm / 3359 - 1),
      r.shell_long_classical_Nm, 100 * (r.shell_long_classical_Nm / 3359 - 1),
      r.shell_moderate_length_Nm, r.batdorf_z, r.batdorf_z_long);
  // The thesis does not say which formula it used. The 0.272 long-tube formula with the mean
  // radius lands 0.30 % above 3359 N·m, the closest of the candidates (classical long tube
  // −1.7 %, Batdorf moderate-length −10 %). The residual is not explained: OD and wall are
  // exact inch sizes (4.5 in, 0.065 in); T ∝ √R, so exactly 3359 N·m needs R = 55.98 mm,
  // between the inner (55.50 mm) and mean (56.32 mm) radius; rounded moduli in the original
  // (imperial) computation would also do it. Tolerance 0.5 %: it passes the 0.272 formula and
  // fails every other candidate.
  constexpr double kThesisTolerance = 5e-3;
  EXPECT_NEAR(r.shell_long_drive_shaft_Nm / kThesisBucklingTorque, 1.0, kThesisTolerance);
  EXPECT_TRUE(r.long_tube);
  EXPECT_EQ(r.governing, BucklingMode::kShell);
  EXPECT_NEAR(r.critical_Nm, r.shell_long_drive_shaft_Nm, 0.0);
  EXPECT_GT(r.greenhill_Nm, 30 * r.critical_Nm);  // thin tubes: shell buckling first

  // The formulas, written out independently.
  const double rm = kOd / 2 - kWall / 2;
  const double tr = kWall / rm;
  const double drive = 2 * kPi * rm * rm * kWall * 0.272 * kE * std::pow(tr, 1.5);
  const double classical = 2 * kPi * rm * rm * kWall * kE /
                           (3 * std::sqrt(2.0) * std::pow(1 - kNu * kNu, 0.75)) * std::pow(tr, 1.5);
  const double z = kLength * kLength * std::sqrt(1 - kNu * kNu) / (rm * kWall);
  const double moderate = 2 * kPi * rm * rm * kWall * 0.85 * std::pow(z, 0.75) * kPi * kPi * kE *
                          kWall * kWall / (12 * (1 - kNu * kNu) * kLength * kLength);
  EXPECT_NEAR(r.shell_long_drive_shaft_Nm / drive, 1, kRoundOff);
  EXPECT_NEAR(r.shell_long_classical_Nm / classical, 1, kRoundOff);
  EXPECT_NEAR(r.shell_moderate_length_Nm / moderate, 1, kRoundOff);
  EXPECT_NEAR(r.batdorf_z / z, 1, kRoundOff);
  // The lead's hand numbers: 0.272 → ≈3368 N·m, classical → ≈3300 N·m.
  EXPECT_NEAR(drive, 3369, 1.0);
  EXPECT_NEAR(classical, 3302, 1.0);

  const double ei = kE * ComputeTubeProperties(s).second_moment_m4;
  EXPECT_NEAR(r.greenhill_Nm / (2 * kPi * ei / kLength), 1, kRoundOff);
}

// At Z = Z_long the moderate-length and selected long-tube torques coincide; shorter tubes
// are in the moderate-length regime and the moderate value governs.
TEST(TorsionalBuckling, RegimesMeetAtBatdorfZLong) {
  const TubeSection s{kOd, kWall};
  const TubeWall w = IsotropicWall(kE, kNu, kWall);
  for (LongTubeFormula f : {LongTubeFormula::kDriveShaftDesign, LongTubeFormula::kClassical}) {
    for (ShellEdgeCondition e :
         {ShellEdgeCondition::kSimplySupported, ShellEdgeCondition::kClamped}) {
      TorsionalBucklingOptions o;
      o.length_m = kLength;
      o.long_tube = f;
      o.edges = e;
      const TorsionalBucklingResult ref = TorsionalBuckling(s, w, o);
      const double rm = ComputeTubeProperties(s).mean_radius_m;
      o.length_m = std::sqrt(ref.batdorf_z_long * rm * kWall / std::sqrt(1 - kNu * kNu));
      const TorsionalBucklingResult at = TorsionalBuckling(s, w, o);
      const double selected = f == LongTubeFormula::kDriveShaftDesign ? at.shell_long_drive_shaft_Nm
                                                                      : at.shell_long_classical_Nm;
      EXPECT_NEAR(at.shell_moderate_length_Nm / selected, 1, 1e-10);
      o.length_m *= 0.5;
      const TorsionalBucklingResult shorter = TorsionalBuckling(s, w, o);
      EXPECT_FALSE(shorter.long_tube);
      EXPECT_EQ(shorter.shell_Nm, shorter.shell_moderate_length_Nm);
      // τ ∝ L^{-1/2} in the moderate regime.
      EXPECT_NEAR(shorter.shell_moderate_length_Nm / at.shell_moderate_length_Nm, std::sqrt(2.0),
                  1e-10);
    }
  }
}

// An isotropic material written as a laminate (E1 = E2 = E, G12 = E/(2(1+ν)), ν12 = ν), in
// an unsymmetric multi-angle stack, must give exactly the isotropic long-tube torques.
TEST(TorsionalBuckling, OrthotropicFormulasReduceToIsotropic) {
  material::OrthotropicPly iso;
  iso.density_kg_m3 = 2800;
  iso.longitudinal_modulus_Pa = iso.transverse_modulus_Pa = kE;
  iso.major_poisson_ratio = 0.33;
  iso.in_plane_shear_modulus_Pa = kE / (2 * 1.33);
  const material::Layup layup = material::MakeLayup(iso, {0.3, -1.1, 0.7}, kWall / 3);
  const TubeWall lam = LaminatedWall(material::ComputeLaminateStiffness(layup));
  const TubeWall ref = IsotropicWall(kE, 0.33, kWall);
  EXPECT_NEAR(lam.axial_modulus_Pa / ref.axial_modulus_Pa, 1, kRoundOff);
  EXPECT_NEAR(lam.hoop_modulus_Pa / ref.hoop_modulus_Pa, 1, kRoundOff);
  EXPECT_NEAR(lam.hoop_bending_stiffness_Nm / ref.hoop_bending_stiffness_Nm, 1, kRoundOff);
  TorsionalBucklingOptions o;
  o.length_m = kLength;
  const TubeSection s{kOd, kWall};
  const TorsionalBucklingResult a = TorsionalBuckling(s, lam, o);
  const TorsionalBucklingResult b = TorsionalBuckling(s, ref, o);
  EXPECT_NEAR(a.shell_long_drive_shaft_Nm / b.shell_long_drive_shaft_Nm, 1, kRoundOff);
  EXPECT_NEAR(a.shell_long_classical_Nm / b.shell_long_classical_Nm, 1, kRoundOff);
  EXPECT_NEAR(a.greenhill_Nm / b.greenhill_Nm, 1, kRoundOff);
  EXPECT_TRUE(std::isnan(a.shell_moderate_length_Nm));
}

TEST(TorsionalBuckling, FmcTubeIsReported) {
  const material::Layup layup = material::reference::FmcLayup();
  const TubeWall w = LaminatedWall(material::ComputeLaminateStiffness(layup));
  TorsionalBucklingOptions o;
  o.length_m = 6.667;
  const TubeSection s{kOd, 3.089e-3};
  const TorsionalBucklingResult r = TorsionalBuckling(s, w, o);
  std::printf("FMC tube (Table 5.3, 6.667 m): %s\n", r.message.c_str());
  std::printf(
      "  Ex %.4g GPa, Etheta %.4g GPa, D*22 %.4g N*m; 0.272 formula %.1f N*m, "
      "classical %.1f N*m\n",
      w.axial_modulus_Pa / 1e9, w.hoop_modulus_Pa / 1e9, w.hoop_bending_stiffness_Nm,
      r.shell_long_drive_shaft_Nm, r.shell_long_classical_Nm);
  EXPECT_GT(r.critical_Nm, 0.0);
  EXPECT_TRUE(r.long_tube);
  // Hoop plies in the outer half: the 0.272 formula (membrane Eθ) and the D*22 formula differ
  // by far more than any isotropic wall allows (≤ 1.154), and the result says so.
  EXPECT_GT(r.shell_long_drive_shaft_Nm / r.shell_long_classical_Nm, 2.0);
  EXPECT_NE(r.message.find("WARNING"), std::string::npos);
  o.long_tube = LongTubeFormula::kLowerOfBoth;
  const TorsionalBucklingResult safe = TorsionalBuckling(s, w, o);
  EXPECT_EQ(safe.critical_Nm, std::min(safe.greenhill_Nm, safe.shell_long_classical_Nm));
}

TEST(TorsionalBuckling, SolidShaftGetsGreenhillOnly) {
  const double d = 9.525e-3, e = 193e9, l = 0.816;
  TorsionalBucklingOptions o;
  o.length_m = l;
  const TorsionalBucklingResult r =
      TorsionalBuckling(TubeSection{d, d / 2}, IsotropicWall(e, 0.29, d / 2), o);
  EXPECT_EQ(r.governing, BucklingMode::kGreenhill);
  EXPECT_NEAR(r.critical_Nm / (2 * kPi * e * kPi * std::pow(d, 4) / 64 / l), 1, kRoundOff);
  EXPECT_TRUE(std::isnan(r.shell_long_drive_shaft_Nm));
}

TEST(TorsionalBuckling, RejectsMismatchedOrInvalidInput) {
  TorsionalBucklingOptions o;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("length_m"), std::string::npos);
  o.length_m = 1.0;
  EXPECT_THROW(TorsionalBuckling(TubeSection{kOd, kWall}, IsotropicWall(kE, kNu, 2 * kWall), o),
               InputError);
  EXPECT_THROW(TorsionalBuckling(TubeSection{kOd, kOd}, IsotropicWall(kE, kNu, kWall), o),
               InputError);
  EXPECT_THROW(GreenhillTorque(-1.0, 1.0), InputError);
}

}  // namespace
}  // namespace design::section
