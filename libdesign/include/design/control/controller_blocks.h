#pragma once
// The elements of a real AMB control loop, each a SisoBlock with an Options struct:
// the PID law of thesis Eq. 4.7 (pure or rolled-off derivative), the power amplifier's
// first-order current-loop bandwidth (Table 6.2: 550 Hz), a lead–lag compensator and a
// second-order low-pass (Table 7.3: pole 200 Hz / zero 100 Hz; 800 Hz, ζ = 0.707), and a Padé
// approximant of a sampling/computation delay (a digital controller at f_s with ≈ 1.5 samples of
// delay: half a sample from the zero-order hold, one of computation). All frequencies are given
// in Hz because that is how the thesis and datasheets state them.

#include <string>

#include "design/control/siso_block.h"

namespace design::control {

/// Decentralised PID gains of one control axis (thesis Eq. 4.7: u = −k_p y − k_d ẏ − k_I ∫y).
struct PidOptions {
  double kp_A_m{0.0};    ///< proportional gain k_p [A/m], finite (thesis design: 15000)
  double kd_A_s_m{0.0};  ///< derivative gain k_d [A·s/m], finite (thesis design: 175)
  double ki_A_m_s{0.0};  ///< integral gain k_I [A/(m·s)], finite (thesis design: 1000)
  /// Corner of the derivative's roll-off pole f_d [Hz]: the derivative is k_d s / (1 + s/ω_d),
  /// ω_d = 2π f_d. 0 (the default) gives the *pure* derivative k_d s of Eq. 4.7, realised exactly
  /// from the mechanical velocity state, so the thesis's closed loop is reproduced without an extra
  /// fast state; real controllers roll the derivative off, which the amplifier and low-pass blocks
  /// already do for the loop as a whole. Must be ≥ 0.
  double derivative_rolloff_hz{0.0};

  /// Checks finiteness and derivative_rolloff_hz ≥ 0; names the bad field.
  bool IsValid(std::string* error) const;
};

/// The PID law as a block from sensor displacement y [m] to current command [A], *including the
/// negative-feedback sign*: G(s) = −(k_p + k_I / s + k_d s) (or the rolled-off derivative). The
/// integrator state exists only when k_I ≠ 0 (an unused integrator would add a marginal eigenvalue
/// at 0), the roll-off state only when k_d ≠ 0 and derivative_rolloff_hz > 0.
SisoBlock PidBlock(const PidOptions& options);

/// First-order low-pass ω_c / (s + ω_c), unit DC gain: the current-loop bandwidth of a power
/// amplifier (Table 6.2: 550 Hz), or any first-order sensor/anti-alias filter.
struct FirstOrderLowPassOptions {
  double bandwidth_hz{550.0};  ///< corner (−3 dB) frequency f_c [Hz], > 0
  /// Checks bandwidth_hz > 0 and finite; names the bad field.
  bool IsValid(std::string* error) const;
};
/// ω_c / (s + ω_c), ω_c = 2π f_c.
SisoBlock FirstOrderLowPassBlock(const FirstOrderLowPassOptions& options);

/// Lead–lag compensator with unit DC gain, (1 + s/ω_z) / (1 + s/ω_p): a phase lead when the
/// zero is below the pole (Table 7.3: zero 100 Hz, pole 200 Hz, high-frequency gain 2).
struct LeadLagOptions {
  double zero_hz{100.0};  ///< zero frequency f_z [Hz], > 0
  double pole_hz{200.0};  ///< pole frequency f_p [Hz], > 0
  /// Checks both frequencies are positive and finite; names the bad field.
  bool IsValid(std::string* error) const;
};
/// (1 + s/ω_z) / (1 + s/ω_p).
SisoBlock LeadLagBlock(const LeadLagOptions& options);

/// Second-order low-pass ω_n² / (s² + 2 ζ ω_n s + ω_n²) (Table 7.3: 800 Hz, ζ = 0.707).
struct SecondOrderLowPassOptions {
  double natural_frequency_hz{800.0};  ///< f_n [Hz], > 0
  double damping_ratio{0.707};         ///< ζ [-], > 0
  /// Checks both fields positive and finite; names the bad field.
  bool IsValid(std::string* error) const;
};
/// ω_n² / (s² + 2 ζ ω_n s + ω_n²), realised in (position, velocity/ω_n) states for conditioning.
SisoBlock SecondOrderLowPassBlock(const SecondOrderLowPassOptions& options);

/// A pure time delay e^{−sτ} approximated by the diagonal [N/N] Padé approximant, which is
/// all-pass (|G(jω)| = 1 exactly) and matches the delay's phase −ωτ for ωτ well below N.
/// Floquet analysis needs such a continuous equivalent because the sample period of a digital
/// controller is generally incommensurate with the shaft period.
struct PadeDelayOptions {
  double delay_s{1.5e-4};  ///< delay τ [s], ≥ 0 (default 1.5 samples at 10 kHz, Table 7.3 rig)
  int order{2};            ///< Padé order N (numerator = denominator degree), 1 ≤ N ≤ 10
  /// Checks delay_s ≥ 0 and the order range; names the bad field.
  bool IsValid(std::string* error) const;

  /// Delay of a digital controller running at `sample_rate_hz` with `computation_samples` of
  /// computation latency plus the half sample of a zero-order hold, [s].
  static double DigitalControllerDelay(double sample_rate_hz, double computation_samples = 1.0);
};
/// The [N/N] Padé approximant of e^{−sτ}, Σ c_k (−sτ)^k / Σ c_k (sτ)^k with
/// c_k = (2N−k)! N! / ((2N)! k! (N−k)!). A zero delay gives the unit gain.
SisoBlock PadeDelayBlock(const PadeDelayOptions& options);

/// Largest ωτ [-] below which the [N/N] Padé phase stays within `phase_tolerance_rad` of the exact
/// −ωτ (found by bisection on the closed-form phase −2 arg D_N(jωτ)). Divide by τ for rad/s.
double PadeValidityLimit(int order, double phase_tolerance_rad);

}  // namespace design::control
