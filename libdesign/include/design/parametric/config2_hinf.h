#pragma once
// The Configuration II H∞ feedback (thesis Ch. 5.4, Eq. 5.21–5.23): a full-order controller
// u = K(s) y minimising ‖G_qp‖∞, the closed loop from the temperature channel's p to q of the
// LFT of design/parametric/config2_plant.h, so that the loop is stable for every
// |δT| < δT_stab = 1/‖G_qp‖∞ (small gain with Δ = δT·I), and the exact margins of that loop over
// δT by the one-parameter eigenvalue sweep (hinf::RealParameterMargin), for a repeated real
// scalar 1/γ being only sufficient.
//
// The generalised plant (Fig. 5.3), with the measurement scaled to `measurement_unit_m`:
//        | A0     | B_p   B_u |     w = p (r channels), u = the 6 AMB control currents [A]
//   P =  | C_q    | 0     0   |     z = q
//        | C_y/s  | 0     0   |     y = the 6 AMB sensor displacements / s   (s = unit [m])
// D12 = D21 = 0 as in the thesis, so hinf::SynthesizeHinf regularises: z_u = ε_u u and
// measurement noise ε_w w_n (ε from `synthesis`, reported with γ at ε/10). γ of the regularised
// plant bounds the loop's ‖G_qp‖∞ from above; δT_stab is computed from the loop of the plant as
// given (no regularising channels), by AB13DD and checked by Hamiltonian bisection.
//
// Every margin is confirmed by the directly perturbed closed loop (FE rebuilt at δT, nominal
// basis, the same controller): just inside stable, just outside unstable (the small-gain bound
// need not be tight: just outside it the loop may still be stable, and that is reported).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "design/hinf/parameter_margin.h"
#include "design/hinf/state_space.h"
#include "design/hinf/synthesis.h"
#include "design/parametric/config2_plant.h"

