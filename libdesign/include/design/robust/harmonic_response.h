#pragma once
// The forced steady state of the periodic AMB–NCV closed loop by harmonic balance, and the
// multi-harmonic adaptive vibration control (MHAVC) built on it (thesis Ch. 4.3–4.5, Eq.
// 4.14–4.35, App. D–E).
//
//   E(t) ẋ = A(t) x + B_d (F_Δ + F_Γ)(t) + B_d Re(F_imb e^{iΩt}) + B_u u,   period π/Ω,
//   y = C_y x (sensor displacements),   i = C_i x + D_iu u (coil control currents),
//
// (design::robust::ClosedLoopSystem for E, A; the ports of control::AssembleClosedLoop). The
// harmonic balance (design/harmonic/harmonic_balance.h, UMFPACK) gives, for the n_h retained
// harmonics of Ω, the Fourier influence matrices T_yu, T_iu (Eq. 4.17–4.19) and the steady
// state under the disturbance alone, Y_d = T_yd D and I_d = T_id D, in the thesis's real stacking
// (Eq. 4.18): Y = [y_0; y_s1; y_c1; …; y_sn_h; y_cn_h], y(t) = y_0 + Σ (y_sk sin kΩt + y_ck cos
// kΩt), each block one entry per control axis (axis 2k + a of AMB k, as control::AmbFeedback).
// The map from U to Y is real-linear but not complex-linear (the 2Ω terms couple harmonic k to
// −k + 2m), which is why the real stacking is used here.
//
// The state's own truncation N ≥ n_h is raised until T_yu, T_iu, Y_d and I_d change by less
// than a tolerance (reported); the thesis truncates the state at n_h = 4 as well.
//
// MHAVC (Eq. 4.23–4.32): J = Yᵀ W Y + Uᵀ R U with W = w_perf I, R = w_eff I; the update
// U_{i+1} = [T̂ᵀWT̂ + R]⁻¹ T̂ᵀW [T̂ U_i − Y_i] with an estimate T̂ of T_yu; Y_i = T_yu U_i + Y_d.
// It converges iff ρ(Λ) < 1, Λ = [T̂ᵀWT̂ + R]⁻¹ T̂ᵀW [T̂ − T_yu] (Eq. 4.31), to
// U_c = −[T̂ᵀW T_yu + R]⁻¹ T̂ᵀW Y_d and Y_c = T_yu U_c + Y_d (Eq. 4.32). The thesis's T̂ is
// T_yu of a nominal loop (Eq. 4.30); which one the garbled equation and the text ("[Ω0 = 0,
// T_L = 0, θ = 0]") mean is ambiguous, so robust::AvcEstimate (avc_box.h) offers both.
// w_eff has units of length² per current² (m²/A² here; the thesis writes µm²/A in Ch. 4).

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "design/control/closed_loop.h"
#include "design/harmonic/harmonic_balance.h"
#include "design/robust/ncv_amb_driveline.h"

