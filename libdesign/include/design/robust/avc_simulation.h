#pragma once
// Time-domain simulation of the hybrid controller as built (thesis Ch. 4.5.2, Figs. 4.15–4.21;
// Ch. 7.3.2, Figs. 7.13–7.16): the periodic AMB–NCV plant under its feedback (analog, or
// sampled with a zero-order hold), the sampled MHAVC — harmonic Fourier-coefficient estimator,
// the update law of Eq. 4.25 every T_update, synthesis of the harmonic input held over each
// sample — with seeded measurement noise, coil-current saturation and backup-bearing contact.
//
// The loop (robust::ForcedLoop: E(t), A(t) of period π/Ω, the constant ports):
//
//   E(θ) ẋ = A(θ) x + f(θ) + B_u (u + δ) + B_d g(x, u),   θ̇ = Ω(t),
//
//  - u: the MHAVC input, u(t) = U_0 + Σ U_sm sin mθ_k + U_cm cos mθ_k at the last sample t_k
//    (zero-order hold);
//  - δ: zero for the analog feedback of Ch. 4 (Fig. 4.2: only the MHAVC is sampled); for the
//    sampled feedback of the rig (Ch. 7, 10 kHz) δ = c(t_k) − c(t), the controller command c =
//    C_c x held from the last sample, which enters where u does (before the amplifier). This is
//    the emulation of the continuous controller (its states run continuously, its output is
//    sampled and held), not a redesigned discrete controller;
//  - g: generalised forces of what the linear loop does not hold: the saturation correction
//    Q_AMB (sat(i) − i), i = C_i x + D_iu (u + δ) clipped per axis at the AMB's
//    control::MaxControlCurrent, and the backup-bearing contact forces T_kᵀ F_k at each AMB's
//    actuator plane: a stiff one-sided radial spring (and damper) beyond the backup gap, with
//    Coulomb friction μ F_n opposing the sliding velocity of the journal surface (spin Ω R plus
//    the whirl velocity; regularised by tanh(v / v_ε)); the backup bearing does not spin up.
//  - f: the disturbance (imbalance at Ω, NCV forcing at 2kΩ) as Fourier coefficients in θ.
//
// Integrator: exponential Runge–Kutta of order 4 (Cox & Matthews, J. Comput. Phys. 176 (2002)
// 430–455, ETDRK4; Hochbruck & Ostermann, Acta Numerica 19 (2010), Sec. 2.3) on ẋ = L x + N(t, x)
// with the constant part L = E_0⁻¹ A_0 (the averaged loop, which holds the stiff AMB poles near
// 10⁴ s⁻¹) taken exactly through φ_0..φ_3(hL) computed once, and N = E(θ)⁻¹(…) − L x (the
// periodic NCV part, the forcing, the held inputs and the nonlinear forces) explicit. The step h
// is T_s divided into the fewest equal parts that keep h × (rate of N) ≤ step_factor, where the
// rate is the balanced norm of the periodic part (floquet::PreparedSystem::
// periodic_part_norm_bound) and the highest frequency at which N varies (the loop's harmonics
// 2kΩ, the forcing's kΩ), plus — when saturation or the sampled feedback can remove the
// current feedback — the spectral radius of that feedback's velocity block, plus — with contact
// — the contact frequency √(k_c λ_max(T M_0⁻¹ Tᵀ)). The tests check the scheme against a
// small-step classical Runge–Kutta integration of the same equations and against Octave's
// ode45 (skipped when Octave is absent).
//
// Speed: constant (the loop's own), or a run-up/run-down schedule Ω(t) (piecewise linear) for
// a loop without periodic terms whose state matrix is affine in Ω (A(Ω) = A(Ω_ref) + (Ω −
// Ω_ref) A_Ω: gyroscopic and rotating-frame damping terms), with the imbalance force ∝ Ω².
//
// The run is a value (AvcSimulationState) advanced by AdvanceAvcSimulation: it can stop at any
// sample (cancellation), be written (SerializeAvcSimulationState) and resumed bit for bit.

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "design/control/closed_loop.h"
#include "design/robust/harmonic_estimation.h"
#include "design/robust/harmonic_response.h"

