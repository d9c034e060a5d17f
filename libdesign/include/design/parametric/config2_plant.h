#pragma once
// The Configuration II plant (thesis Ch. 5.2–5.4): the one-piece FMC shaft on three AMBs with
// rigid couplings, reduced to its first N lateral modes, in state space at a speed Ω, with the
// temperature deviation δT as a linear fractional transformation about the nominal plant
// (Eq. 5.4–5.7, 5.21–5.22):
//
//   ẋ = (A0 + δT A_T) x + B_u u,   y = C_y x,   x = [η; η̇]  (2N states),
//   A_T = B_p C_q  (Δ = δT·I, δT in °F, A_T per °F as Eq. 5.6).
//
// How each piece is obtained, and why:
//  - Modal basis: the undamped, non-gyroscopic modes of the nominal (δT = 0) FE model of the
//    driveline with its AMB rotors and without AMB stiffness (the clamped ends hold the tube),
//    mass-normalised; only lateral modes (more than half of the kinetic energy in v, w, θ_y,
//    θ_z) are retained. The axial (≈ 100 Hz) and torsion (≈ 110 Hz) modes of the tube are
//    neither actuated nor observed by the AMBs and do not couple to bending through rigid
//    couplings, so they are left out: "the first ten modes" are the first ten lateral ones.
//    The basis is held fixed over δT, as Eq. 5.4 holds its M, C, G, K.
//  - A0, B_u = [0; Q_AMB], C_y = [P_AMB 0] from the FE matrices at δT = 0 projected on the
//    basis (thesis sign convention: M η̈ + (C + ΩG) η̇ + (K + ΩK_rd + K_AMB) η = Q_AMB i).
//  - A_T: the derivative of A(δT) at δT = 0, by a central difference of the FE model rebuilt by
//    parametric::StructureAt at ±h (the laminate's Eq. 5.3 law, the one path every consumer
//    uses). The model's law is not linear: C = ξ(T) K(T) and K_rd ∝ ξ(T) E(T) carry the factor
//    (1 + δc δT)(1 + δk δT), so
//        A(δT) = A0 + δT A_T + δT² A_TT  exactly, with
//        A_T  = [0 0; −(δk K + (δc + δk) Ω K_rd)  −(δc + δk) C],
//        A_TT = [0 0; −δc δk Ω K_rd  −δc δk C].
//    The central difference of a quadratic is exact, so A_T is A'(0) to rounding; A_TT is
//    reported so the linearisation error of the LFT is known. Thesis Eq. 5.4 writes the damping
//    terms with (1 + δc δT) only, i.e. A_T with δc where this model has δc + δk (0.125 vs
//    0.0625 %/°F for Table 5.2): ThesisEq56TemperatureMatrix gives that form for comparison.
//    A_T contains δ·Ω·K_rd, so it depends on the speed.
//  - Factorisation: SVD-balanced, A_T = U Σ Vᵀ, B_p = U_r Σ_r^½, C_q = Σ_r^½ V_rᵀ (rank r by a
//    relative tolerance), the one hinf::RealParameterMargin uses; δT_stab = 1/γ depends on it.
//
// Units: SI inside (rad/s, m, A); δT in °F at this interface only because the thesis's margin
// is per °F (the library's materials work in kelvin: δT_K = 5/9 δT_F).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "design/control/amb_placement.h"
#include "design/model/rotor_model.h"
#include "design/parametric/driveline.h"

