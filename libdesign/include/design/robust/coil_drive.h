#pragma once
// What a steady periodic control current asks of the AMB coils and their amplifiers: the coil
// voltage, the current's slew rate and the amplifier's instantaneous power over one period
// (the limits the thesis names in Ch. 8 for the MHAVC at 4Ω = 321 Hz; their values are stated
// assumptions, control::AmbCoilOptions).
//
// The control current of an axis in the real stacking of Eq. 4.18 (robust/harmonic_response.h),
// harmonics k = 0..n_h of Ω, is i(t) = i_0 + Σ (i_sk sin kΩt + i_ck cos kΩt), and its rate
// di/dt = Σ kΩ (i_sk cos kΩt − i_ck sin kΩt); likewise the rotor's displacement x(t) along the
// axis at the coil (actuator) plane, HarmonicResponse::X_d / AvcSteadyState::X_c — not the
// sensor plane, which sits sensor_offset_m away (the loop is non-collocated).
//
// Motional voltage. Coil "+" (control/amb.h's convention) carries i_bias + i across the gap
// h − x, coil "−" carries i_bias − i across h + x. With the inductance the force law implies,
// L(h) = 2 G_b / h (CoilInductance), their flux linkages are λ± = 2 G_b (i_bias ± i) / (h ∓ x);
// linearised about the centred bias state, λ± = ±(L i + c x) + L i_bias with
//   c = 2 G_b i_bias / h² = k_i / 2           (k_i = 4 G_b i_bias / h², Eq. 2.72),
// so each coil's emf is dλ±/dt = ±(L di/dt + c dx/dt). Energy consistency fixes the same c
// independently of L (a leakage inductance adds to L, not to c): the electrical power the
// motional emfs absorb, (i_bias + i) c ẋ − (i_bias − i) c ẋ = 2 c i ẋ, is the mechanical power
// k_i i ẋ that the current's part of the force f = k_i i + k_x x does on the rotor.
//
// Each coil is a resistance R in series with that emf, so its amplifier applies
//   v± = R (i_bias ± i) ± (L di/dt + c dx/dt),
// and per axis, over one period:
//
//   slew rate      max |di/dt|                                  (both coils alike)
//   coil voltage   max(|v+|, |v−|) = R i_bias + max |R i + L di/dt + c dx/dt|
//                  (max(|a + b|, |a − b|) = |a| + |b| for the constant a = R i_bias ≥ 0)
//   coil power     max over both coils of |v± (i_bias ± i)|      (instantaneous, bias included)
//
// Each maximum is sampled at 64 n_h phases per period and refined by golden section around the
// largest sample (PeriodPeak, as Levels does for the peak current): the true maximum to the
// refinement's tolerance unless two separate peaks lie within a sample of equal height. Left
// out: the flux's dependence on the gap beyond the linearisation (L and c at the centred gap and
// bias, also for an AmbPlacement with an off-centre linearization) and eddy currents.

#include <Eigen/Core>
#include <vector>

#include "design/control/amb.h"

namespace design::robust {

/// Per control axis and over all axes.
struct CoilDriveLevels {
  Eigen::VectorXd peak_slew_rate_A_s;  ///< per axis: max |di/dt| [A/s]
  Eigen::VectorXd peak_voltage_V;      ///< per axis: the larger coil's max |v| [V]
  Eigen::VectorXd peak_power_W;        ///< per axis: the larger coil's max |v i| [W]
  /// Per axis: the motional voltage's max |c dx/dt| [V], part of peak_voltage_V (reported to
  /// show its share; |R i + L di/dt| and it may add or cancel).
  Eigen::VectorXd peak_motional_voltage_V;
  /// Per axis: the largest of the three over its limit (supply voltage, slew-rate limit,
  /// control-power limit of the axis's AmbCoilOptions) [-]; ≤ 1 within every limit.
  Eigen::VectorXd limit_ratio;
  double overall_peak_slew_rate_A_s{0.0};       ///< max over axes
  double overall_peak_voltage_V{0.0};           ///< max over axes
  double overall_peak_power_W{0.0};             ///< max over axes
  double overall_limit_ratio{0.0};              ///< max over axes
  double overall_peak_motional_voltage_V{0.0};  ///< max over axes
};

/// The motional-voltage coefficient c of one coil, 2 G_b i_bias / h_gap² = k_i / 2 of the
/// centred law (Eq. 2.72) [V·s/m]: the coil's emf per unit rotor velocity at its plane.
double CoilMotionalCoefficient(const control::AmbOptions& amb);

/// Both coils of one axis at one instant.
struct CoilInstant {
  double current_plus_A{0.0}, current_minus_A{0.0};  ///< i_bias ± i [A]
  double voltage_plus_V{0.0}, voltage_minus_V{0.0};  ///< v± [V]
  double current_rate_A_s{0.0};                      ///< di/dt [A/s]
};

/// The coils of axis `axis` (driven by `amb`) at shaft phase `phase_rad` = Ωt of the stacked
/// current and coil-plane displacement (as CoilDrive). Throws InputError as CoilDrive, or for
/// an axis out of range.
CoilInstant CoilStateAt(const Eigen::VectorXd& current, const Eigen::VectorXd& coil_displacement,
                        int num_axes, int num_harmonics, double speed_rad_s,
                        const control::AmbOptions& amb, int axis, double phase_rad);

/// The coil drive of the stacked control current `current` and the stacked rotor displacement
/// along the control axes at the coil planes `coil_displacement` [m] (each (2 n_h + 1) n_a
/// entries, Eq. 4.18 order; HarmonicResponse::X_d, AvcSteadyState::X_c) at shaft speed
/// `speed_rad_s` (> 0), axis a driven by the coils of `axis_ambs[a]` (n_a entries: the AMB of
/// each axis). Throws InputError for mismatched sizes, a speed ≤ 0 or invalid AMB data.
CoilDriveLevels CoilDrive(const Eigen::VectorXd& current, const Eigen::VectorXd& coil_displacement,
                          int num_axes, int num_harmonics, double speed_rad_s,
                          const std::vector<control::AmbOptions>& axis_ambs);

}  // namespace design::robust
