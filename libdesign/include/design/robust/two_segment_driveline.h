#pragma once
// The non-dimensional two-segment driveline of thesis Ch. 3 (Fig. 3.1, Eq. 3.1–3.27): two
// flexible intermediate shafts of length L on U-joints A, B, C, pinned–pinned in bending (the
// couplings are rigid transversely, one rigid hanger bearing at B), mid-span viscous dampers,
// rotating-frame (internal) shaft damping, a driven rigid input shaft and a rigid output shaft
// carrying the load inertia J_L and the resistive load torque T_L. Offset misalignment
// δ = −γ in the m1–m2 plane. A small modal model whose periodic NCV terms come from the exact
// coupling kinematics (design::coupling) and whose stability comes from Floquet theory
// (design::floquet, Eq. 3.28–3.30).
//
// Non-dimensionalisation (Eq. 3.22–3.25): lengths by L, time by 1/Ω_ND with
// Ω_ND = π² √(E I / (m_s L⁴)) the first pinned–pinned Euler–Bernoulli bending frequency, masses
// by m_s L (so inertias by m_s L³ and torques by m_s L³ Ω_ND²). Speeds and frequencies are then
// multiples of Ω_ND: f0 = Ω0/Ω_ND, f1 = 1/√(1 + π²ε²/16) ≈ 1 (Rayleigh beam, Eq. 3.24).
// Exponents are per unit non-dimensional time.
//
// Modal basis (Eq. 3.11–3.12, derived; the text copy is garbled): per shaft s ∈ {1, 2} and plane
// v (m2), w (m3), the pinned–pinned modes sin(nπ x̄_s), n = 1 … N_b, with x̄_s ∈ [0, 1] the
// shaft's own coordinate; one torsion mode φ(x̄) = x̄/2 on x̄ ∈ [0, 2] (fixed at the driven input,
// free at the load: with J_L ≫ J_s the first fixed–free mode is the linear windup, which gives
// the thesis's f_φ = √(k_φ/(µ + ε²/12)), Eq. 3.24). Coordinates
//   η = [v_{1,1..Nb}, v_{2,1..Nb}, w_{1,1..Nb}, w_{2,1..Nb}, η_φ]   (n = 4 N_b + 1),
// η_φ being the twist of the load end relative to the input (rad).

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "design/coupling/ncv_kinematics.h"
#include "design/coupling/ncv_periodic_terms.h"
#include "design/floquet/floquet.h"

namespace design::robust {

/// The thesis's Ch. 3 parameters (Sec. 3.3: ε = 0.012, ζ = 0.002, ε_shear = 2.7e-3, υ = 0.3,
/// µ = 0.253, ψ = 0°, 90°, 0°). All dimensionless.
struct TwoSegmentDrivelineParameters {
  /// ε = d/L, slenderness of the solid circular shafts (Eq. 3.22); > 0, < 0.2.
  double slenderness{0.012};
  /// ζ1 = ζ2 …: modal damping ratio of every bending mode from rotating-frame (internal,
  /// Kelvin–Voigt) shaft damping; ≥ 0. C_sd = 2ζ ω_n m_n per mode, K_rd = f0 × skew(C_sd).
  double bending_damping_ratio{0.002};
  /// ζ_φ: modal damping ratio of the torsion mode (with the load inertia); ≥ 0.
  double torsion_damping_ratio{0.002};
  /// ε_shear: shear yield strain that defines τ_max (Eq. 3.23); > 0.
  double shear_yield_strain{2.7e-3};
  /// υ: Poisson's ratio (G = E/(2(1 + υ)), Eq. 3.23); in (−1, 0.5].
  double poisson_ratio{0.3};
  /// µ = J_L/(m_s L³): load inertia (Eq. 3.23); > 0.
  double load_inertia{0.253};
  /// c_d: mid-span damper coefficient, c_d = 2 C_d/(m_s L Ω_ND) = C_d/(m_1 Ω_ND) with
  /// m_1 = m_s L/2 the first mode's modal mass, so that the nominal first-mode whirl speed is
  /// f_w1 ≈ f1 (1 + c_d/(2ζ)) as Eq. 3.27 and the captions of Figs. 3.3–3.4 state
  /// (c_d = 0.003 → f_w = 1.75). ≥ 0. Eq. 3.25 is garbled; the figures decide the factor 2.
  double damper_coefficient{0.0};
  /// N_b: pinned–pinned bending modes per shaft per plane (thesis: 2); 1 … 6.
  int bending_modes_per_shaft{2};
  /// Joint phase angles ψA, ψB, ψC (rad) in design::coupling's convention
  /// (docs/ncv-conventions.md). Thesis: 0, π/2, 0.
  std::vector<double> joint_phases_rad{0.0, 1.5707963267948966, 0.0};
  /// Rayleigh beam rotary inertia (thesis: yes).
  bool rotary_inertia{true};
  /// Gyroscopic coupling of the spinning shafts (thesis: yes).
  bool gyroscopic{true};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// The nominal modal matrices (Eq. 3.16) and the map to the coupling coordinates. Speed-
/// proportional matrices are stored per unit speed: G(f0) = f0 G1, K_rd(f0) = f0 K_rd1. The load
/// inertia µ is *not* in `mass`: it enters through the NCV inertia term M_Δ = µ g gᵀ, whose
/// mean at zero misalignment is µ on η_φ (so nominal = shaft + mean NCV terms).
struct TwoSegmentModalModel {
  TwoSegmentDrivelineParameters parameters;  ///< what the model was built from
  int bending_modes{2};                      ///< N_b
  int num_modes{9};                          ///< n = 4 N_b + 1

