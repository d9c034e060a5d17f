#pragma once
// Torsional buckling of shaft tubes: shell (local) buckling of the thin wall and Greenhill
// (global, beam) buckling under torque. Thin tubes fail by shell buckling long before Greenhill
// buckling (DESIGN.md); a design must be checked against both.
//
// Notation: R mean radius, t wall thickness, L length between supports, Z = L²√(1−ν²)/(R t) the
// Batdorf parameter. Critical torque from a critical shear stress: T = 2π R² t τ_cr (thin wall).
//
// Isotropic shell formulas, with their provenance:
//  (1) long tube, "drive-shaft design" form: τ = 0.272 E (t/R)^{3/2}, no Poisson term. This is
//      the isotropic limit of the composite drive-shaft design formula
//      T = 2πR²t · 0.272 (Ex Eθ³)^{1/4} (t/R)^{3/2} (used throughout the composite drive-shaft
//      literature after Bauchau, Krafchack & Hayes 1988; the primary derivation of 0.272 has
//      not been checked here). With the mean radius it gives 3369 N·m for the AH-64 tube,
//      0.3 % above the thesis's 3359 N·m (Table 4.1); it is the closest of the formulas below
//      and is taken to be the thesis's.
//  (2) long tube, classical: τ = E / (3√2 (1−ν²)^{3/4}) (t/R)^{3/2} (Timoshenko & Gere,
//      Theory of Elastic Stability, 2nd ed. 1961, §11.12; n = 2 circumferential waves, valid
//      for very long tubes). AH-64 with ν = E/(2G) − 1 = 0.389: 3302 N·m (−1.7 %).
//  (3) moderate length (Donnell/Batdorf, length dependent): τ = k_s π² E t² / (12(1−ν²) L²)
//      with k_s = c Z^{3/4} for large Z (Batdorf, NACA TR 874, 1947): c = 0.85 simply supported,
//      c = 0.93 clamped edges. Equivalently τ = (c π²/12) E (1−ν²)^{−5/8} (t/R)^{5/4} (R/L)^{1/2}
//      (c π²/12 = 0.699 for simple supports, close to Donnell's 1933 coefficient 0.747).
//  Regime: (3) decreases as L^{−1/2} while the long-tube value is the asymptote that the
//  critical stress approaches from above as L grows (the Donnell approximation behind (3) fails
//  for n = 2), so the governing shell value is max(long, moderate). The tube is "long" when
//  Z > Z_long = [c π²/(12 C √(1−ν²))]⁴ (R/t)², the Z where (3) meets the selected long-tube
//  coefficient C = τ/(E (t/R)^{3/2}). The AH-64 tube (Z = 1.10e5 vs Z_long = 7.1e4 for the 0.272
//  coefficient, simple supports) is long.
//
// Orthotropic long-tube formulas (composite walls):
//  (1o) T = 2πR²t · 0.272 (Ex Eθ³)^{1/4} (t/R)^{3/2}, Ex = 1/(t (A⁻¹)11), Eθ = 1/(t (A⁻¹)22):
//       reduces to (1) exactly for an isotropic wall.
//  (2o) Nxy,cr = τ t = (12^{3/4}/(3√2)) (D*22)^{3/4} (Ex t)^{1/4} / R^{3/2}, the classical n = 2
//       long-tube result written with the hoop bending stiffness D*22 (D* = D − B A⁻¹ B) and
//       the axial membrane stiffness Ex t = 1/(A⁻¹)11: for an isotropic wall D22 = E t³/(12(1−ν²))
//       and Ex t = E t, and it reduces to (2) exactly. D* (bending with the membrane resultants
//       free) is used because the n = 2 ring mode carries hoop membrane forces only of order
//       M/R: the wall bends about its own neutral surface, not about the geometric mid-surface.
//  CAUTION for unsymmetric walls: (1o) sees the hoop stiffness only through the MEMBRANE
//  modulus Eθ. When extension–bending coupling moves the neutral surface (the Table 5.1 FMC
//  layup has its hoop plies in the outer half: D*22 = 42 N·m against Eθ t³/12 = 142 N·m),
//  (1o) overestimates the buckling torque — 8337 N·m against 2903 N·m from (2o) for the FMC
//  tube. Use kLowerOfBoth (or kClassical) for laminated designs; the result message warns
//  when the two long-tube values differ by more than 20 %.
//
// Greenhill (beam) buckling of a shaft under a pure end torque, pinned (simply supported) ends
// with the torque vector keeping its direction (axial torque): T_G = 2π E I / L
// (Greenhill 1883; Ziegler, Principles of Structural Stability, 1968).

#include <string>

#include "design/material/lamination.h"
#include "design/section/tube.h"

