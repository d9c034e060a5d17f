#pragma once
// Radial active magnetic bearing (AMB): the force–current–displacement law of a differential
// pair of electromagnets per control axis and its linearisation (thesis Ch. 2.9, Eq. 2.68–2.72,
// Eq. 7.1), and the rotation between the control axes and the model's y–z axes.
//
// Sign convention (per control axis b): displacement x_b of the rotor along +b relative to the
// stator, control current i_b, net force F_b on the rotor along +b. Coil pair "+" sits on the +b
// side with current i_bias + i_b and gap h_gap − x_b, pair "−" on the −b side with i_bias − i_b and
// gap h_gap + x_b. Linearised, F_b = k_x x_b + k_i i_b with k_x > 0: the AMB acts as a *negative*
// stiffness −k_x that the feedback must overcome.

#include <Eigen/Core>
#include <string>

#include "design/core/units.h"

namespace design::control {

/// The coils of one control axis and the amplifier that drives them (one amplifier per coil:
/// coil "+" carries i_bias + i_b, coil "−" i_bias − i_b). Table 4.2 gives none of these; the
/// thesis names voltage, slew rate and control power at 4Ω (321 Hz) as the amplifier's limits
/// in Ch. 8 without numbers. The defaults are stated assumptions, representative of the
/// thesis's AMB (bias 2.5 A, G_b = 9.1e-6 N·m²/A², gap 500 µm), not the thesis's data.
struct AmbCoilOptions {
  /// Inductance of one coil at the nominal gap [H], ≥ 0; 0: the inductance the force law of
  /// Eq. 2.69 implies, CoilInductance = 2 G_b / h_gap (36.4 mH with Table 4.2's data; see
  /// CoilInductance for the derivation).
  double inductance_H{0.0};
  /// Resistance of one coil [Ω], ≥ 0 (assumed: 1 Ω).
  double resistance_ohm{1.0};
  /// Largest coil voltage the amplifier can apply, its supply voltage [V], > 0 (assumed: 150 V).
  double supply_voltage_V{150.0};
  /// Largest rate of change of a coil current [A/s], > 0 (assumed: 4 A/ms, about the supply
  /// voltage over the derived inductance, 150 V / 36.4 mH = 4.1 A/ms).
  double slew_rate_limit_A_s{4.0e3};
  /// Largest instantaneous power the amplifier delivers to one coil, |v i| [W], > 0 (assumed:
  /// 500 W, below the 150 V × 5.3 A = 795 W of supply voltage times saturation current).
  double control_power_limit_W{500.0};
  /// Checks finiteness and signs; names the bad field.
  bool IsValid(std::string* error) const;
};

/// Data of one radial AMB. The defaults are the AH-64 Configuration I bearing of thesis Table 4.2
/// (PARAMETERS.md); the AMB rotor inertias are not given there and default to zero.
struct AmbOptions {
  /// Nominal rotor–stator air gap h_gap [m], > 0 (Table 4.2: 500 µm).
  double gap_m{500e-6};
  /// Radial clearance of the backup (touch-down) bearing [m], in (0, gap_m] (Table 4.2: 200 µm).
  double backup_gap_m{200e-6};
  /// Bias current i_bias of every coil pair [A], > 0 (Table 4.2: 2.5 A).
  double bias_current_A{2.5};
  /// Amplifier saturation current of one coil [A], > bias_current_A (Table 4.2: 5.3 A). The coil
  /// current is i_bias ± i_b, so |i_b| ≤ saturation − bias keeps both coils unsaturated.
  double saturation_current_A{5.3};
  /// Force constant G_b of Eq. 2.70 (from µ0, the pole-face area, the winding count and the
  /// π/8 pole inclination of an 8-pole stator) [N·m²/A²], > 0 (Table 4.2: 9.1e-6).
  double force_constant_N_m2_A2{9.1e-6};
  /// Peak force capacity [N], > 0, an input of its own (Table 4.2: 445 N). It is deliberately not
  /// derived: Eq. 7.1, 4 G_b i_bias² / h_gap², gives about 910 N with the Table 4.2 values (see
  /// MaxForceAtBias); the sizing code behind Table 4.2 evidently used a magnetic-saturation limit.
  double peak_force_N{445.0};
  /// RMS (thermal) force capacity [N], > 0 (Table 4.2: 311 N).
  double rms_force_N{311.0};
  /// Angle θ_b from the model +y axis to the first control axis b2, positive towards +z [rad]
  /// (Table 4.2: 45°). b2 = (cos θ_b, sin θ_b), b3 = (−sin θ_b, cos θ_b) in (y, z).
  double control_axis_angle_rad{45.0 * units::kDegToRad};
  /// Axial offset of the displacement-sensor plane from the actuator (coil) plane [m], signed
  /// along +x (Table 4.2: 25.4 mm). Used by whoever builds the sensor rows of AmbAxes; the
  /// closed-loop assembly itself takes the sensor rows as given.
  double sensor_offset_m{25.4e-3};
  /// Mass of the AMB rotor (laminations, sleeve) carried by the shaft [kg], ≥ 0 (Table 4.2:
  /// 0.645 kg). Part of the structural model (the model builder adds it), kept here as data.
  double rotor_mass_kg{0.645};
  /// Axial length of the AMB rotor [m], ≥ 0 (Table 4.2: 37.5 mm).
  double rotor_length_m{37.5e-3};
  /// Transverse (diametral) mass moment of inertia of the AMB rotor [kg·m²], ≥ 0 (not in
  /// Table 4.2; 0 by default).
  double rotor_transverse_inertia_kg_m2{0.0};
  /// Polar mass moment of inertia of the AMB rotor [kg·m²], ≥ 0 (not in Table 4.2; 0 by default).
  double rotor_polar_inertia_kg_m2{0.0};
  /// The coils and amplifier of each control axis (stated assumptions, see AmbCoilOptions).
  AmbCoilOptions coil{};