  Eigen::MatrixXd mass;       ///< M: ½(1 + n²π²ε²/16) per bending mode, ε²/12 on η_φ
  Eigen::MatrixXd stiffness;  ///< K: n⁴/2 per bending mode, k_φ on η_φ
  Eigen::MatrixXd internal_damping;  ///< C_sd: 2ζ ω_n m_n (bending), 2ζ_φ ω_φ m_φ (torsion)
  Eigen::MatrixXd external_damping;  ///< C_aux: (c_d/2) Φ(½)Φ(½)ᵀ per shaft and plane
  Eigen::MatrixXd gyroscopic_per_speed;   ///< G1: ±ε² n²π²/16 between v and w (skew)
  Eigen::MatrixXd circulatory_per_speed;  ///< K_rd1: ±C_sd between v and w (skew)
  /// S (16 × n): coupling coordinates q_c = S η (slopes v' = dv̄/dx̄ of the pinned–pinned modes
  /// at the shaft ends, twists τ1 = τ2 = η_φ/2; the input and output shafts are rigid).
  Eigen::MatrixXd coupling_from_modal;
  std::vector<std::string> coordinate_names;  ///< "v1_1", …, "phi"

  double bending_frequency_1{1.0};  ///< f1 = 1/√(1 + π²ε²/16) (non-rotating, Eq. 3.24)
  double bending_frequency_2{4.0};  ///< f2 = 4/√(1 + π²ε²/4)
  double torsion_stiffness{0.0};    ///< k_φ = 1/(2π⁴(1 + υ)) on η_φ (Eq. 3.23)
  double torsion_frequency{0.0};    ///< f_φ = √(k_φ/(µ + ε²/12)) (Eq. 3.24)
  double max_torque{0.0};           ///< τ_max = 2 ε_shear/(π⁴ ε (1 + υ)) (Eq. 3.23)