namespace design::section {

/// Edge condition of the tube ends for shell buckling (affects only the moderate-length
/// formula).
enum class ShellEdgeCondition {
  kSimplySupported,  ///< Batdorf k_s = 0.85 Z^{3/4}
  kClamped,          ///< Batdorf k_s = 0.93 Z^{3/4}
};

/// Which long-tube formula defines the governing shell value.
enum class LongTubeFormula {
  kDriveShaftDesign,  ///< (1)/(1o): coefficient 0.272; reproduces the thesis's 3359 N·m (0.3 %)
  kClassical,         ///< (2)/(2o): Timoshenko & Gere E/(3√2(1−ν²)^{3/4})
  kLowerOfBoth,       ///< min of the two: the safe choice for laminated walls
};

/// Elastic description of the tube wall for buckling.
struct TubeWall {
  /// Wall thickness the stiffnesses belong to [m], > 0; must match the section's wall to 1 %
  /// (the FMC shaft: 4 × 0.772 = 3.088 mm plies in a 3.089 mm wall, Tables 5.1 and 5.3).
  double thickness_m{};
  double axial_modulus_Pa{};  ///< Ex [Pa], > 0 (membrane, along the shaft axis)
  double hoop_modulus_Pa{};   ///< Eθ [Pa], > 0 (membrane, hoop direction)
  /// D*22 hoop bending stiffness per unit length [N·m], > 0.
  double hoop_bending_stiffness_Nm{};
  /// Poisson ratio used by the isotropic moderate-length formula [-]; for an orthotropic wall
  /// it is ignored (see `isotropic`).
  double poisson_ratio{};
  bool isotropic{};  ///< true if built by IsotropicWall (enables the moderate-length formula)

  /// Names the bad field in `error` (if non-null).
  bool IsValid(std::string* error) const;
};

/// Isotropic wall: Ex = Eθ = E, D22 = E t³/(12(1−ν²)).
TubeWall IsotropicWall(double youngs_modulus_Pa, double poisson_ratio, double wall_thickness_m);
/// Laminated wall from CLT: Ex = 1/(t (A⁻¹)11), Eθ = 1/(t (A⁻¹)22), D*22 = (D − B A⁻¹ B)22.
TubeWall LaminatedWall(const material::LaminateStiffness& stiffness);

/// Options of TorsionalBuckling.
struct TorsionalBucklingOptions {
  double length_m{};  ///< length between supports L [m], > 0
  ShellEdgeCondition edges{ShellEdgeCondition::kSimplySupported};
  /// The default reproduces the thesis for isotropic tubes; prefer kLowerOfBoth for laminates.
  LongTubeFormula long_tube{LongTubeFormula::kDriveShaftDesign};
  /// Names the bad field in `error` (if non-null).
  bool IsValid(std::string* error) const;
};

/// Which mode governs (the lowest critical torque).
enum class BucklingMode { kShell, kGreenhill };

/// All buckling torques of a tube and the governing one. Torques in N·m, positive.
struct TorsionalBucklingResult {
  double shell_long_drive_shaft_Nm{};  ///< formula (1)/(1o)
  double shell_long_classical_Nm{};    ///< formula (2)/(2o)
  /// Formula (3), isotropic walls only; NaN for a laminated wall (not implemented).
  double shell_moderate_length_Nm{};
  double batdorf_z{};        ///< Z = L²√(1−ν²)/(R t) (ν = 0 for a laminated wall) [-]
  double batdorf_z_long{};   ///< Z above which the tube is long (NaN if laminated) [-]
  bool long_tube{};          ///< the selected long-tube value governs the shell mode
  double shell_Nm{};         ///< governing shell value, max(selected long, moderate)
  double greenhill_Nm{};     ///< 2π Ex I / L, pinned ends
  double critical_Nm{};      ///< min(shell_Nm, greenhill_Nm)
  BucklingMode governing{};  ///< mode of critical_Nm
  std::string message{};     ///< one-line human-readable summary
};

/// Torsional buckling torques of `section` with wall `wall`. Throws design::InputError on
/// invalid input or when wall.thickness_m differs from the section's wall by more than 1 %.
/// A solid section, or a wall that is not thin (t/R > 0.2, where shell theory fails), gets
/// Greenhill only: the shell fields are NaN, shell_Nm = +∞, and the message says so.
TorsionalBucklingResult TorsionalBuckling(const TubeSection& section, const TubeWall& wall,
                                          const TorsionalBucklingOptions& options);

/// Greenhill torque 2π E I / L for pinned ends [N·m].
double GreenhillTorque(double bending_stiffness_EI_Nm2, double length_m);

}  // namespace design::section
