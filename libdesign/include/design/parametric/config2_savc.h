#pragma once
// Synchronous adaptive vibration control (SAVC) on the Configuration II H∞ loop (thesis Ch.
// 5.3, 5.5–5.6, Eq. 5.13–5.20, 5.24–5.25): the 1× influence of the closed loop with the
// temperature deviation as the upper loop of the LFT (Fig. 5.3), the SAVC update and its
// convergence, the temperature convergence margin δT_conv, δT_max = min(δT_stab, δT_conv), the
// RMS vibration and current with and without the converged SAVC, the worst case over a
// temperature band, and the transmission zeros of the control path that cripple the SAVC.
//
// The loop (rigid couplings: LTI, so one harmonic suffices and the phasors are complex):
//   ẋ_cl = A_cl(δT) x_cl + B_u,cl u_SAVC + B_d,cl d,   y = C_y,cl x_cl,
//   i = u_FB + u_SAVC = C_i,cl x_cl + u_SAVC  (the total control current of each AMB axis),
//   A_cl(δT) = A_cl + δT B_p,cl C_q,cl   (Config2ClosedLoopMatrix; B_p,cl = [B_p; 0]).
// Phasors: y(t) = Re(Y e^{iΩt}); the imbalance d is the modal force phasor F(Ω) (Table 5.3's
// point unbalance at 0.3 L_s), so the state forcing is [0; F] (M = I). At s = iΩ,
//   T_oj(δT) = T_oj + T_op δT (I − δT T_qp)⁻¹ T_qj     (o ∈ {y, i}, j ∈ {u, d}),
// the upper LFT (Redheffer) with every block at δT = 0: one r × r solve per δT.
//
// SAVC (Eq. 5.15–5.20), J = Y*Y + U*RU, R = w_eff I (W = I; w_eff in m²/A², Y in m, U in A):
//   U_{i+1} = −[T̂*T̂ + R]⁻¹ T̂* [Y_i − T̂ U_i],   Y_i = T_yu U_i + Y_FB,
// with the nominal estimate T̂ = T_yu(Ω, δT = 0) (Eq. 5.17). It converges iff
//   ρ(Λ) < 1,   Λ = [T̂*T̂ + R]⁻¹ T̂* [T̂ − T_yu]   (Eq. 5.19),
// to U_AVC = −[T̂* T_yu + R]⁻¹ T̂* Y_FB, Y_FBAVC = T_yu U_AVC + Y_FB (Eq. 5.20). At δT = 0
// Λ = 0 for every w_eff (the estimate is exact: one update lands on U_AVC), and w_eff enters
// the convergence only through the gain [T̂*T̂ + R]⁻¹ T̂*, whose size it limits where T̂ is
// nearly singular (near a transmission zero at iΩ): that is how w_eff buys margin there.
//
// Margins: δT_conv is the smallest |δT| where ρ(Λ(δT)) reaches 1, searched on each side (hot,
// δT > 0, and cold, δT < 0) by a scan from 0 and bisection; the scan ends at δT_stab (beyond it
// the loop is not certified stable, and Eq. 5.24 takes the minimum anyway), so a side that
// converges up to δT_stab reports +∞. δT_conv = min(hot, cold) (the thesis's Fig. 5.6 does not
// say which sides it scans; both are reported), δT_max = min(δT_stab, δT_conv).
//
// RMS (Eq. 5.25): J(Y) = sqrt(Y*Y / n_y), the RMS over the 6 sensor axes of the 1× amplitude
// (a phasor's modulus, not its time RMS, as the thesis's indices are compared with the backup
// gap); the same for the currents.

#include <Eigen/Core>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "design/hinf/state_space.h"
#include "design/model/rotor_model.h"
#include "design/parametric/config2_plant.h"