  /// Index of bending coordinate (plane 0 = v, 1 = w; shaft 1 or 2; mode 1 … N_b).
  int BendingIndex(int plane, int shaft, int mode) const {
    return (2 * plane + (shaft - 1)) * bending_modes + (mode - 1);
  }
  /// Index of η_φ.
  int TorsionIndex() const { return 4 * bending_modes; }
};

/// Builds the modal model (Eq. 3.16 derived for the modes above). Throws InputError if the
/// parameters are invalid.
TwoSegmentModalModel BuildTwoSegmentModalModel(const TwoSegmentDrivelineParameters& parameters);

/// The U-joint chain A, B, C of Fig. 3.1 with offset misalignment δ = −γ (rad) in the m1–m2
/// plane (joint A: θv = δ, B: straight, C: θv = −δ) and the model's phases.
coupling::NcvChain MakeTwoSegmentChain(const TwoSegmentModalModel& model,
                                       double offset_misalignment_rad);

/// Static windup η̄_φ (rad) under the load torque τ (non-dimensional; resistive when > 0): the
/// fixed point of k_φ η̄_φ = −τ ⟨∂φ_L/∂η_φ⟩ (mean over one period, Eq. 2.14 / 3.6 for the
/// single torsion mode). Aligned: η̄_φ = −τ/k_φ (the load lags; |η̄_φ| = φ_s of Eq. 3.23).
double TwoSegmentStaticWindup(const TwoSegmentModalModel& model, const coupling::NcvChain& chain,
                              double torque);

/// The speed-independent part of one (misalignment, torque) point: the chain, the static
/// windup and the Fourier series of f, g, H at it (design::coupling), to be assembled at any
/// speed.
struct TwoSegmentKinematics {
  double offset_misalignment_rad{0.0};  ///< δ = −γ
  double torque{0.0};                   ///< τ (non-dimensional)
  double static_windup{0.0};            ///< η̄_φ (rad)
  coupling::NcvChain chain;             ///< A, B, C
  coupling::NcvKinematicSeries series;  ///< f, g, H in coupling coordinates at q̄
};

/// Fourier options for the Ch. 3 kinematics: design::coupling's defaults. The harmonic tail of
/// a bend δ falls like tan²(δ/2) per harmonic: M = 32 at zero or tiny offsets, 64 up to 10°,
/// 128 at 15°, at any windup. (A former cap max_samples = 256 worked around tiny offsets, where
/// f = O(δ²) never met the purely relative tail test; NcvFourierOptions::absolute_tolerance
/// now ends that, so the cap is gone and no Ch. 3 point reaches it.)
coupling::NcvFourierOptions TwoSegmentFourierOptions();

/// Computes the chain, the windup and the kinematic series (the costly, speed-independent part).
TwoSegmentKinematics ComputeTwoSegmentKinematics(
    const TwoSegmentModalModel& model, double offset_misalignment_rad, double torque,
    const coupling::NcvFourierOptions& options = TwoSegmentFourierOptions());

/// The linear periodic second-order system of Eq. 3.20 at speed f0 (forcing dropped):
/// M(θ) η̈ + C(θ) η̇ + K(θ) η = 0 with
///   M = M_s + M_Δ,  C = C_sd + C_aux + f0 G1 + C_Δ,  K = K_s + f0 K_rd1 + K_Δ + K_Γ,
/// the NCV terms (design::coupling, J_L = µ, T_L = τ, Ω0 = f0) mapped by S. Fourier series in
/// 2θ, θ = f0 t.
struct TwoSegmentPeriodicMatrices {
  double speed{0.0};                   ///< f0
  coupling::PeriodicMatrix mass;       ///< M(θ)
  coupling::PeriodicMatrix damping;    ///< C(θ)
  coupling::PeriodicMatrix stiffness;  ///< K(θ)
  coupling::NcvPeriodicTerms ncv;      ///< the NCV terms alone, modal coordinates
};

/// Assembles the periodic matrices at speed f0 ≥ 0 from the kinematics. Coefficient entries below
/// `harmonic_tolerance` × the nominal scale of their matrix (largest nominal stiffness, mass, or
/// √(k m) for damping) are set to zero and trailing zero harmonics dropped: the exact law is an
/// infinite series, and the Fourier series carry a round-off floor near 1e-12 of the nominal
/// stiffness that must not count as harmonics.
TwoSegmentPeriodicMatrices AssembleTwoSegmentMatrices(const TwoSegmentModalModel& model,
                                                      const TwoSegmentKinematics& kinematics,
                                                      double speed,
                                                      double harmonic_tolerance = 1e-10);

/// First-order descriptor form for design::floquet: x = [η; η̇], E = blockdiag(I, M(θ)),
/// A = [0 I; −K(θ) −C(θ)], period T = π/f0 (Eq. 3.28; order k of the Floquet series is the
/// 2kθ harmonic). Requires f0 > 0.
floquet::PeriodicSystem ToFloquetSystem(const TwoSegmentPeriodicMatrices& matrices);

/// The nominal (LTI) state matrix at speed f0: zero misalignment and torque, load inertia on η_φ
/// (Eq. 3.21 in first-order form), 2n × 2n.
Eigen::MatrixXd NominalStateMatrix(const TwoSegmentModalModel& model, double speed);

/// A labelled nominal natural frequency.
struct NominalFrequency {
  std::string label;  ///< "f_phi", "f1_backward", "f1_forward", "f2_backward", …
  double value{0.0};  ///< |Im λ| (damped, at the given speed)
};

/// The distinct nominal natural frequencies at speed f0, ascending: the torsion mode and, per
/// bending mode, the backward and forward whirl (the two shafts are identical; at f0 = 0 the
/// two whirls coincide and are both listed). Computed from the decoupled nominal blocks.
std::vector<NominalFrequency> NominalFrequencies(const TwoSegmentModalModel& model, double speed);

/// Whirl speed of bending mode n (Eq. 3.27): the lowest f0 in (0, max_speed] at which the
/// nominal block of mode n has an eigenvalue with Re λ > 0, found by bracketing on a grid of
/// `scan_points` and bisection to `tolerance`; +∞ if it stays stable up to max_speed.
double NominalWhirlSpeed(const TwoSegmentModalModel& model, int mode, double max_speed,
                         int scan_points = 400, double tolerance = 1e-10);

/// Closed form of the whirl onset of bending mode n for this modal model (independent of the
/// eigen-solver): with per-mode m, k, internal c_i, external c_e and gyroscopic ĝ, the complex
/// whirl equation m z̈ + (c_i + c_e − i ĝ f0) ż + (k − i f0 c_i) z = 0 has a root on the imaginary
/// axis at f0 = √(k/(r (m r − ĝ))), r = c_i/(c_i + c_e) (the Jeffcott threshold
/// f0 = ω(1 + c_e/c_i) with gyroscopics). +∞ if c_i = 0.
double ClosedFormWhirlSpeed(const TwoSegmentModalModel& model, int mode);

/// A combination speed of Eq. 3.31: 2k f0 = ω_i ± ω_j with ω evaluated at f0 (fixed point).
struct CombinationSpeed {
  double speed{0.0};  ///< f0
  int harmonic{1};    ///< k
  bool sum{true};     ///< true: ω_i + ω_j, false: |ω_i − ω_j|
  std::string label;  ///< e.g. "(f_phi + f1_forward)/2"
};

/// The combination speeds within [min_speed, max_speed] for k = 1 … max_harmonic over every pair
/// i ≤ j of nominal frequencies (sum type; difference type too if `include_difference`), each
/// solved as a fixed point f0 = (ω_i(f0) ± ω_j(f0))/(2k). Sorted by speed.
std::vector<CombinationSpeed> NominalCombinationSpeeds(const TwoSegmentModalModel& model,
                                                       double min_speed, double max_speed,
                                                       int max_harmonic, bool include_difference);

/// How the speed axis of a stability map is built.
struct SpeedAxisOptions {
  double min_speed{0.5};          ///< f0 of the first point (> 0)
  double max_speed{1.5};          ///< f0 of the last point (> min_speed)
  int uniform_points{101};        ///< evenly spaced base points, ends included (≥ 2)
  bool refine{true};              ///< add clusters around the combination speeds
  int max_harmonic{2};            ///< k of Eq. 3.31 considered (≥ 1)
  bool include_difference{true};  ///< difference-type combinations too
  /// Half-width of each cluster relative to its centre speed (> 0): covers the drift of the zone
  /// centre with misalignment and torque.
  double cluster_half_width{0.03};
  /// Points on each side of a centre (≥ 1), at offsets half_width × (j/J)², j = 1 … J, so the
  /// spacing is finest where a zone is born with zero width.
  int cluster_points_per_side{8};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// The speed axis: the uniform base plus, if `refine`, every combination speed of every model in
/// `models` (e.g. one per damper value of a map) and a cluster around each group of them
/// (combination speeds closer than the finest cluster spacing, e.g. the backward/forward splits,
/// share one cluster around their mean), clipped to the range, sorted, points closer than 1e-9
/// merged. A deterministic function of its inputs.
/// `centres` (optional) receives the combination speeds used.
std::vector<double> BuildSpeedAxis(const std::vector<TwoSegmentModalModel>& models,
                                   const SpeedAxisOptions& options,
                                   std::vector<CombinationSpeed>* centres = nullptr);

/// Per-thread workspace of AnalyzeTwoSegmentStability (the Floquet workspace, remade on demand).
struct TwoSegmentStabilityWorkspace {
  std::optional<floquet::FloquetWorkspace> floquet;  ///< made for the last system structure seen
  /// Whether `floquet` was made for a periodic mass (descriptor form): FloquetWorkspace::Fits
  /// checks sizes only, but its scratch differs between explicit and descriptor systems.
  bool descriptor{false};
};

/// Floquet stability of the full periodic system at speed f0 > 0 from precomputed kinematics
/// (AssembleTwoSegmentMatrices with `harmonic_tolerance`, ToFloquetSystem, AnalyzeFloquet).
floquet::FloquetResult AnalyzeTwoSegmentStability(const TwoSegmentModalModel& model,
                                                  const TwoSegmentKinematics& kinematics,
                                                  double speed,
                                                  const floquet::FloquetOptions& options,
                                                  TwoSegmentStabilityWorkspace* workspace,
                                                  double harmonic_tolerance = 1e-10);

}  // namespace design::robust