namespace design::robust {

/// Backup-bearing contact model (per AMB; the radial clearance is the AMB's backup_gap_m).
struct BackupBearingContact {
  bool enabled{true};                ///< model contact at all
  double stiffness_N_m{5e7};         ///< radial contact stiffness k_c [N/m], > 0
  double damping_N_s_m{0.0};         ///< radial damping while penetrating [N·s/m], ≥ 0
  double friction_coefficient{0.1};  ///< Coulomb μ [-], ≥ 0
  double journal_radius_m{0.05715};  ///< radius of the journal surface R [m], > 0
  double slip_velocity_m_s{1e-3};    ///< friction regularisation v_ε [m/s], > 0
  bool IsValid(std::string* error) const;
};

/// One point of a speed schedule.
struct SpeedPoint {
  double time_s{0.0};
  double speed_rad_s{0.0};  ///< > 0
};

/// What is simulated and how.
struct AvcSimulationOptions {
  double duration_s{30.0};        ///< simulated time [s], > 0
  double sample_rate_Hz{1000.0};  ///< f_s of the MHAVC (and of a sampled feedback) [Hz], > 0
  bool sampled_feedback{false};   ///< the feedback's output is sampled and held too (Ch. 7)
  /// Integration steps per sample; 0: chosen from the rate of the explicit part (see above).
  int steps_per_sample{0};
  double step_factor{0.5};  ///< h × rate bound for the automatic choice [-], in (0, 2]
  // MHAVC.
  bool avc{true};               ///< run the MHAVC at all (false: feedback alone)
  double avc_start_s{5.0};      ///< first update (on the PID-only window before it) [s], ≥ 0
  double update_period_s{1.0};  ///< T_update [s], > 0
  /// T_conv = N_p shaft revolutions at the start speed, ≤ T_update; 0: the most whole
  /// revolutions that fit in half the update period (the rest is the decay time of Fig. 7.16).
  int estimator_revolutions{0};
  AvcWeights weights{};  ///< W = w_perf I, R = w_eff I [-, m²/A²]
  /// Identification experiments (Eq. 7.16): when not empty, update i applies
  /// prescribed_inputs[i] (stacked as U) instead of the update law, and holds the last one
  /// after the list; the update records keep each U_i with its estimated Ŷ_i.
  std::vector<Eigen::VectorXd> prescribed_inputs{};
  // Disturbances and limits.
  double noise_std_m{0.0};         ///< σ_e of the sampled measurement noise [m], ≥ 0
  std::uint64_t seed{1};           ///< of the noise generator (mt19937_64)
  bool saturation{true};           ///< clip coil control currents at MaxControlCurrent
  BackupBearingContact contact{};  ///< backup bearings
  /// Speed schedule (run-up/run-down), piecewise linear, constant beyond its ends; empty: the
  /// loop's own constant speed.
  std::vector<SpeedPoint> speed_schedule{};
  /// Every how many samples a time-history row is kept (≥ 1).
  int record_every_samples{1};
  bool IsValid(std::string* error) const;
};

/// The loop a simulation runs (immutable): the forced periodic loop and the AMBs.
struct SimulatedLoop {
  floquet::PeriodicSystem system;  ///< E(θ), A(θ), period π/Ω_ref (harmonics in 2θ)
  control::ClosedLoop ports;       ///< B_u, B_d, C_y, C_c, C_i, D_iu, Q_amb
  Eigen::MatrixXcd forcing;        ///< F_0..F_K in harmonics of θ (as ForcedLoop::forcing)
  std::vector<control::AmbPlacement> ambs;  ///< actuator rows, gaps, saturation currents
  double reference_speed_rad_s{0.0};        ///< Ω_ref of `system` and `forcing`, > 0
  /// dA/dΩ for a speed schedule (empty: none; then only a constant speed is allowed).
  Eigen::MatrixXd state_matrix_per_speed{};
  /// Which forcing columns scale with (Ω/Ω_ref)² under a schedule: the imbalance (column 1).
  bool imbalance_scales_with_speed{true};
};

/// The loop of ForcedLoop `loop` under `feedback` at speed Ω_ref.
SimulatedLoop MakeSimulatedLoop(const ForcedLoop& loop, const control::AmbFeedback& feedback,
                                double reference_speed_rad_s);

/// A run-up loop: the nominal (aligned, untorqued, LTI) plant of `driveline` under `feedback`
/// at Ω_ref with dA/dΩ from NominalPlant at Ω_ref ± 1 rad/s (checked affine: throws InputError
/// if the second difference is not negligible) and the imbalance force phasor at Ω_ref.
SimulatedLoop MakeRunUpLoop(const NcvAmbDriveline& driveline, const control::AmbFeedback& feedback,
                            const Eigen::VectorXcd& imbalance_force_at_reference,
                            double reference_speed_rad_s);

/// The state at t = 0 on the periodic orbit of `loop` under its disturbance alone (u = 0, no
/// saturation or contact): x(0) = Σ X_n of the harmonic balance with state truncation N
/// (harmonic::HarmonicBalance; a constant-speed loop only). Starting there skips the start-up
/// transient, whose lightly damped torsion and 2Ω-modulated parts last tens of seconds, as if
/// the feedback had run long before t = 0. Throws InputError if the balance is singular.
Eigen::VectorXd PeriodicOrbitStart(const SimulatedLoop& loop, int balance_harmonics = 24);

/// ρ(Φ) of the feedback sampled and held at T_s on the averaged loop (E_0, A_0; the periodic
/// terms left out): Φ = e^{FT_s} + Γ C_c, F = E_0⁻¹(A_0 − B_u C_c), Γ = ∫₀^{T_s} e^{Fs} ds
/// E_0⁻¹B_u, the exact zero-order-hold discretisation of the command c = C_c x held over each
/// sample. ≥ 1: the feedback, designed analog, does not survive sampling at this rate (a necessary
/// check; the periodic terms can make it worse).
double SampledFeedbackSpectralRadius(const SimulatedLoop& loop, double sample_period_s);

/// The zero-order hold of the synthesised MHAVC input as a map on stacked harmonics (Eq. 4.18
/// order, n_a axes, harmonics 0..n_h): a sampled sinusoid of frequency kΩ held over T_s has,
/// at kΩ, the phasor of the sinusoid times z_k = sinc(φ_k) e^{−iφ_k}, φ_k = kΩT_s/2 (the hold's
/// half-sample delay and its droop; its images at m f_s ± kΩ are other frequencies). In the
/// sine/cosine stacking harmonic k's block acting on (u_sk; u_ck) is [a −b; b a] with
/// a = sinc φ_k cos φ_k, b = −sinc φ_k sin φ_k, and the mean passes unchanged. The
/// quasi-steady analysis of a sampled MHAVC takes T_yu Z and T_iu Z where it took T_yu, T_iu:
/// at 1 kHz and 4815 RPM the hold turns the 2Ω input by 29°, which moves the converged input
/// and the convergence rate (the converged vibration with w_eff = 0 is still cancelled).
Eigen::MatrixXd ZeroOrderHoldMap(int num_axes, int num_harmonics, double speed_rad_s,
                                 double sample_period_s);

/// `response` with T_yu, T_iu, T_fu replaced by T_yu Z, T_iu Z, T_fu Z (ZeroOrderHoldMap at its
/// speed and T_s): the loop as the sampled MHAVC sees it.
HarmonicResponse WithZeroOrderHold(const HarmonicResponse& response, double sample_period_s);

/// One MHAVC update.
struct AvcUpdateRecord {
  double time_s{0.0};        ///< when U_{i+1} was applied
  Eigen::VectorXd input;     ///< U_i, in effect during the window [A]
  Eigen::VectorXd measured;  ///< Ŷ_i estimated over the window [m]
  Eigen::VectorXd next;      ///< U_{i+1} [A]
};

/// One shaft revolution.
struct RevolutionSummary {
  double end_time_s{0.0};
  double speed_rad_s{0.0};              ///< at the end
  Eigen::VectorXd rms_displacement_m;   ///< per axis (sensor)
  Eigen::VectorXd peak_displacement_m;  ///< per axis, max |y| over the samples
  Eigen::VectorXd rms_current_A;        ///< per axis, the coil control current applied
  Eigen::VectorXd peak_current_A;       ///< per axis
  Eigen::VectorXd peak_radius_m;        ///< per AMB, max radial displacement (actuator plane)
  int saturated_samples{0};             ///< samples with an axis at its current limit
  int contact_samples{0};               ///< samples with a journal beyond its backup gap
};

/// Kept time histories, one row per record_every_samples samples.
struct AvcTimeHistory {
  std::vector<double> time_s;
  std::vector<double> speed_rad_s;
  std::vector<Eigen::VectorXd> displacement_m;  ///< y per axis (true, without noise)
  std::vector<Eigen::VectorXd> current_A;       ///< coil control current per axis (applied)
  std::vector<Eigen::VectorXd> avc_input_A;     ///< u per axis
  std::vector<Eigen::VectorXd> orbit_m;         ///< (v, w) per AMB at the actuator plane
};

/// The whole state of a run (a value; resumable).
struct AvcSimulationState {
  long sample{0};         ///< samples done (t = sample / f_s)
  double angle_rad{0.0};  ///< shaft angle θ at the current sample
  Eigen::VectorXd x;      ///< loop state
  Eigen::VectorXd U;      ///< the MHAVC input harmonics in effect
  int updates_done{0};
  Eigen::MatrixXd estimator_sums;  ///< HarmonicCoefficientEstimator::sums()
  long estimator_samples{0};
  double estimator_angle_rad{0.0};
  std::string noise_state;  ///< the generator and distribution, streamed
  // Revolution accumulators.
  long revolution{0};
  Eigen::MatrixXd revolution_sums;  ///< columns: Σy², max|y|, Σi², max|i| per axis; radius
  long revolution_samples{0};
  int revolution_saturated{0}, revolution_contact{0};
  // Results so far.
  AvcTimeHistory history;
  std::vector<AvcUpdateRecord> updates;
  std::vector<RevolutionSummary> revolutions;
  bool finished{false};
};

/// The prepared simulation (immutable): loop, options, T̂, step, φ-functions.
class AvcSimulation {
 public:
  /// Throws InputError for invalid options, mismatched sizes, a schedule on a loop that has
  /// periodic terms or no dA/dΩ, or an estimate that is not (2 n_h + 1) n_a square.
  AvcSimulation(SimulatedLoop loop, const AvcSimulationOptions& options,
                Eigen::MatrixXd estimate_T_yu, int num_harmonics);
  /// With estimates T̂ scheduled by speed (for a run-up): each update uses the estimate whose
  /// speed is nearest to Ω at the update (`estimate_speeds_rad_s` ascending, one per estimate).
  AvcSimulation(SimulatedLoop loop, const AvcSimulationOptions& options,
                std::vector<double> estimate_speeds_rad_s, std::vector<Eigen::MatrixXd> estimates,
                int num_harmonics);
  ~AvcSimulation();
  AvcSimulation(AvcSimulation&&) noexcept;