namespace design::robust {

/// Truncation of the forced response.
struct HarmonicResponseOptions {
  int num_harmonics{4};  ///< n_h: harmonics 0..n_h of U, Y, I (thesis: 4), ≥ 1
  /// First state truncation N tried (raised to n_h), and the last, ≥ n_h.
  int min_balance_harmonics{0};
  int max_balance_harmonics{24};
  /// Stop when raising N by 2 changes no retained coefficient of T_yu, T_iu, Y_d, I_d by more
  /// than this fraction of that matrix's largest entry [-], > 0.
  double relative_tolerance{1e-6};
  /// Include the misalignment and torque excitation F_Δ + F_Γ (mean and 2kΩ) in the
  /// disturbance (the imbalance is the caller's, see ComputeHarmonicResponse).
  bool misalignment_forcing{true};
  /// Check first that the loop is stable at the point (EvaluatePointStability with `floquet`):
  /// the balance of an unstable loop has a solution, but it is not a steady state.
  bool check_stability{true};
  floquet::FloquetOptions floquet{};  ///< of that check
  bool IsValid(std::string* error) const;
};

/// The forced loop of a plant as the harmonic balance takes it.
struct ForcedLoop {
  floquet::PeriodicSystem system;  ///< E(t), A(t) (ClosedLoopSystem), period π/Ω
  /// The constant ports: modal forces enter through B_d (the identity on the modal coordinates),
  /// B_u, C_y, C_i, D_iu as control::AssembleClosedLoop.
  control::ClosedLoop ports;
  /// The disturbance B_d d as complex coefficients F_0..F_K at harmonics of Ω (columns, as
  /// harmonic::HarmonicBalance::Solve): the NCV series in 2θ at harmonics 2k, the imbalance at 1.
  Eigen::MatrixXcd forcing;
};

/// The forced loop of `plant` under `feedback` driven by the imbalance force phasor
/// `imbalance_force` (modal, Re(F e^{iΩt}); empty: none) and, if `misalignment_forcing`, by the
/// plant's F_Δ + F_Γ. Throws InputError for mismatched sizes.
ForcedLoop MakeForcedLoop(const DrivelinePeriodicPlant& plant, const control::AmbFeedback& feedback,
                          const Eigen::VectorXcd& imbalance_force, bool misalignment_forcing);

/// The forced periodic closed loop at one operating point, in the real stacking of Eq. 4.18.
struct HarmonicResponse {
  DrivelineOperatingPoint point{};
  int num_harmonics{0};       ///< n_h
  int num_axes{0};            ///< n_a (rows of each harmonic block)
  int balance_harmonics{0};   ///< the state truncation N used
  double relative_change{0};  ///< of the last raise of N (see HarmonicResponseOptions)
  bool converged{false};      ///< relative_change ≤ tolerance before max_balance_harmonics
  /// ok: a steady state; !ok: none (unstable loop, or a singular balance), matrices empty and
  /// `message` says why.
  harmonic::FactorizationStatus status{};
  PointStability stability{};  ///< the stability check (when asked for)
  Eigen::MatrixXd T_yu;        ///< (2n_h+1) n_a square [m/A]
  Eigen::MatrixXd T_iu;        ///< (2n_h+1) n_a square, coil currents per input current [-]
  Eigen::VectorXd Y_d;         ///< (2n_h+1) n_a: displacements under the disturbance alone [m]
  Eigen::VectorXd I_d;         ///< (2n_h+1) n_a: control currents under the disturbance alone [A]
  /// AMB forces on the rotor along the control axes, F = k_x x_b + k_i i with x_b the coil
  /// plane's displacement (control::AxisPhasors::force_N): per input current [N/A] and under
  /// the disturbance alone [N], stacked as T_yu and Y_d.
  Eigen::MatrixXd T_fu;
  Eigen::VectorXd F_d;
  /// The rotor's displacement along each control axis at the AMB's coil (actuator) plane, x_b
  /// (the sensor sits elsewhere: the loop is non-collocated): per input current [m/A] and under
  /// the disturbance alone [m], stacked as T_yu and Y_d. What the coils' motional voltage
  /// follows (CoilDrive, robust/coil_drive.h).
  Eigen::MatrixXd T_xu;
  Eigen::VectorXd X_d;
  /// Each axis's AMB peak force capacity (AmbOptions::peak_force_N) [N].
  Eigen::VectorXd force_capacity_N;
  /// Each axis's AMB data (its coils and amplifier for CoilDrive, robust/coil_drive.h).
  std::vector<control::AmbOptions> axis_ambs;
};

/// The harmonic response of `plant` under `feedback` at its speed (> 0) driven by the
/// imbalance force phasor `imbalance_force` (modal, Re(F e^{iΩt}); empty: none, e.g.
/// ModalSynchronousForce of ReferenceExcitation) and, if the options say so, by the plant's
/// F_Δ + F_Γ. Throws InputError for a zero speed or mismatched sizes; a loop without a steady
/// state (unstable at the point, or a singular balance) is reported in `status`, with empty
/// matrices.
HarmonicResponse ComputeHarmonicResponse(const DrivelinePeriodicPlant& plant,
                                         const control::AmbFeedback& feedback,
                                         const Eigen::VectorXcd& imbalance_force,
                                         const HarmonicResponseOptions& options = {});

/// The MHAVC weights (Eq. 4.23).
struct AvcWeights {
  double performance{1.0};  ///< w_perf [-] (W = w_perf I), > 0
  double effort{0.0};       ///< w_eff [m²/A²] (R = w_eff I), ≥ 0
  bool IsValid(std::string* error) const;
};

/// Convergence and converged state of the MHAVC at one operating point.
struct AvcSteadyState {
  double spectral_radius{0.0};  ///< ρ(Λ) of Eq. 4.31 [-]
  bool converges{false};        ///< ρ(Λ) < 1
  Eigen::VectorXd U_c;          ///< converged MHAVC input (Eq. 4.32) [A]
  Eigen::VectorXd Y_c;          ///< converged displacements T_yu U_c + Y_d [m]
  Eigen::VectorXd I_c;          ///< converged coil currents T_iu U_c + I_d [A]
  Eigen::VectorXd F_c;          ///< converged AMB forces T_fu U_c + F_d [N]
  Eigen::VectorXd X_c;          ///< converged coil-plane displacements T_xu U_c + X_d [m]
};

/// Input coordinates below this fraction of T̂'s largest column norm move nothing in the
/// estimate and are left out of the MHAVC (held at 0) [-].
inline constexpr double kInactiveInput = 1e-9;

/// The input coordinates the MHAVC uses: those whose column of the estimate `th` is not
/// negligible (kInactiveInput). The PID integrator makes the mean block of T̂ vanish (a constant
/// current command moves no sensor in steady state), so the mean inputs drop out and w_eff = 0
/// is meaningful; the thesis's Eq. 4.18 keeps u_0, which its loop could act on.
std::vector<Eigen::Index> AvcInputs(const Eigen::MatrixXd& th);

/// Λ, ρ(Λ) and the converged state for the loop `actual` under the update built on
/// `estimate`'s T_yu (same n_h and axes), over the inputs AvcInputs(estimate.T_yu). Throws
/// InputError for invalid weights or a singular [T̂ᵀWT̂ + R] or [T̂ᵀW T_yu + R].
AvcSteadyState AnalyzeAvc(const HarmonicResponse& actual, const HarmonicResponse& estimate,
                          const AvcWeights& weights);

/// One MHAVC update (Eq. 4.25): U_{i+1} from U_i and the measured Y_i, over the inputs
/// AvcInputs(estimate_T_yu) (the others are returned as 0).
Eigen::VectorXd AvcUpdate(const Eigen::MatrixXd& estimate_T_yu, const AvcWeights& weights,
                          const Eigen::VectorXd& input, const Eigen::VectorXd& measured);

/// The largest value of a 2π-periodic function f of the phase over one period: f sampled at
/// `samples` (≥ 3) equidistant phases and refined by golden section on the two sample
/// intervals around the largest sample (to 1e-10 rad). The true maximum unless another peak of
/// nearly equal height hides between samples. Throws InputError for samples < 3.
double PeriodPeak(const std::function<double(double)>& f, int samples);

/// RMS and peak of a stacked steady state (Eq. 4.34–4.35): per axis the RMS over a period
/// (Parseval: y_0² + ½ Σ (y_sk² + y_ck²)) and the peak |y(t)| (sampled at 64 n_h points per
/// period and refined by golden section around the largest), the amplitude of each harmonic,
/// and over all axes the RMS of the axis RMS values and the largest peak.
struct SteadyStateLevels {
  Eigen::VectorXd rms;   ///< per axis
  Eigen::VectorXd peak;  ///< per axis
  /// Per axis (rows) and harmonic k = 0 … n_h (columns): the amplitude |y_0| of the mean and
  /// sqrt(y_sk² + y_ck²) of the k-th harmonic (the thesis's harmonic amplitudes, Figs. 4.11–4.12).
  Eigen::MatrixXd harmonic_amplitude;
  double overall_rms{0.0};
  double overall_peak{0.0};
};
SteadyStateLevels Levels(const Eigen::VectorXd& stacked, int num_axes, int num_harmonics);

}  // namespace design::robust