namespace design::parametric {

/// The margin search's defaults here: up to 10⁴ °F. The LFT is a matrix family defined for
/// every δT, and the unweighted design's margins lie far beyond any physical temperature (the
/// linear law of Eq. 5.3 itself ends where ξ or E reaches 0: −800 °F and +1600 °F for Table
/// 5.2), so the search must reach them to report them rather than "+∞".
inline hinf::ParameterMarginOptions Config2MarginDefaults() {
  hinf::ParameterMarginOptions o;
  o.max_abs_parameter = 1e4;
  return o;
}

/// The synthesis defaults here: ε_u = ε_w = 1e-4 with y in units of 0.1 mm. Found on the
/// Table 5.3 driveline at 4815 RPM: γ(ε = 1e-3) = 1.013e-3, γ(1e-4) = 9.759e-4, γ(1e-5) =
/// 9.733e-4, so at 1e-4 the weights move γ by 0.3 % (γ at ε/10 is reported with every design).
/// With y in µm, ε ≤ 1e-4 makes SB10FD's Riccati solutions fail (INFO 12) at every γ.
inline hinf::HinfSynthesisOptions Config2SynthesisDefaults() {
  hinf::HinfSynthesisOptions o;
  o.control_weight = 1e-4;
  o.measurement_noise_weight = 1e-4;
  return o;
}

/// Options of DesignConfig2Hinf.
struct Config2HinfOptions {
  /// Unit of the measurement channel [m], > 0: y = displacement / unit. With 1e-4 (0.1 mm,
  /// the order of the 200 µm backup gap) the default ε_w = 1e-4 is 10 nm of sensor noise and
  /// ε_u = 1e-4 weighs 1 A of current like 1e-4 of q.
  double measurement_unit_m{1e-4};
  /// γ-iteration and regularising weights (see Config2SynthesisDefaults).
  hinf::HinfSynthesisOptions synthesis = Config2SynthesisDefaults();
  hinf::ParameterMarginOptions margin = Config2MarginDefaults();  ///< exact margins, δ in °F
  /// Relative offset of the direct checks: (1 ∓ this)·margin [-], in (0, 0.5).
  double check_offset{1e-3};
  /// Checks the ranges (and the nested options), naming the bad field.
  bool IsValid(std::string* error) const;
};

/// The margins of one controller on the plant at one speed, and their direct checks.
struct Config2Margins {
  double speed_rad_s{0.0};
  bool nominal_stable{false};                                ///< the loop at δT = 0 is stable
  double nominal_spectral_abscissa{0.0};                     ///< max Re λ at δT = 0 [1/s]
  double gqp_norm{std::numeric_limits<double>::infinity()};  ///< ‖G_qp‖∞ by AB13DD [1/°F]
  double gqp_norm_check{std::numeric_limits<double>::infinity()};  ///< Hamiltonian bisection
  double stability_bound_degF{0.0};  ///< δT_stab = 1/‖G_qp‖∞ [°F]
  /// The small-gain bound of the same loop with Eq. 5.6's structural factorisation instead,
  /// B_p = [0; I], C_q = the lower block row of A_T [°F]: a different bound from the same A_T
  /// (δT_stab = 1/γ depends on the factorisation; the exact margins do not).
  double structural_factorisation_bound_degF{0.0};
  /// The LFT loop's exact margins (A_cl + δT A_T,cl): unstable at +upper and −lower [°F].
  hinf::ParameterMarginResult lft{};
  /// The same margins of the directly perturbed loop (FE at δT, no linearisation), by bisection
  /// from the LFT's: [°F] (+∞ when the LFT's is, or when it lies outside the material law's
  /// range, Config2TemperatureModel::law_lower_degF, where the direct model does not exist).
  double direct_upper_margin_degF{std::numeric_limits<double>::infinity()};
  double direct_lower_margin_degF{std::numeric_limits<double>::infinity()};
  /// max Re λ of the LFT loop at ±(1 − offset)·δT_stab [1/s] (must be < 0: small gain).
  double bound_inside_lft_abscissa_hot{0}, bound_inside_lft_abscissa_cold{0};
  /// max Re λ of the directly perturbed loop [1/s] at ±(1 − offset)·δT_stab (must be < 0)
  /// and ±(1 + offset)·δT_stab (may be either: the bound is only sufficient); NaN where δT is
  /// outside the material law's range.
  double bound_inside_abscissa_hot{0}, bound_inside_abscissa_cold{0};
  double bound_outside_abscissa_hot{0}, bound_outside_abscissa_cold{0};
  /// max Re λ of the directly perturbed loop at (1 ∓ offset) × the direct margins
  /// (NaN when a margin is infinite).
  double direct_upper_inside_abscissa{std::numeric_limits<double>::quiet_NaN()};
  double direct_upper_outside_abscissa{std::numeric_limits<double>::quiet_NaN()};
  double direct_lower_inside_abscissa{std::numeric_limits<double>::quiet_NaN()};
  double direct_lower_outside_abscissa{std::numeric_limits<double>::quiet_NaN()};
  /// The material law's range [°F] (copied from the model, for reports).
  double law_lower_degF{0.0}, law_upper_degF{0.0};
  /// Every check came out as required (inside stable, outside unstable where claimed; the
  /// direct model wherever δT lies in the law's range).
  bool confirmed{false};
  std::string message;
};

/// The design at one speed.
struct Config2HinfDesign {
  Config2Plant plant{};
  hinf::GeneralizedPlant generalized_plant{};  ///< P as given (before regularisation)
  hinf::HinfSynthesisResult synthesis{};       ///< γ, the controller (y in measurement units)
  Config2Margins margins{};                    ///< of that controller at the design speed
  /// The controller with y in metres (Bk, Dk divided by measurement_unit_m): u [A] = K y [m].
  hinf::StateSpace controller_si{};
  bool ok() const { return synthesis.ok() && margins.confirmed; }
};

/// P of the file comment for `plant`.
hinf::GeneralizedPlant Config2GeneralizedPlant(const Config2Plant& plant,
                                               double measurement_unit_m);

/// The closed loop of the plant's state matrix `a` (any δT) under `controller_si` (y in m):
/// [a + B_u Dk C_y, B_u Ck; Bk C_y, Ak].
Eigen::MatrixXd Config2ClosedLoopMatrix(const Config2Plant& plant, const Eigen::MatrixXd& a,
                                        const hinf::StateSpace& controller_si);

/// The closed loop's temperature channel G_qp (p → q: B_p into the plant's states, C_q out of
/// them) with closed-loop state matrix `closed_loop` (plant states first, then `controller_states`
/// controller states): the system whose H∞ norm gives δT_stab = 1/‖G_qp‖∞.
hinf::StateSpace Config2TemperatureChannel(const Config2Plant& plant,
                                           const Eigen::MatrixXd& closed_loop,
                                           int controller_states);

/// Synthesises the controller at speed Ω [rad/s] and evaluates its margins. Throws InputError
/// on invalid options; a failed synthesis is reported in `synthesis`.
Config2HinfDesign DesignConfig2Hinf(const Config2TemperatureModel& model, double speed_rad_s,
                                    const Config2HinfOptions& options = {});

/// The margins of `controller_si` (y in m) on the plant at speed Ω [rad/s] (e.g. the design
/// speed's controller at another speed). An unstable nominal loop is reported, not analysed.
Config2Margins EvaluateConfig2Margins(const Config2TemperatureModel& model, double speed_rad_s,
                                      const hinf::StateSpace& controller_si,
                                      const Config2HinfOptions& options = {});

}  // namespace design::parametric
