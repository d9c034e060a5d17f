#include "design/parametric/config2_hinf.h"

#include <cmath>
#include <sstream>

#include "design/core/error.h"
#include "design/core/validation.h"
#include "design/hinf/norm.h"
#include "margin_search.h"

namespace design::parametric {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// max Re λ of the directly perturbed closed loop at δT [°F].
double DirectAbscissa(const Config2TemperatureModel& model, const Config2Plant& plant,
                      const hinf::StateSpace& k, double dT_degF) {
  return hinf::SpectralAbscissa(
      Config2ClosedLoopMatrix(plant, model.DirectStateMatrix(plant.speed_rad_s, dT_degF), k));
}

// The same, NaN where the material law refuses δT (E, G or ξ not positive there).
double DirectAbscissaOrNan(const Config2TemperatureModel& model, const Config2Plant& plant,
                           const hinf::StateSpace& k, double dT_degF) {
  try {
    return DirectAbscissa(model, plant, k, dT_degF);
  } catch (const InputError&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

// The first δ > 0 in direction `sign` where the directly perturbed loop loses stability, found
// near the LFT's margin `start` (stepping by 2 % to bracket it, then bisecting to 1e-7); +∞
// when no crossing is bracketed or the search leaves the range where the material law holds
// (EvaluateShaftMaterial refuses δT that make E, G or ξ non-positive).
double DirectMargin(const Config2TemperatureModel& model, const Config2Plant& plant,
                    const hinf::StateSpace& k, double sign, double start) {
  return internal::MarginNear(
      [&](double d) { return DirectAbscissa(model, plant, k, sign * d) < 0; }, start,
      internal::MarginSearch{1.02, 200, 1e-7});
}

}  // namespace

bool Config2HinfOptions::IsValid(std::string* error) const {
  if (!(measurement_unit_m > 0) || !std::isfinite(measurement_unit_m)) {
    return Fail(error, "measurement_unit_m must be finite and > 0");
  }
  if (!(check_offset > 0 && check_offset < 0.5)) {
    return Fail(error, "check_offset must lie in (0, 0.5)");
  }
  std::string sub;
  if (!synthesis.IsValid(&sub)) return Fail(error, "synthesis." + sub);
  if (!margin.IsValid(&sub)) return Fail(error, "margin." + sub);
  return true;
}

hinf::GeneralizedPlant Config2GeneralizedPlant(const Config2Plant& plant,
                                               double measurement_unit_m) {
  const int r = static_cast<int>(plant.B_p.cols());
  const int nu = plant.num_axes(), ny = static_cast<int>(plant.C_y.rows());
  return hinf::MakeGeneralizedPlant(plant.A0, plant.B_p, plant.B_u, plant.C_q,
                                    plant.C_y / measurement_unit_m, Eigen::MatrixXd::Zero(r, r),
                                    Eigen::MatrixXd::Zero(r, nu), Eigen::MatrixXd::Zero(ny, r),
                                    Eigen::MatrixXd::Zero(ny, nu));
}

hinf::StateSpace Config2TemperatureChannel(const Config2Plant& plant,
                                           const Eigen::MatrixXd& closed_loop,
                                           int controller_states) {
  const int n = plant.num_states(), r = static_cast<int>(plant.B_p.cols());
  hinf::StateSpace gqp;
  gqp.A = closed_loop;
  gqp.B = Eigen::MatrixXd::Zero(n + controller_states, r);
  gqp.B.topRows(n) = plant.B_p;
  gqp.C = Eigen::MatrixXd::Zero(r, n + controller_states);
  gqp.C.leftCols(n) = plant.C_q;
  gqp.D = Eigen::MatrixXd::Zero(r, r);
  return gqp;
}

Eigen::MatrixXd Config2ClosedLoopMatrix(const Config2Plant& plant, const Eigen::MatrixXd& a,
                                        const hinf::StateSpace& k) {
  const int n = plant.num_states(), nk = k.num_states();
  DESIGN_THROW_UNLESS(k.num_inputs() == plant.C_y.rows() && k.num_outputs() == plant.B_u.cols(),
                      "controller: needs one input per sensor and one output per AMB axis");
  Eigen::MatrixXd cl(n + nk, n + nk);
  cl.topLeftCorner(n, n) = a + plant.B_u * k.D * plant.C_y;
  cl.topRightCorner(n, nk) = plant.B_u * k.C;
  cl.bottomLeftCorner(nk, n) = k.B * plant.C_y;
  cl.bottomRightCorner(nk, nk) = k.A;
  return cl;
}

Config2Margins EvaluateConfig2Margins(const Config2TemperatureModel& model, double speed_rad_s,
                                      const hinf::StateSpace& k,
                                      const Config2HinfOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "Config2HinfOptions: " + error);
  const Config2Plant plant = model.PlantAt(speed_rad_s);
  Config2Margins m;
  m.speed_rad_s = speed_rad_s;
  const Eigen::MatrixXd acl = Config2ClosedLoopMatrix(plant, plant.A0, k);
  m.nominal_spectral_abscissa = hinf::SpectralAbscissa(acl);
  m.nominal_stable = m.nominal_spectral_abscissa < 0;
  if (!m.nominal_stable) {
    m.message = "the nominal closed loop is unstable (max Re λ = " +
                std::to_string(m.nominal_spectral_abscissa) + " 1/s): no margin";
    return m;
  }
  const int n = plant.num_states(), nk = k.num_states();
  const hinf::StateSpace gqp = Config2TemperatureChannel(plant, acl, nk);
  const hinf::HinfNormResult norm = hinf::HinfNorm(gqp);
  const hinf::HinfNormResult check = hinf::HinfNormByHamiltonianBisection(gqp);
  m.gqp_norm = norm.norm;
  m.gqp_norm_check = check.norm;
  m.stability_bound_degF = 1.0 / norm.norm;

  {
    const int half = n / 2;
    hinf::StateSpace structural;
    structural.A = acl;
    structural.B = Eigen::MatrixXd::Zero(n + nk, half);
    structural.B.block(half, 0, half, half).setIdentity();
    structural.C = Eigen::MatrixXd::Zero(half, n + nk);
    structural.C.leftCols(n) = plant.A_T.bottomRows(half);
    structural.D = Eigen::MatrixXd::Zero(half, half);
    m.structural_factorisation_bound_degF = 1.0 / hinf::HinfNorm(structural).norm;
  }
  Eigen::MatrixXd atcl = Eigen::MatrixXd::Zero(n + nk, n + nk);
  atcl.topLeftCorner(n, n) = plant.A_T;
  m.lft = hinf::RealParameterMargin(acl, atcl, options.margin);

  const double off = options.check_offset, b = m.stability_bound_degF;
  m.law_lower_degF = model.law_lower_degF();
  m.law_upper_degF = model.law_upper_degF();
  m.bound_inside_lft_abscissa_hot = hinf::SpectralAbscissa(
      Config2ClosedLoopMatrix(plant, plant.LftStateMatrix((1 - off) * b), k));
  m.bound_inside_lft_abscissa_cold = hinf::SpectralAbscissa(
      Config2ClosedLoopMatrix(plant, plant.LftStateMatrix(-(1 - off) * b), k));
  m.bound_inside_abscissa_hot = DirectAbscissaOrNan(model, plant, k, (1 - off) * b);
  m.bound_inside_abscissa_cold = DirectAbscissaOrNan(model, plant, k, -(1 - off) * b);
  m.bound_outside_abscissa_hot = DirectAbscissaOrNan(model, plant, k, (1 + off) * b);
  m.bound_outside_abscissa_cold = DirectAbscissaOrNan(model, plant, k, -(1 + off) * b);

  // Inside the bound: the LFT loop always, the direct loop where it exists (NaN: outside the
  // law's range).
  auto stable_or_nan = [](double abscissa) { return std::isnan(abscissa) || abscissa < 0; };
  bool confirmed = norm.ok() && check.ok() && m.lft.ok && m.bound_inside_lft_abscissa_hot < 0 &&
                   m.bound_inside_lft_abscissa_cold < 0 &&
                   stable_or_nan(m.bound_inside_abscissa_hot) &&
                   stable_or_nan(m.bound_inside_abscissa_cold);
  auto direct = [&](double sign, double lft_margin, double* margin, double* inside,
                    double* outside) {
    if (!std::isfinite(lft_margin)) return;
    const double law_end = sign > 0 ? m.law_upper_degF : -m.law_lower_degF;
    if (lft_margin >= 0.98 * law_end) return;  // the direct model ends before the margin
    *margin = DirectMargin(model, plant, k, sign, lft_margin);
    if (!std::isfinite(*margin)) {
      confirmed = false;
      return;
    }
    *inside = DirectAbscissa(model, plant, k, sign * (1 - off) * *margin);
    *outside = DirectAbscissa(model, plant, k, sign * (1 + off) * *margin);
    // No crossing between 0 and the margin that the bracketing stepped over: a sweep.
    for (int j = 1; j < 40; ++j) {
      if (DirectAbscissa(model, plant, k, sign * j / 40.0 * *margin) >= 0) confirmed = false;
    }
    confirmed = confirmed && *inside < 0 && *outside >= 0;
  };
  direct(+1, m.lft.upper_margin, &m.direct_upper_margin_degF, &m.direct_upper_inside_abscissa,
         &m.direct_upper_outside_abscissa);
  direct(-1, m.lft.lower_margin, &m.direct_lower_margin_degF, &m.direct_lower_inside_abscissa,
         &m.direct_lower_outside_abscissa);
  m.confirmed = confirmed;
  std::ostringstream s;
  s << "||G_qp|| = " << m.gqp_norm << " 1/degF, dT_stab = " << b << " degF; exact (LFT) +"
    << m.lft.upper_margin << " / -" << m.lft.lower_margin << " degF; direct +"
    << m.direct_upper_margin_degF << " / -" << m.direct_lower_margin_degF
    << " degF (the law holds for " << m.law_lower_degF << " < dT < " << m.law_upper_degF << " degF)"
    << (confirmed ? "" : "; NOT confirmed by the direct checks");
  m.message = s.str();
  return m;
}

Config2HinfDesign DesignConfig2Hinf(const Config2TemperatureModel& model, double speed_rad_s,
                                    const Config2HinfOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "Config2HinfOptions: " + error);
  Config2HinfDesign d;
  d.plant = model.PlantAt(speed_rad_s);
  d.generalized_plant = Config2GeneralizedPlant(d.plant, options.measurement_unit_m);
  d.synthesis = hinf::SynthesizeHinf(d.generalized_plant, options.synthesis);
  if (d.synthesis.status != hinf::SynthesisStatus::kOk &&
      d.synthesis.status != hinf::SynthesisStatus::kNotConverged) {
    return d;
  }
  d.controller_si = d.synthesis.controller;
  d.controller_si.B /= options.measurement_unit_m;
  d.controller_si.D /= options.measurement_unit_m;
  d.margins = EvaluateConfig2Margins(model, speed_rad_s, d.controller_si, options);
  return d;
}

}  // namespace design::parametric