  const AvcSimulationOptions& options() const { return options_; }
  const SimulatedLoop& loop() const { return loop_; }
  int num_states() const;
  int num_axes() const;
  int num_harmonics() const { return num_harmonics_; }
  /// The step used and what it was chosen from.
  int steps_per_sample() const { return steps_; }
  double step_s() const;
  double explicit_rate_bound_per_s() const { return rate_; }  ///< of N [1/s]
  /// T_conv [s] and N_p.
  double estimator_window_s() const;
  int estimator_revolutions() const { return revolutions_; }
  /// Ω(t) [rad/s].
  double Speed(double t_s) const;
  /// The start: x = 0 (the loop at its equilibrium; the transient is the disturbance's).
  AvcSimulationState InitialState() const;

  /// ẋ at (t, θ, x) with held MHAVC input u and held command c_held (sampled feedback; ignored
  /// otherwise), including saturation and contact: the equations above (what the reference
  /// integrators of the tests integrate).
  void Derivative(double t_s, double angle_rad, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                  const Eigen::VectorXd& held_command, Eigen::VectorXd* xdot) const;
  /// The backup-bearing forces (F_y, F_z) on the journal of one AMB at actuator-plane
  /// displacement d and velocity ḋ, spin Ω (zero inside the gap).
  Eigen::Vector2d ContactForce(int amb, const Eigen::Vector2d& displacement_m,
                               const Eigen::Vector2d& velocity_m_s, double speed_rad_s) const;

