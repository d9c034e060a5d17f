#pragma once
// What a steady periodic control current asks of the AMB coils and their amplifiers: the coil
// voltage, the current's slew rate and the amplifier's instantaneous power over one period
// (the limits the thesis names in Ch. 8 for the MHAVC at 4Ω = 321 Hz; their values are stated
// assumptions, control::AmbCoilOptions).
//
// The control current of an axis in the real stacking of Eq. 4.18 (robust/harmonic_response.h),
// harmonics k = 0..n_h of Ω, is i(t) = i_0 + Σ (i_sk sin kΩt + i_ck cos kΩt), and its rate
// di/dt = Σ kΩ (i_sk cos kΩt − i_ck sin kΩt). The two coils of the axis carry i_bias ± i; each
// is a resistance R in series with an inductance L at the nominal gap (CoilInductance), so its
// amplifier applies v± = R (i_bias ± i) ± L di/dt. Then, per axis, over one period:
//
//   slew rate      max |di/dt|                                  (both coils alike)
//   coil voltage   max(|v+|, |v−|) = R i_bias + max |R i + L di/dt|
//                  (max(|a + b|, |a − b|) = |a| + |b| for the constant a = R i_bias ≥ 0)
//   coil power     max over both coils of |v± (i_bias ± i)|      (instantaneous, bias included)
//
// Each maximum is sampled at 64 n_h phases per period and refined by golden section around the
// largest sample (PeriodPeak, as Levels does for the peak current): the true maximum to the
// refinement's tolerance unless two separate peaks lie within a sample of equal height. Left
// out: the motional voltage of the rotor moving in the gap (k_i/2 · dx/dt per coil under the
// linearised law) and the flux's dependence on the gap (L at h_gap).

#include <Eigen/Core>
#include <vector>

#include "design/control/amb.h"

namespace design::robust {

/// Per control axis and over all axes.
struct CoilDriveLevels {
  Eigen::VectorXd peak_slew_rate_A_s;  ///< per axis: max |di/dt| [A/s]
  Eigen::VectorXd peak_voltage_V;      ///< per axis: the larger coil's max |v| [V]
  Eigen::VectorXd peak_power_W;        ///< per axis: the larger coil's max |v i| [W]
  /// Per axis: the largest of the three over its limit (supply voltage, slew-rate limit,
  /// control-power limit of the axis's AmbCoilOptions) [-]; ≤ 1 within every limit.
  Eigen::VectorXd limit_ratio;
  double overall_peak_slew_rate_A_s{0.0};  ///< max over axes
  double overall_peak_voltage_V{0.0};      ///< max over axes
  double overall_peak_power_W{0.0};        ///< max over axes
  double overall_limit_ratio{0.0};         ///< max over axes
};

/// The coil drive of the stacked control current `current` ((2 n_h + 1) n_a entries, Eq. 4.18
/// order) at shaft speed `speed_rad_s` (> 0), axis a driven by the coils of `axis_ambs[a]`
/// (n_a entries: the AMB of each axis). Throws InputError for mismatched sizes, a speed ≤ 0 or
/// invalid AMB data.
CoilDriveLevels CoilDrive(const Eigen::VectorXd& current, int num_axes, int num_harmonics,
                          double speed_rad_s, const std::vector<control::AmbOptions>& axis_ambs);

}  // namespace design::robust
