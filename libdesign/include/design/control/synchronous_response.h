#pragma once
// Steady-state response of the AMB closed loop to a harmonic generalised force at one frequency
// (the LTI closed loop of closed_loop.h driven by, e.g., an imbalance): the phasors of every AMB
// axis's coil control current and force, the quantities the AMB's saturation-current and
// force-capacity limits are checked against (thesis Ch. 2.9, Table 4.2; the imbalance loading of
// Eq. 4.5 at the running speed).
//
// Phasor convention (design/analysis/unbalance.h): a quantity is Re(X e^{iωt}). For the forced
// loop E ẋ = A x + B_d Re(F e^{iωt}), the steady state is X = (iωE − A)⁻¹ B_d F; it exists and is
// approached only if the loop is asymptotically stable (SpectralAbscissa < 0), which is
// reported, not assumed.

#include <Eigen/Core>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "design/control/closed_loop.h"

namespace design::control {

/// Steady synchronous response of one closed loop at one frequency, per control axis
/// (axis 2k + a is axis a of AMB k, as in AmbFeedback).
struct AxisPhasors {
  double omega_rad_s{0.0};  ///< excitation frequency ω [rad/s]
  /// Coil control current i_b (the amplifier output, C_i x) [A].
  std::vector<std::complex<double>> current_A{};
  /// Rotor displacement along the control axis at the actuator (coil) plane, x_b [m].
  std::vector<std::complex<double>> actuator_displacement_m{};
  /// Rotor displacement along the control axis at the sensor plane (what the loop measures) [m].
  std::vector<std::complex<double>> sensor_displacement_m{};
  /// Net AMB force on the rotor along the axis, F_b = k_x x_b + k_i i_b (amb.h's linearised
  /// law, x_b at the actuator plane) [N].
  std::vector<std::complex<double>> force_N{};
  /// Generalised coordinates q of the plant (n).
  Eigen::VectorXcd q{};
};

/// The steady-state phasors at frequency `omega_rad_s` (≥ 0) of `plant` under `feedback` driven
/// by the generalised force Re(`force` e^{iωt}) (n complex entries: the force phasor in the
/// plant's coordinates, e.g. Φᵀ of analysis::SynchronousForce for a modal plant). Solves
/// (iωE − A) X = B_d F with one complex LU of the assembled closed loop (AssembleClosedLoop).
/// Does not check stability. Throws InputError on inconsistent sizes or a singular pencil (a
/// closed-loop eigenvalue exactly at iω).
AxisPhasors SynchronousAxisResponse(const SecondOrderPlant& plant, const AmbFeedback& feedback,
                                    const Eigen::VectorXcd& force, double omega_rad_s);

/// The same for a loop already assembled by AssembleClosedLoop(plant, feedback) with its
/// placements `ambs` (the assembly is the costly part when many forces share one speed).
AxisPhasors SynchronousAxisResponse(const ClosedLoop& loop, const std::vector<AmbPlacement>& ambs,
                                    const Eigen::VectorXcd& force, double omega_rad_s);

/// Options of SynchronousSweep.
struct SynchronousSweepOptions {
  /// Base speed grid (e.g. an operating box's speeds) [rad/s], ≥ 1 entry, ascending, ≥ 0.
  std::vector<double> speeds_rad_s{};
  /// Extra speeds spaced uniformly over [first, last] of the base grid (0: none) [-], ≥ 0.
  int uniform_points{40};
  /// Insert, between consecutive base speeds, the damped frequencies |Im λ| of the closed-loop
  /// modes found at those speeds (modes with damping ratio below max_critical_damping_ratio):
  /// the critical speeds where the response peaks, which a coarse grid can step over.
  bool insert_critical_speeds{true};
  /// Modes above this damping ratio are not inserted (API 684: AF < 2.5, ζ > 0.2, is
  /// "critically damped" and peaks little) [-], in [0, 1].
  double max_critical_damping_ratio{0.2};
  /// Refine every interior local maximum of each AMB's current and force amplitude on the grid
  /// by golden-section search between its two neighbours.
  bool refine_peaks{true};
  /// Stop the golden-section search when the bracket is below this fraction of its speed [-],
  /// > 0.
  double peak_speed_tolerance{1e-4};

  /// Checks the grid and the numbers; names the bad field.
  bool IsValid(std::string* error) const;
};

/// Peak amplitudes of one AMB over a sweep, and how far they are from its limits.
struct AmbPeak {
  double peak_current_A{0.0};       ///< max over speeds and the two axes of |i_b| [A]
  double current_speed_rad_s{0.0};  ///< where [rad/s]
  int current_axis{0};              ///< which axis of the AMB (0: b2, 1: b3)
  double current_limit_A{0.0};      ///< MaxControlCurrent(amb) = min(i_bias, i_sat − i_bias)
  double current_ratio{0.0};        ///< peak_current_A / current_limit_A [-]
  double peak_force_N{0.0};         ///< max over speeds and the two axes of |F_b| [N]
  double force_speed_rad_s{0.0};    ///< where [rad/s]
  int force_axis{0};                ///< which axis of the AMB
  double force_limit_N{0.0};        ///< AmbOptions::peak_force_N (Table 4.2: 445 N)
  double force_ratio{0.0};          ///< peak_force_N / force_limit_N [-]
};

/// The synchronous response of every AMB axis over a speed sweep.
struct SynchronousSweepResult {
  /// Every speed evaluated (base, uniform, critical and refinement speeds), ascending [rad/s].
  std::vector<double> speeds_rad_s{};
  Eigen::MatrixXd current_amplitude_A{};  ///< speeds × axes, |i_b| [A]
  Eigen::MatrixXd force_amplitude_N{};    ///< speeds × axes, |F_b| [N]
  std::vector<AmbPeak> ambs{};            ///< one per AMB
  double max_current_ratio{0.0};          ///< max over AMBs of current_ratio [-]
  double max_force_ratio{0.0};            ///< max over AMBs of force_ratio [-]
  int worst_current_amb{0};               ///< AMB of max_current_ratio
  int worst_force_amb{0};                 ///< AMB of max_force_ratio
  /// The loop was asymptotically stable at every base speed (SpectralAbscissa < 0); if not, the
  /// phasors are not steady states and the ratios mean nothing.
  bool stable{true};
  double max_spectral_abscissa_per_s{0.0};  ///< max over the base speeds of max Re λ [1/s]
  std::string message{};                    ///< summary, or why it is not meaningful
};

/// Builds the plant at a speed [rad/s] (gyroscopic and rotating-frame terms included).
using PlantAtSpeed = std::function<SecondOrderPlant(double speed_rad_s)>;
/// The synchronous generalised force phasor at a speed [rad/s] (n entries).
using ForceAtSpeed = std::function<Eigen::VectorXcd(double speed_rad_s)>;

/// The steady synchronous (ω = Ω) response of every AMB axis of `feedback` on `plant(Ω)` to
/// `force(Ω)` over a speed sweep, with the peak current and force per AMB and their ratios to
/// the AMB's limits (amb.h: MaxControlCurrent for the current, peak_force_N for the force —
/// per axis, since each axis has its own coil pair). Stability is checked at the base speeds
/// only. Throws InputError on invalid options or sizes.
SynchronousSweepResult SynchronousSweep(const PlantAtSpeed& plant, const AmbFeedback& feedback,
                                        const ForceAtSpeed& force,
                                        const SynchronousSweepOptions& options);

}  // namespace design::control