namespace design::parametric {

/// The synchronous imbalance of Table 5.3: a point unbalance U = m e (rotating with the shaft).
struct Config2Imbalance {
  /// Where [m] (segment and absolute x): Table 5.3's 0.3 L_s = 2.0 m on the one segment.
  model::Station at{0, 2.0};
  /// U [kg m]: Table 5.3's e_cc = 5e-5 m on the whole shaft's 11.87 kg (593 g mm), the choice of
  /// studies/rotordynamics/fmc_config2.toml (the thesis does not say which mass carries it).
  double magnitude_kg_m{5.93e-4};
  double phase_rad{0.0};  ///< direction at t = 0, from +y towards +z [rad]
  /// Checks the numbers (not the station), naming the bad field.
  bool IsValid(std::string* error) const;
};

/// The imbalance force phasor at speed Ω [rad/s] in the model's modal coordinates: Φᵀ f with f
/// the consistent (shape-function) load of the point force U Ω² e^{iφ} (y) and −i U Ω² e^{iφ}
/// (z), applied over a 1 mm patch so that the station need not be a node of the mesh (the
/// H∞ design's mesh stays the one of config2_hinf). Throws InputError for an invalid imbalance
/// or a station off its segment.
Eigen::VectorXcd Config2ImbalanceForce(const Config2TemperatureModel& model,
                                       const Config2Imbalance& imbalance, double speed_rad_s);

/// The 1× maps of a closed loop at one temperature (δT fixed).
struct Config2SynchronousResponse {
  Eigen::MatrixXcd T_yu;  ///< 6 × 6, sensor displacement per SAVC current [m/A]
  Eigen::MatrixXcd T_iu;  ///< 6 × 6, total current per SAVC current [-] (includes the direct I)
  Eigen::VectorXcd Y_d;   ///< 6, displacement under the imbalance alone, Y_FB [m]
  Eigen::VectorXcd I_d;   ///< 6, current under the imbalance alone [A]
};

/// The 1× maps of the H∞ loop at speed Ω, with the temperature as the LFT's upper loop.
struct Config2SynchronousLoop {
  double speed_rad_s{0.0};
  Config2SynchronousResponse nominal{};  ///< at δT = 0 (T̂ = nominal.T_yu, Eq. 5.17)
  Eigen::MatrixXcd T_yp, T_ip;           ///< 6 × r, from the temperature channel p
  Eigen::MatrixXcd T_qp;                 ///< r × r, G_qp(iΩ) [1/°F]
  Eigen::MatrixXcd T_qu;                 ///< r × 6
  Eigen::VectorXcd Q_d;                  ///< r, q under the imbalance
  /// The maps at δT [°F] by the upper LFT (file comment). Throws InputError where
  /// I − δT T_qp is singular (δT at a pole of the perturbed loop on the imaginary axis).
  Config2SynchronousResponse At(double temperature_deviation_degF) const;
};

/// The blocks of Config2SynchronousLoop for `plant` under `controller_si` (u [A] from y [m])
/// driven by the modal force phasor `modal_force` (Config2ImbalanceForce). Throws InputError
/// for mismatched sizes or iΩ an eigenvalue of the loop.
Config2SynchronousLoop Config2SynchronousLoopAt(const Config2Plant& plant,
                                                const hinf::StateSpace& controller_si,
                                                const Eigen::VectorXcd& modal_force);

/// The same maps solved directly for the loop of the plant state matrix `a` (any δT: the LFT's
/// A0 + δT A_T or Config2TemperatureModel::DirectStateMatrix): one dense LU of iΩ − A_cl. The
/// reference of the LFT form, and the directly perturbed model's response.
Config2SynchronousResponse Config2DirectSynchronousResponse(const Config2Plant& plant,
                                                            const Eigen::MatrixXd& a,
                                                            const hinf::StateSpace& controller_si,
                                                            const Eigen::VectorXcd& modal_force);

/// Λ of Eq. 5.19 for the estimate T̂ and the actual T_yu, R = w_eff I [m²/A²], w_eff ≥ 0.
/// Throws InputError when T̂*T̂ + R is singular (w_eff = 0 and T̂ rank-deficient).
Eigen::MatrixXcd SavcConvergenceMatrix(const Eigen::MatrixXcd& estimate,
                                       const Eigen::MatrixXcd& actual, double effort_weight);

/// One SAVC update (Eq. 5.18): U_{i+1} from U_i [A] and the measured Y_i [m].
Eigen::VectorXcd SavcUpdate(const Eigen::MatrixXcd& estimate, double effort_weight,
                            const Eigen::VectorXcd& input, const Eigen::VectorXcd& measured);

/// sqrt(v*v / n): the RMS over the axes of Eq. 5.25 (0 for an empty vector).
double RmsOverAxes(const Eigen::VectorXcd& v);

/// Convergence and the converged state of the SAVC on one loop.
struct SavcSteadyState {
  double spectral_radius{std::numeric_limits<double>::infinity()};  ///< ρ(Λ) [-]
  bool converges{false};                                            ///< ρ(Λ) < 1
  Eigen::VectorXcd U_c;         ///< converged SAVC input U_AVC (Eq. 5.20) [A]
  Eigen::VectorXcd Y_c;         ///< Y_FBAVC [m]
  Eigen::VectorXcd I_c;         ///< total current T_iu U_c + I_d [A]
  double rms_vibration_m{0.0};  ///< J(Y_c) (meaningful only when it converges)
  double rms_current_A{0.0};    ///< J(I_c)
};

/// The SAVC with estimate `estimate` and weight w_eff [m²/A²] on the loop `actual`.
SavcSteadyState AnalyzeSavc(const Config2SynchronousResponse& actual,
                            const Eigen::MatrixXcd& estimate, double effort_weight);

/// Options of EvaluateConfig2Savc.
struct Config2SavcOptions {
  /// The w_eff judged (each on the same loop) [m²/A²], each ≥ 0, at least one.
  std::vector<double> effort_weights_m2_A2{0.0};
  Config2Imbalance imbalance{};  ///< the disturbance of the RMS indices
  /// Step of the outward scan of ρ(Λ(δT)) from 0 on each side [°F], > 0. A band where ρ ≥ 1
  /// narrower than this can be stepped over.
  double scan_step_degF{1.0};
  /// The scan stops at min(this, δT_stab) [°F], > 0 (Eq. 5.24 takes the minimum with δT_stab).
  double max_deviation_degF{1000.0};
  /// Bisection of the margin to this [°F], > 0.
  double tolerance_degF{1e-4};
  /// ΔT of the worst-case indices (Eq. 5.25): sup over 0 ≤ |δT| ≤ ΔT (both sides) [°F], ≥ 0.
  double performance_bound_degF{100.0};
  /// Points of the δT grid on each side of the worst case (including 0 and ±ΔT), ≥ 2.
  int performance_points{41};
  /// Confirm every finite margin by the directly perturbed model (FE rebuilt at δT): its own
  /// margin by bisection near the LFT's, ρ and the closed-loop spectral abscissa just inside
  /// and just outside it. Margins below 1e-6 °F (at a transmission zero on the axis, T̂ nearly
  /// singular) are left to the LFT's checks: there the FE rebuild's rounding, amplified by the
  /// gain, is larger than the temperature's effect.
  bool direct_checks{true};
  /// Relative offset of the checks, (1 ∓ this)·margin [-], in (0, 0.5).
  double check_offset{1e-3};
  /// Checks the ranges, naming the bad field.
  bool IsValid(std::string* error) const;
};

/// δT_conv of one w_eff at one speed, and its checks.
struct SavcConvergenceMargin {
  double effort_weight_m2_A2{0.0};
  /// ρ(Λ) first reaches 1 at +hot and −cold [°F] (LFT); +∞: not below the scan's end.
  double hot_degF{std::numeric_limits<double>::infinity()};
  double cold_degF{std::numeric_limits<double>::infinity()};  ///< see hot_degF
  double conv_degF{std::numeric_limits<double>::infinity()};  ///< min(hot, cold)
  double max_degF{0.0};                                       ///< min(δT_stab, δT_conv) (5.24)
  /// ρ of the LFT loop at (1 ∓ offset) × hot / cold (NaN where the margin is infinite).
  double hot_inside_rho{std::numeric_limits<double>::quiet_NaN()};
  double hot_outside_rho{std::numeric_limits<double>::quiet_NaN()};
  double cold_inside_rho{std::numeric_limits<double>::quiet_NaN()};
  double cold_outside_rho{std::numeric_limits<double>::quiet_NaN()};
  /// The directly perturbed model's own margins [°F] (+∞ when the LFT's is or no crossing is
  /// bracketed near it; NaN when the checks are off).
  double direct_hot_degF{std::numeric_limits<double>::quiet_NaN()};
  double direct_cold_degF{std::numeric_limits<double>::quiet_NaN()};
  /// ρ of the direct model at (1 ∓ offset) × its margins, and the spectral abscissa of its
  /// closed loop there [1/s] (must be < 0: the steady state exists on both sides).
  double direct_hot_inside_rho{std::numeric_limits<double>::quiet_NaN()};
  double direct_hot_outside_rho{std::numeric_limits<double>::quiet_NaN()};
  double direct_cold_inside_rho{std::numeric_limits<double>::quiet_NaN()};
  double direct_cold_outside_rho{std::numeric_limits<double>::quiet_NaN()};
  double direct_hot_abscissa{std::numeric_limits<double>::quiet_NaN()};
  double direct_cold_abscissa{std::numeric_limits<double>::quiet_NaN()};
  bool confirmed{false};  ///< every check as required
};

/// Everything EvaluateConfig2Savc reports at one speed.
struct Config2SavcPoint {
  double speed_rad_s{0.0};
  double nominal_abscissa_per_s{0.0};  ///< max Re λ of the loop at δT = 0
  bool nominal_stable{false};          ///< if not, nothing else is computed
  double stability_bound_degF{0.0};    ///< δT_stab = 1/‖G_qp‖∞ at this speed (AB13DD)
  /// σ_min / σ_max of T̂ (the SAVC's authority; small near a transmission zero at iΩ) [-].
  double estimate_conditioning{0.0};
  std::vector<SavcConvergenceMargin> margins;  ///< per w_eff, in the options' order
  // Fig. 5.4 at δT = 0:
  double fb_rms_vibration_m{0.0};            ///< J(Y_FB)
  double fb_rms_current_A{0.0};              ///< J(I_FB)
  std::vector<double> savc_rms_vibration_m;  ///< J(Y_FBAVC) per w_eff
  std::vector<double> savc_rms_current_A;    ///< J(I) per w_eff
  // Eq. 5.25 over 0 ≤ |δT| ≤ ΔT:
  double worst_fb_rms_vibration_m{0.0};  ///< J_FB
  /// J_FBAVC per w_eff; +∞ where the SAVC does not converge somewhere in the band.
  std::vector<double> worst_fbavc_rms_vibration_m;
  /// Per w_eff: the largest 1× amplitude |I_c| of the total control current over the 6 AMB axes
  /// with the converged SAVC, sup over the same band [A] (what the coils swing about their bias
  /// under the imbalance; the static misalignment current adds to it); +∞ as J_FBAVC.
  std::vector<double> worst_fbavc_peak_current_A;
  bool confirmed{false};  ///< all margins confirmed
};

/// The SAVC analysis of `controller_si` on the model's plant at speed Ω [rad/s] > 0. Throws
/// InputError on invalid options; an unstable nominal loop is reported, not analysed.
Config2SavcPoint EvaluateConfig2Savc(const Config2TemperatureModel& model, double speed_rad_s,
                                     const hinf::StateSpace& controller_si,
                                     const Config2SavcOptions& options = {});

/// Whether the SAVC of weight w_eff [m²/A²] converges (ρ(Λ) < 1 with the nominal estimate) at
/// every δT of the grid 0, ±step, ±2 step, …, ±bound [°F] on the LFT loop `loop`.
bool SavcConvergesOver(const Config2SynchronousLoop& loop, double effort_weight, double bound_degF,
                       double step_degF);

/// The threshold weight of SmallestConvergentEffortWeight.
struct EffortWeightThreshold {
  bool found{false};          ///< a failing end was found below `passing` (else the fields are 0)
  double weight{0.0};         ///< the smallest passing weight found [m²/A²]
  double failing{0.0};        ///< the failing end of the final bracket [m²/A²]
  double bracket_lower{0.0};  ///< the failing end the bisection started from [m²/A²]
};

/// The smallest w_eff with which SavcConvergesOver holds at every loop of `loops` (one per
/// speed of a grid), by bisection in log w_eff between `failing` (fails at some loop) and
/// `passing` (passes at all) to `relative_tolerance`. `failing` = 0 (w_eff = 0 fails, e.g. at
/// a zero speed where T̂ is singular) is replaced by the first of passing/10, passing/100, …
/// (12 decades) that fails; `found` is false when none does. (Convergence need not be
/// monotone in w_eff: this is the threshold between the two ends.) Throws InputError when
/// `passing` fails or a given positive `failing` passes.
EffortWeightThreshold SmallestConvergentEffortWeight(
    const std::vector<Config2SynchronousLoop>& loops, double bound_degF, double step_degF,
    double failing, double passing, double relative_tolerance = 1e-2);

/// Config2SynchronousLoopAt at each speed [rad/s] of `speeds` on the model's plant under the
/// imbalance.
std::vector<Config2SynchronousLoop> Config2SynchronousLoops(const Config2TemperatureModel& model,
                                                            const hinf::StateSpace& controller_si,
                                                            const std::vector<double>& speeds_rad_s,
                                                            const Config2Imbalance& imbalance);

/// The transmission zeros of the control path u_SAVC → y of the loop at speed Ω (AB08ND on
/// (A_cl, B_u,cl, C_y,cl, 0)) [1/s]: the plant's zeros and the controller's poles that its
/// feedback makes zeros of the closed loop.
std::vector<std::complex<double>> Config2ControlPathZeros(const Config2Plant& plant,
                                                          const hinf::StateSpace& controller_si);

/// A transmission-zero critical speed: Ω_c = |Im z(Ω_c)| for a lightly damped zero z of the
/// control path (the zero moves with Ω through the gyroscopic and K_rd terms).
struct TransmissionZeroSpeed {
  double speed_rad_s{0.0};      ///< Ω_c
  std::complex<double> zero{};  ///< z(Ω_c)
  double damping_ratio{0.0};    ///< −Re z / |z|
};

/// The critical speeds in [0, max_speed_rad_s] of zeros with |damping ratio| below
/// `max_damping_ratio` (right-half-plane zeros near the axis count too), by the fixed-point
/// iteration Ω ← |Im z(Ω)| from each such zero of the loop at `start_speed_rad_s`, to 1e-9 relative
/// (duplicates merged), ascending.
std::vector<TransmissionZeroSpeed> TransmissionZeroCriticalSpeeds(
    const Config2TemperatureModel& model, const hinf::StateSpace& controller_si,
    double start_speed_rad_s, double max_speed_rad_s, double max_damping_ratio = 0.2);

}  // namespace design::parametric