namespace design::parametric {

/// Kelvin per degree Fahrenheit of a temperature *difference*.
inline constexpr double kKelvinPerDegF = 5.0 / 9.0;

/// Options of Config2TemperatureModel.
struct Config2PlantOptions {
  int num_modes{10};  ///< retained lateral modes N (thesis: 10, so 20 states), ≥ 1
  /// Half-step of the central difference that gives A_T [°F], > 0. The model is quadratic in
  /// δT, so any step gives A'(0) up to rounding; 10 °F keeps the rounding (~1e-10 of A_T)
  /// small.
  double difference_step_degF{10.0};
  /// Singular values of A_T below this × σ_max are dropped from B_p, C_q [-], in [0, 1).
  double rank_tolerance{1e-12};
  /// Checks the ranges, naming the bad field.
  bool IsValid(std::string* error) const;
};

/// The plant at one speed and its temperature LFT.
struct Config2Plant {
  double speed_rad_s{0.0};  ///< Ω
  Eigen::MatrixXd A0{};     ///< 2N × 2N, nominal state matrix (Eq. 5.6's A_n) [1/s]
  Eigen::MatrixXd A_T{};    ///< 2N × 2N, ∂A/∂δT at δT = 0 [1/(s·°F)]
  Eigen::MatrixXd A_TT{};   ///< 2N × 2N, A(δT) − A0 − δT A_T = δT² A_TT [1/(s·°F²)]
  Eigen::MatrixXd B_u{};    ///< 2N × 6, [0; M⁻¹ Q_AMB]: state rate per ampere
  Eigen::MatrixXd C_y{};    ///< 6 × 2N, [P_AMB 0]: sensor displacement along each axis [m]
  Eigen::MatrixXd B_p{};    ///< 2N × r, U_r Σ_r^½
  Eigen::MatrixXd C_q{};    ///< r × 2N, Σ_r^½ V_rᵀ (so B_p C_q = A_T to rounding)
  Eigen::VectorXd temperature_singular_values{};  ///< all singular values of A_T, descending
  int num_states() const { return static_cast<int>(A0.rows()); }
  int num_axes() const { return static_cast<int>(B_u.cols()); }
  /// A0 + δT A_T: the LFT's state matrix at δT [°F].
  Eigen::MatrixXd LftStateMatrix(double temperature_deviation_degF) const {
    return A0 + temperature_deviation_degF * A_T;
  }
};

/// Φᵀ(·)Φ of one FE model on the nominal basis (per unit speed for G and K_rd).
struct Config2ModalMatrices {
  Eigen::MatrixXd mass{};              ///< M (= I at δT = 0) [-]
  Eigen::MatrixXd damping{};           ///< C = ξK projected [1/s]
  Eigen::MatrixXd gyroscopic{};        ///< G per rad/s [-]
  Eigen::MatrixXd stiffness{};         ///< K [1/s²]
  Eigen::MatrixXd rotating_damping{};  ///< K_rd per rad/s [1/s]
};

/// The reduced Configuration II driveline (immutable): the nominal basis and the AMB maps, and
/// the modal matrices at δT = 0 and ±h.
class Config2TemperatureModel {
 public:
  /// Builds the FE models at δT = 0, ±h (StructureAt with the AMBs), the lateral basis and the
  /// AMB placements in modal coordinates. Throws InputError naming the bad field (a driveline
  /// without AMBs, fewer than num_modes lateral modes, invalid options).
  Config2TemperatureModel(const Driveline& driveline, const Config2PlantOptions& options = {});

  const Driveline& driveline() const { return driveline_; }
  const Config2PlantOptions& options() const { return options_; }
  int num_modes() const { return static_cast<int>(basis_.cols()); }
  /// Φ: FE DOFs × N, the nominal lateral modes (Φᵀ M Φ = I).
  const Eigen::MatrixXd& basis() const { return basis_; }
  /// Natural frequencies of the retained modes [rad/s].
  const Eigen::VectorXd& modal_frequencies_rad_s() const { return frequencies_; }
  /// Natural frequencies of the modes of the nominal FE model skipped as axial/torsion (below
  /// the last retained one) [rad/s].
  const std::vector<double>& skipped_frequencies_rad_s() const { return skipped_; }
  /// The nominal FE model (δT = 0).
  const model::RotorModel& fe_model() const { return *fe_nominal_; }
  /// AMB placements in modal coordinates.
  const std::vector<control::AmbPlacement>& ambs() const { return ambs_; }
  /// The modal matrices at δT = 0.
  const Config2ModalMatrices& nominal() const { return nominal_; }

  /// The open interval of δT [°F] where the materials' linear law keeps E, G and ξ positive
  /// (the directly perturbed model exists only there; the LFT is defined for every δT).
  double law_lower_degF() const { return law_lower_degF_; }
  double law_upper_degF() const { return law_upper_degF_; }  ///< see law_lower_degF

  /// The plant and its LFT at speed Ω [rad/s], ≥ 0.
  Config2Plant PlantAt(double speed_rad_s) const;

  /// The directly perturbed state matrix: the FE model rebuilt by StructureAt at δT [°F] and
  /// projected on the nominal basis (no linearisation). The reference of the LFT's checks.
  Eigen::MatrixXd DirectStateMatrix(double speed_rad_s, double temperature_deviation_degF) const;

 private:
  using Modal = Config2ModalMatrices;
  Modal Project(const model::RotorModel& model) const;
  Eigen::MatrixXd StateMatrix(const Modal& m, double speed_rad_s) const;

  Driveline driveline_;
  Config2PlantOptions options_;
  std::shared_ptr<const model::RotorModel> fe_nominal_;
  Eigen::MatrixXd basis_;
  Eigen::VectorXd frequencies_;
  std::vector<double> skipped_;
  std::vector<control::AmbPlacement> ambs_;
  Eigen::MatrixXd k_amb_, q_amb_, p_amb_;
  Modal nominal_, hot_, cold_;
  double law_lower_degF_{0.0}, law_upper_degF_{0.0};
};

/// Thesis Eq. 5.6's A_T written from the nominal modal matrices and Table 5.2's sensitivities
/// [1/°F]: [0 0; −(δk K + δc Ω K_rd)  −δc C] (mass-normalised: M = I). With
/// `damping_sensitivity_per_degF` = δc + δk it is the model's A_T (see the file comment).
Eigen::MatrixXd ThesisEq56TemperatureMatrix(const Eigen::MatrixXd& stiffness,
                                            const Eigen::MatrixXd& damping,
                                            const Eigen::MatrixXd& rotating_damping,
                                            double speed_rad_s, double bending_stiffness_per_degF,
                                            double damping_sensitivity_per_degF);

}  // namespace design::parametric