  struct Impl;

 private:
  friend bool AdvanceAvcSimulation(const AvcSimulation&, AvcSimulationState*, long,
                                   const std::function<bool(const AvcSimulationState&)>&);
  SimulatedLoop loop_;
  AvcSimulationOptions options_;
  std::vector<double> estimate_speeds_;
  std::vector<Eigen::MatrixXd> estimates_;
  int num_harmonics_{0};
  int steps_{1};
  double rate_{0.0};
  int revolutions_{0};
  std::unique_ptr<Impl> impl_;
};

/// Advances `state` by up to `max_samples` samples (< 0: to the end), calling `progress` (may
/// be empty) every 1000 samples with the state as it stands (complete: a checkpoint may be
/// written from it); `progress` returns false to stop there. Returns true when the run is
/// finished. Throws InputError if the state is not this simulation's or the loop diverges to
/// non-finite values.
bool AdvanceAvcSimulation(const AvcSimulation& simulation, AvcSimulationState* state,
                          long max_samples = -1,
                          const std::function<bool(const AvcSimulationState&)>& progress = {});

/// A checkpoint of `state` (binary, exact) and its inverse (throws InputError for a file of
/// another format or size).
std::string SerializeAvcSimulationState(const AvcSimulationState& state);
AvcSimulationState DeserializeAvcSimulationState(const std::string& bytes);

}  // namespace design::robust
