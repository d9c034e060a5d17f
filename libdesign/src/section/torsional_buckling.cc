#include "design/section/torsional_buckling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/core/validation.h"

namespace design::section {
namespace {

constexpr double kPi = units::kPi;
// τ = 0.272 (Ex Eθ³)^{1/4} (t/R)^{3/2}: the composite drive-shaft design coefficient.
constexpr double kDriveShaftCoefficient = 0.272;
// Largest t/R for which thin-shell buckling formulas are evaluated.
constexpr double kMaxThinWallRatio = 0.2;
// Ratio of the two long-tube values above which the result message warns. For isotropic walls
// the ratio is 0.272·3√2·(1−ν²)^{3/4}, at most 1.154 (ν = 0).
constexpr double kLongTubeSpreadWarning = 1.2;
// Relative mismatch allowed between the wall's and the section's thickness.
constexpr double kThicknessMatchTolerance = 1e-2;

double BatdorfCoefficient(ShellEdgeCondition edges) {
  return edges == ShellEdgeCondition::kClamped ? 0.93 : 0.85;
}

}  // namespace

bool TubeWall::IsValid(std::string* error) const {
  if (!Positive(thickness_m)) return Fail(error, "thickness_m must be positive");
  if (!Positive(axial_modulus_Pa)) return Fail(error, "axial_modulus_Pa must be positive");
  if (!Positive(hoop_modulus_Pa)) return Fail(error, "hoop_modulus_Pa must be positive");
  if (!Positive(hoop_bending_stiffness_Nm)) {
    return Fail(error, "hoop_bending_stiffness_Nm must be positive");
  }
  if (isotropic && !(poisson_ratio > -1.0 && poisson_ratio < 0.5)) {
    return Fail(error, "poisson_ratio must lie in (-1, 0.5) for an isotropic wall");
  }
  return true;
}

TubeWall IsotropicWall(double youngs_modulus_Pa, double poisson_ratio, double wall_thickness_m) {
  TubeWall w;
  w.thickness_m = wall_thickness_m;
  w.axial_modulus_Pa = youngs_modulus_Pa;
  w.hoop_modulus_Pa = youngs_modulus_Pa;
  w.hoop_bending_stiffness_Nm = youngs_modulus_Pa * wall_thickness_m * wall_thickness_m *
                                wall_thickness_m / (12.0 * (1.0 - poisson_ratio * poisson_ratio));
  w.poisson_ratio = poisson_ratio;
  w.isotropic = true;
  return w;
}

TubeWall LaminatedWall(const material::LaminateStiffness& stiffness) {
  const Eigen::Matrix3d a = stiffness.A.llt().solve(Eigen::Matrix3d::Identity());
  TubeWall w;
  w.thickness_m = stiffness.thickness_m;
  w.axial_modulus_Pa = 1.0 / (stiffness.thickness_m * a(0, 0));
  w.hoop_modulus_Pa = 1.0 / (stiffness.thickness_m * a(1, 1));
  w.hoop_bending_stiffness_Nm = stiffness.ReducedBendingStiffness()(1, 1);
  w.poisson_ratio = 0.0;
  w.isotropic = false;
  return w;
}

bool TorsionalBucklingOptions::IsValid(std::string* error) const {
  if (!Positive(length_m)) return Fail(error, "length_m must be positive");
  return true;
}

double GreenhillTorque(double bending_stiffness_EI_Nm2, double length_m) {
  DESIGN_THROW_UNLESS(Positive(bending_stiffness_EI_Nm2),
                      "bending_stiffness_EI_Nm2 must be positive");
  DESIGN_THROW_UNLESS(Positive(length_m), "length_m must be positive");
  return 2.0 * kPi * bending_stiffness_EI_Nm2 / length_m;
}

TorsionalBucklingResult TorsionalBuckling(const TubeSection& section, const TubeWall& wall,
                                          const TorsionalBucklingOptions& options) {
  std::string why;
  DESIGN_THROW_UNLESS(wall.IsValid(&why), "invalid TubeWall: " + why);
  DESIGN_THROW_UNLESS(options.IsValid(&why), "invalid TorsionalBucklingOptions: " + why);
  const TubeProperties p = ComputeTubeProperties(section);  // validates the section
  const double t = section.wall_thickness_m;
  DESIGN_THROW_UNLESS(std::abs(wall.thickness_m - t) <= kThicknessMatchTolerance * t,
                      "TubeWall.thickness_m = " + std::to_string(wall.thickness_m) +
                          " does not match the section's wall_thickness_m = " + std::to_string(t));
  const double r = p.mean_radius_m;
  const double length = options.length_m;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  TorsionalBucklingResult res;
  res.greenhill_Nm = GreenhillTorque(wall.axial_modulus_Pa * p.second_moment_m4, length);

  const double t_over_r = t / r;
  if (!section.IsHollow() || t_over_r > kMaxThinWallRatio) {
    res.shell_long_drive_shaft_Nm = res.shell_long_classical_Nm = nan;
    res.shell_moderate_length_Nm = res.batdorf_z = res.batdorf_z_long = nan;
    res.shell_Nm = std::numeric_limits<double>::infinity();
    res.long_tube = false;
    res.critical_Nm = res.greenhill_Nm;
    res.governing = BucklingMode::kGreenhill;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "wall not thin (t/R = %.3g > %.2g): shell buckling not evaluated; Greenhill "
                  "%.6g N*m governs",
                  t_over_r, kMaxThinWallRatio, res.greenhill_Nm);
    res.message = buf;
    return res;
  }