  /// Checks finiteness, signs and the orderings backup gap ≤ gap and bias < saturation; writes a
  /// message naming the bad field to `error` (if non-null).
  bool IsValid(std::string* error) const;
};

/// Net force of one control axis [N] from the nonlinear law of Eq. 2.69:
///   F_b = G_b [ (i_bias + i)² / (h_gap − x)² − (i_bias − i)² / (h_gap + x)² ],
/// x [m] the rotor displacement along the axis (|x| < h_gap), i [A] the control current. Coil
/// currents are not clipped at saturation (a linear-analysis toolkit; see saturation_current_A).
double AmbForce(const AmbOptions& amb, double displacement_m, double control_current_A);

/// Linearisation of Eq. 2.69, F_b ≈ F_0 + k_x (x − x_0) + k_i (i − i_0).
struct AmbLinearization {
  double force_N{};                 ///< F_0 = F_b(x_0, i_0) [N]
  double position_stiffness_N_m{};  ///< k_x = ∂F_b/∂x [N/m]; > 0 means negative bearing stiffness
  double current_gain_N_A{};        ///< k_i = ∂F_b/∂i [N/A]
};

/// Linearisation about the centred, bias-only state (x_0 = 0, i_0 = 0), Eq. 2.72:
///   k_x = 4 G_b i_bias² / h_gap³,  k_i = 4 G_b i_bias / h_gap².
/// Table 4.2 values give k_x = 1.82e6 N/m, k_i = 364 N/A.
AmbLinearization LinearizeAmb(const AmbOptions& amb);

/// Linearisation of Eq. 2.69 about an off-centre operating point (x_0, i_0), e.g. a bearing that
/// carries a static load with a steady control current. Reduces to Eq. 2.72 at (0, 0).
AmbLinearization LinearizeAmbAt(const AmbOptions& amb, double displacement_m,
                                double control_current_A);

/// The force the thesis calls F_max, Eq. 7.1: 4 G_b i_bias² / h_gap² [N] — the centred force at
/// i = i_bias, where one coil carries 2 i_bias and the other none. This is *not* peak_force_N.
double MaxForceAtBias(const AmbOptions& amb);

/// Largest control current with both coils of a pair below saturation [A]:
/// min(i_bias, i_sat − i_bias) (the "−" coil cannot go below zero current).
double MaxControlCurrent(const AmbOptions& amb);

/// Inductance of one coil at the nominal gap [H]: amb.coil.inductance_H when given (> 0), else
/// the one the force law implies. One electromagnet's force G_b i² / h² (Eq. 2.69, h its gap)
/// is the derivative of its magnetic co-energy ½ L(h) i² against the rotor's approach,
/// F = −½ i² dL/dh, which holds for every h only with L(h) = 2 G_b / h (plus a leakage
/// inductance that carries no force and is neglected here). For a C-core with pole area A_g
/// and N turns the same follows from the magnetic circuit: G_b = µ0 N² A_g / 4 and
/// L = µ0 N² A_g / (2 h), so L = 2 G_b / h without N or A_g. (Poles inclined at α = π/8 to the
/// control axis, as Eq. 2.70's cos factor has them, with h the gap normal to the pole faces,
/// give G_b = µ0 N² A_g cos α / 4 and L = 2 G_b / (h cos α), 8 % more; the value here is the
/// one consistent with Eq. 2.69 as written, which takes the gap as h − x along the axis.)
/// Table 4.2's G_b = 9.1e-6 N·m²/A² and h_gap = 500 µm give 36.4 mH — a derived value, not
/// one the thesis states.
double CoilInductance(const AmbOptions& amb);

/// The 2×2 matrix R(θ_b) whose rows are the control axes (b2, b3) in model (y, z) coordinates:
/// control-axis displacements x_b = R (v, w)ᵀ, model forces (F_y, F_z)ᵀ = Rᵀ F_b.
Eigen::Matrix2d ControlAxisRotation(double control_axis_angle_rad);

}  // namespace design::control