  // T = 2π R² t τ = 2π R² N_xy.
  const double torque_per_shear_flow = 2.0 * kPi * r * r;
  // (1)/(1o): τ = 0.272 (Ex Eθ³)^{1/4} (t/R)^{3/2}.
  const double tau_drive_shaft =
      kDriveShaftCoefficient *
      std::pow(wall.axial_modulus_Pa * std::pow(wall.hoop_modulus_Pa, 3), 0.25) *
      std::pow(t_over_r, 1.5);
  res.shell_long_drive_shaft_Nm = torque_per_shear_flow * t * tau_drive_shaft;
  // (2)/(2o): N_xy = 12^{3/4}/(3√2) D22^{3/4} (Ex t)^{1/4} / R^{3/2}.
  const double shear_flow_classical = std::pow(12.0, 0.75) / (3.0 * std::sqrt(2.0)) *
                                      std::pow(wall.hoop_bending_stiffness_Nm, 0.75) *
                                      std::pow(wall.axial_modulus_Pa * t, 0.25) / std::pow(r, 1.5);
  res.shell_long_classical_Nm = torque_per_shear_flow * shear_flow_classical;
  double selected_long = 0.0;
  switch (options.long_tube) {
    case LongTubeFormula::kDriveShaftDesign:
      selected_long = res.shell_long_drive_shaft_Nm;
      break;
    case LongTubeFormula::kClassical:
      selected_long = res.shell_long_classical_Nm;
      break;
    case LongTubeFormula::kLowerOfBoth:
      selected_long = std::min(res.shell_long_drive_shaft_Nm, res.shell_long_classical_Nm);
      break;
  }

  const double nu = wall.isotropic ? wall.poisson_ratio : 0.0;
  const double root = std::sqrt(1.0 - nu * nu);
  res.batdorf_z = length * length * root / (r * t);
  if (wall.isotropic) {
    const double e = wall.axial_modulus_Pa;
    const double c = BatdorfCoefficient(options.edges);
    const double ks = c * std::pow(res.batdorf_z, 0.75);
    const double tau_moderate =
        ks * kPi * kPi * e * t * t / (12.0 * (1.0 - nu * nu) * length * length);
    res.shell_moderate_length_Nm = torque_per_shear_flow * t * tau_moderate;
    // Long-tube coefficient C = τ / (E (t/R)^{3/2}) of the selected formula.
    const double coefficient =
        selected_long / (torque_per_shear_flow * t * e * std::pow(t_over_r, 1.5));
    res.batdorf_z_long =
        std::pow(c * kPi * kPi / (12.0 * coefficient * root), 4) / (t_over_r * t_over_r);
    res.long_tube = selected_long >= res.shell_moderate_length_Nm;
    res.shell_Nm = res.long_tube ? selected_long : res.shell_moderate_length_Nm;
  } else {
    res.shell_moderate_length_Nm = nan;
    res.batdorf_z_long = nan;
    res.long_tube = true;
    res.shell_Nm = selected_long;
  }

  res.governing =
      res.shell_Nm <= res.greenhill_Nm ? BucklingMode::kShell : BucklingMode::kGreenhill;
  res.critical_Nm = std::min(res.shell_Nm, res.greenhill_Nm);
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "%s governs at %.6g N*m (shell %.6g N*m, %s regime, Z = %.4g; Greenhill %.6g N*m)",
                res.governing == BucklingMode::kShell ? "shell buckling" : "Greenhill buckling",
                res.critical_Nm, res.shell_Nm,
                wall.isotropic ? (res.long_tube ? "long-tube" : "moderate-length")
                               : "long-tube (laminated wall: moderate-length not evaluated)",
                res.batdorf_z, res.greenhill_Nm);
  res.message = buf;
  const double spread = std::max(res.shell_long_drive_shaft_Nm, res.shell_long_classical_Nm) /
                        std::min(res.shell_long_drive_shaft_Nm, res.shell_long_classical_Nm);
  if (spread > kLongTubeSpreadWarning) {
    std::snprintf(buf, sizeof buf,
                  "; WARNING: long-tube formulas differ by a factor %.3g (0.272 formula %.6g N*m, "
                  "classical D*22 formula %.6g N*m): the wall's hoop bending stiffness is not "
                  "that of its membrane modulus; prefer LongTubeFormula::kLowerOfBoth",
                  spread, res.shell_long_drive_shaft_Nm, res.shell_long_classical_Nm);
    res.message += buf;
  }
  return res;
}

}  // namespace design::section
