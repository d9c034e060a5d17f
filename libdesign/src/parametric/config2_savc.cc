#include "design/parametric/config2_savc.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "design/core/error.h"
#include "design/core/validation.h"
#include "design/hinf/norm.h"
#include "design/hinf/zeros.h"
#include "design/model/static_load.h"
#include "design/parametric/config2_hinf.h"
#include "margin_search.h"

namespace design::parametric {
namespace {

using cd = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Smallest margin the directly perturbed model is asked to confirm [°F] (see check_direct).
constexpr double kDirectResolutionDegF = 1e-6;

// The ports of the closed loop of `plant`'s shape under k: states [x; x_K].
struct Ports {
  Eigen::MatrixXcd B_u, B_d, B_p;  // SAVC current, imbalance force, temperature channel
  Eigen::MatrixXcd C_y, C_i, C_q;  // sensors [m], total current [A], q
};

Ports MakePorts(const Config2Plant& plant, const hinf::StateSpace& k,
                const Eigen::VectorXcd& modal_force) {
  const int n = plant.num_states(), nk = k.num_states(), half = n / 2;
  const int na = plant.num_axes(), ny = static_cast<int>(plant.C_y.rows());
  const int r = static_cast<int>(plant.B_p.cols());
  DESIGN_THROW_UNLESS(k.num_inputs() == ny && k.num_outputs() == na,
                      "controller: needs one input per sensor and one output per AMB axis");
  DESIGN_THROW_UNLESS(
      modal_force.size() == half,
      "modal_force: needs one entry per retained mode (" + std::to_string(half) + ")");
  Ports p;
  p.B_u = Eigen::MatrixXcd::Zero(n + nk, na);
  p.B_u.topRows(n) = plant.B_u.cast<cd>();
  p.B_d = Eigen::MatrixXcd::Zero(n + nk, 1);
  p.B_d.block(half, 0, half, 1) = modal_force;  // M = I (Eq. 5.4)
  p.B_p = Eigen::MatrixXcd::Zero(n + nk, r);
  p.B_p.topRows(n) = plant.B_p.cast<cd>();
  p.C_y = Eigen::MatrixXcd::Zero(ny, n + nk);
  p.C_y.leftCols(n) = plant.C_y.cast<cd>();
  p.C_i = Eigen::MatrixXcd::Zero(na, n + nk);
  p.C_i.leftCols(n) = (k.D * plant.C_y).cast<cd>();
  p.C_i.rightCols(nk) = k.C.cast<cd>();
  p.C_q = Eigen::MatrixXcd::Zero(r, n + nk);
  p.C_q.leftCols(n) = plant.C_q.cast<cd>();
  return p;
}

Eigen::PartialPivLU<Eigen::MatrixXcd> Resolvent(const Eigen::MatrixXd& acl, double omega) {
  Eigen::MatrixXcd s = -acl.cast<cd>();
  s.diagonal().array() += cd(0.0, omega);
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu(s);
  DESIGN_THROW_UNLESS(lu.rcond() > 1e-14,
                      "iΩ is (numerically) an eigenvalue of the closed loop: no steady state");
  return lu;
}

double SpectralRadius(const Eigen::MatrixXcd& m) {
  return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(m, false).eigenvalues().cwiseAbs().maxCoeff();
}

// [T̂*T̂ + R]⁻¹ T̂* = V diag(σ/(σ² + w)) U*: the gain of the update, by the SVD of T̂ so that
// a nearly singular T̂ (a transmission zero near iΩ) loses no accuracy to squaring.
Eigen::MatrixXcd UpdateGain(const Eigen::MatrixXcd& th, double w) {
  DESIGN_THROW_UNLESS(w >= 0 && std::isfinite(w), "effort weight must be finite and >= 0");
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(th, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  DESIGN_THROW_UNLESS(sv.size() > 0 && sv(0) > 0 && (w > 0 || sv(sv.size() - 1) > 1e-15 * sv(0)),
                      "T̂*T̂ + R is singular: the estimate is rank-deficient and w_eff = 0");
  const Eigen::VectorXd g = sv.array() / (sv.array().square() + w);
  return svd.matrixV() * g.asDiagonal() * svd.matrixU().adjoint();
}

// ρ(Λ(δT)) on the LFT loop, and on the directly perturbed model.
struct RhoOfTemperature {
  const Config2SynchronousLoop& loop;
  Eigen::MatrixXcd gain;  // UpdateGain(T̂, w)
  double operator()(double dT) const {
    return SpectralRadius(gain * (loop.nominal.T_yu - loop.At(dT).T_yu));
  }
};

}  // namespace

bool Config2Imbalance::IsValid(std::string* error) const {
  if (!(magnitude_kg_m >= 0) || !std::isfinite(magnitude_kg_m)) {
    return Fail(error, "magnitude_kg_m must be finite and >= 0");
  }
  if (!std::isfinite(phase_rad)) return Fail(error, "phase_rad must be finite");
  return true;
}

Eigen::VectorXcd Config2ImbalanceForce(const Config2TemperatureModel& model,
                                       const Config2Imbalance& u, double speed_rad_s) {
  std::string error;
  DESIGN_THROW_UNLESS(u.IsValid(&error), "Config2Imbalance: " + error);
  DESIGN_THROW_UNLESS(std::isfinite(speed_rad_s), "speed_rad_s must be finite");
  constexpr double kPatch = 1e-3;  // [m]
  const model::RotorModel& fe = model.fe_model();
  const cd v = u.magnitude_kg_m * speed_rad_s * speed_rad_s * std::exp(cd(0.0, u.phase_rad));
  const cd w = cd(0.0, -1.0) * v;
  const Eigen::Vector3cd density(0.0, v / kPatch, w / kPatch);
  const model::ComplexLineLoadFunction load = [&](double) { return density; };
  const Eigen::VectorXcd f =
      model::LineLoadVector(fe, u.at.segment, u.at.x_m - kPatch / 2, u.at.x_m + kPatch / 2, load);
  return model.basis().transpose().cast<cd>() * f;
}

Config2SynchronousResponse Config2SynchronousLoop::At(double dT) const {
  DESIGN_THROW_UNLESS(std::isfinite(dT), "temperature deviation must be finite");
  const int r = static_cast<int>(T_qp.rows());
  Eigen::MatrixXcd m = -dT * T_qp;
  m.diagonal().array() += 1.0;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(m);
  DESIGN_THROW_UNLESS(r == 0 || lu.rcond() > 1e-14,
                      "I − δT G_qp(iΩ) is singular: the perturbed loop has a pole at iΩ");
  Config2SynchronousResponse s;
  const Eigen::MatrixXcd pu = dT * lu.solve(T_qu);  // p per SAVC current
  const Eigen::VectorXcd pd = dT * lu.solve(Q_d);   // p under the imbalance
  s.T_yu = nominal.T_yu + T_yp * pu;
  s.T_iu = nominal.T_iu + T_ip * pu;
  s.Y_d = nominal.Y_d + T_yp * pd;
  s.I_d = nominal.I_d + T_ip * pd;
  return s;
}

Config2SynchronousLoop Config2SynchronousLoopAt(const Config2Plant& plant,
                                                const hinf::StateSpace& k,
                                                const Eigen::VectorXcd& modal_force) {
  const Ports p = MakePorts(plant, k, modal_force);
  const auto lu = Resolvent(Config2ClosedLoopMatrix(plant, plant.A0, k), plant.speed_rad_s);
  const Eigen::MatrixXcd xu = lu.solve(p.B_u), xd = lu.solve(p.B_d), xp = lu.solve(p.B_p);
  Config2SynchronousLoop l;
  l.speed_rad_s = plant.speed_rad_s;
  l.nominal.T_yu = p.C_y * xu;
  l.nominal.T_iu = p.C_i * xu + Eigen::MatrixXcd::Identity(plant.num_axes(), plant.num_axes());
  l.nominal.Y_d = p.C_y * xd;
  l.nominal.I_d = p.C_i * xd;
  l.T_yp = p.C_y * xp;
  l.T_ip = p.C_i * xp;
  l.T_qp = p.C_q * xp;
  l.T_qu = p.C_q * xu;
  l.Q_d = p.C_q * xd;
  return l;
}

Config2SynchronousResponse Config2DirectSynchronousResponse(const Config2Plant& plant,
                                                            const Eigen::MatrixXd& a,
                                                            const hinf::StateSpace& k,
                                                            const Eigen::VectorXcd& modal_force) {
  const Ports p = MakePorts(plant, k, modal_force);
  DESIGN_THROW_UNLESS(a.rows() == plant.num_states() && a.cols() == plant.num_states(),
                      "state matrix: needs the plant's size");
  const auto lu = Resolvent(Config2ClosedLoopMatrix(plant, a, k), plant.speed_rad_s);
  const Eigen::MatrixXcd xu = lu.solve(p.B_u), xd = lu.solve(p.B_d);
  Config2SynchronousResponse s;
  s.T_yu = p.C_y * xu;
  s.T_iu = p.C_i * xu + Eigen::MatrixXcd::Identity(plant.num_axes(), plant.num_axes());
  s.Y_d = p.C_y * xd;
  s.I_d = p.C_i * xd;
  return s;
}

Eigen::MatrixXcd SavcConvergenceMatrix(const Eigen::MatrixXcd& th, const Eigen::MatrixXcd& t,
                                       double w) {
  DESIGN_THROW_UNLESS(th.rows() == t.rows() && th.cols() == t.cols(),
                      "estimate and actual T_yu differ in shape");
  return UpdateGain(th, w) * (th - t);
}

Eigen::VectorXcd SavcUpdate(const Eigen::MatrixXcd& th, double w, const Eigen::VectorXcd& u,
                            const Eigen::VectorXcd& y) {
  DESIGN_THROW_UNLESS(u.size() == th.cols() && y.size() == th.rows(),
                      "SavcUpdate: sizes of U or Y differ from the estimate's");
  return -UpdateGain(th, w) * (y - th * u);
}

double RmsOverAxes(const Eigen::VectorXcd& v) {
  return v.size() == 0 ? 0.0 : std::sqrt(v.squaredNorm() / static_cast<double>(v.size()));
}

SavcSteadyState AnalyzeSavc(const Config2SynchronousResponse& actual, const Eigen::MatrixXcd& th,
                            double w) {
  SavcSteadyState s;
  DESIGN_THROW_UNLESS(th.rows() == actual.T_yu.rows() && th.cols() == actual.T_yu.cols(),
                      "estimate and actual T_yu differ in shape");
  const Eigen::MatrixXcd gain = UpdateGain(th, w);
  const Eigen::MatrixXcd lambda = gain * (th - actual.T_yu);
  s.spectral_radius = SpectralRadius(lambda);
  s.converges = s.spectral_radius < 1;
  // Eq. 5.20's U_AVC = −[T̂* T_yu + R]⁻¹ T̂* Y_FB, written as the update's fixed point
  // (I − Λ) U = −G Y_FB (the same matrix times [T̂*T̂ + R]⁻¹), so that T̂ is not squared.
  Eigen::MatrixXcd i_lambda = -lambda;
  i_lambda.diagonal().array() += 1.0;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(i_lambda);
  DESIGN_THROW_UNLESS(lu.rcond() > 1e-14, "T̂* T_yu + R is singular: no converged SAVC input");
  s.U_c = -lu.solve(gain * actual.Y_d);
  s.Y_c = actual.T_yu * s.U_c + actual.Y_d;
  s.I_c = actual.T_iu * s.U_c + actual.I_d;
  s.rms_vibration_m = RmsOverAxes(s.Y_c);
  s.rms_current_A = RmsOverAxes(s.I_c);
  return s;
}

bool Config2SavcOptions::IsValid(std::string* error) const {
  if (effort_weights_m2_A2.empty()) return Fail(error, "effort_weights_m2_A2 must not be empty");
  for (double w : effort_weights_m2_A2) {
    if (!(w >= 0) || !std::isfinite(w)) {
      return Fail(error, "effort_weights_m2_A2 must be finite and >= 0");
    }
  }
  std::string sub;
  if (!imbalance.IsValid(&sub)) return Fail(error, "imbalance." + sub);
  if (!(scan_step_degF > 0) || !std::isfinite(scan_step_degF)) {
    return Fail(error, "scan_step_degF must be finite and > 0");
  }
  if (!(max_deviation_degF > 0) || !std::isfinite(max_deviation_degF)) {
    return Fail(error, "max_deviation_degF must be finite and > 0");
  }
  if (!(tolerance_degF > 0) || !std::isfinite(tolerance_degF)) {
    return Fail(error, "tolerance_degF must be finite and > 0");
  }
  if (!(performance_bound_degF >= 0) || !std::isfinite(performance_bound_degF)) {
    return Fail(error, "performance_bound_degF must be finite and >= 0");
  }
  if (performance_points < 2) return Fail(error, "performance_points must be >= 2");
  if (!(check_offset > 0 && check_offset < 0.5)) {
    return Fail(error, "check_offset must lie in (0, 0.5)");
  }
  return true;
}

namespace {

// The first δ in (0, end] on one side (sign) with rho(sign δ) ≥ 1: scan, then bisection to
// min(tolerance, 0.1 offset δ); +∞ when there is none.
template <class Rho>
double FirstCrossing(const Rho& rho, double sign, double end, double step, double tolerance,
                     double offset) {
  double lo = 0.0, hi = kInf;
  for (double d = std::min(step, end);; d = std::min(d + step, end)) {
    if (rho(sign * d) >= 1) {
      hi = d;
      break;
    }
    lo = d;
    if (d >= end) break;
  }
  if (hi == kInf) return kInf;
  while (hi - lo > std::max(1e-12, std::min(tolerance, 0.1 * offset * lo))) {
    const double mid = 0.5 * (lo + hi);
    (rho(sign * mid) >= 1 ? hi : lo) = mid;
  }
  return hi;
}

// The direct model's crossing near the LFT's `start` (> 0): bracketed by 1 % steps, then
// bisected to 0.1 offset; +∞ when not bracketed in 60 steps (or the law refuses δT).
template <class Rho>
double CrossingNear(const Rho& rho, double sign, double start, double offset) {
  return internal::MarginNear([&](double d) { return rho(sign * d) < 1; }, start,
                              internal::MarginSearch{1.01, 60, 0.1 * offset});
}

}  // namespace

Config2SavcPoint EvaluateConfig2Savc(const Config2TemperatureModel& model, double speed_rad_s,
                                     const hinf::StateSpace& k, const Config2SavcOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "Config2SavcOptions: " + error);
  DESIGN_THROW_UNLESS(speed_rad_s > 0 && std::isfinite(speed_rad_s),
                      "speed_rad_s must be finite and > 0 (the SAVC acts at 1×)");
  const Config2Plant plant = model.PlantAt(speed_rad_s);
  Config2SavcPoint pt;
  pt.speed_rad_s = speed_rad_s;
  const Eigen::MatrixXd acl = Config2ClosedLoopMatrix(plant, plant.A0, k);
  pt.nominal_abscissa_per_s = hinf::SpectralAbscissa(acl);
  pt.nominal_stable = pt.nominal_abscissa_per_s < 0;
  if (!pt.nominal_stable) return pt;
  pt.stability_bound_degF =
      1.0 / hinf::HinfNorm(Config2TemperatureChannel(plant, acl, k.num_states())).norm;
  const Eigen::VectorXcd force = Config2ImbalanceForce(model, options.imbalance, speed_rad_s);
  const Config2SynchronousLoop loop = Config2SynchronousLoopAt(plant, k, force);
  const Eigen::MatrixXcd& th = loop.nominal.T_yu;
  {
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXcd>(th).singularValues();
    pt.estimate_conditioning = s(s.size() - 1) / s(0);
  }
  pt.fb_rms_vibration_m = RmsOverAxes(loop.nominal.Y_d);
  pt.fb_rms_current_A = RmsOverAxes(loop.nominal.I_d);

  // The worst-case band's responses, shared by every w_eff.
  const double band = options.performance_bound_degF;
  const bool band_certified = band < pt.stability_bound_degF;
  std::vector<Config2SynchronousResponse> band_responses;
  for (int j = 0; j < options.performance_points; ++j) {
    const double d = band * j / (options.performance_points - 1);
    band_responses.push_back(loop.At(d));
    if (j > 0) band_responses.push_back(loop.At(-d));
  }
  pt.worst_fb_rms_vibration_m = 0.0;
  for (const auto& r : band_responses) {
    pt.worst_fb_rms_vibration_m = std::max(pt.worst_fb_rms_vibration_m, RmsOverAxes(r.Y_d));
  }
  if (!band_certified) pt.worst_fb_rms_vibration_m = kInf;

  const double end = std::min(options.max_deviation_degF, pt.stability_bound_degF * (1 - 1e-9));
  const double off = options.check_offset;
  auto direct_response = [&](double dT) {
    return Config2DirectSynchronousResponse(plant, model.DirectStateMatrix(speed_rad_s, dT), k,
                                            force);
  };
  pt.confirmed = true;
  for (double w : options.effort_weights_m2_A2) {
    if (w == 0 && pt.estimate_conditioning <= 1e-15) {
      // T̂ singular: the unpenalised update does not exist (no authority at all), margin 0.
      SavcConvergenceMargin m;
      m.hot_degF = m.cold_degF = m.conv_degF = m.max_degF = 0.0;
      m.confirmed = true;
      pt.margins.push_back(m);
      pt.savc_rms_vibration_m.push_back(kInf);
      pt.savc_rms_current_A.push_back(kInf);
      pt.worst_fbavc_rms_vibration_m.push_back(kInf);
      pt.worst_fbavc_peak_current_A.push_back(kInf);
      continue;
    }
    const SavcSteadyState nominal = AnalyzeSavc(loop.nominal, th, w);
    pt.savc_rms_vibration_m.push_back(nominal.rms_vibration_m);
    pt.savc_rms_current_A.push_back(nominal.rms_current_A);

    const RhoOfTemperature rho{loop, UpdateGain(th, w)};
    SavcConvergenceMargin m;
    m.effort_weight_m2_A2 = w;
    m.hot_degF = FirstCrossing(rho, +1, end, options.scan_step_degF, options.tolerance_degF, off);
    m.cold_degF = FirstCrossing(rho, -1, end, options.scan_step_degF, options.tolerance_degF, off);
    m.conv_degF = std::min(m.hot_degF, m.cold_degF);
    m.max_degF = std::min(pt.stability_bound_degF, m.conv_degF);
    bool ok = true;
    auto check_lft = [&](double sign, double margin, double* inside, double* outside) {
      if (!std::isfinite(margin)) return;
      *inside = rho(sign * (1 - off) * margin);
      *outside = rho(sign * (1 + off) * margin);
      ok = ok && *inside < 1 && *outside >= 1;
    };
    check_lft(+1, m.hot_degF, &m.hot_inside_rho, &m.hot_outside_rho);
    check_lft(-1, m.cold_degF, &m.cold_inside_rho, &m.cold_outside_rho);
    if (options.direct_checks) {
      const Eigen::MatrixXcd gain = UpdateGain(th, w);
      auto rho_direct = [&](double dT) {
        return SpectralRadius(gain * (th - direct_response(dT).T_yu));
      };
      auto check_direct = [&](double sign, double lft, double* margin, double* inside,
                              double* outside, double* abscissa) {
        *margin = kInf;
        if (!std::isfinite(lft)) return;
        const double law_end = sign > 0 ? model.law_upper_degF() : -model.law_lower_degF();
        if (lft * (1 + 0.02) >= law_end) return;  // the direct model ends before the margin
        // Below this the FE rebuild at δT differs from the nominal one by its rounding, which
        // the near-singular T̂ that makes such a margin amplifies: the LFT's checks stand alone.
        if (lft < kDirectResolutionDegF) return;
        *margin = CrossingNear(rho_direct, sign, lft, off);
        if (!std::isfinite(*margin)) {
          ok = false;
          return;
        }
        *inside = rho_direct(sign * (1 - off) * *margin);
        *outside = rho_direct(sign * (1 + off) * *margin);
        *abscissa = hinf::SpectralAbscissa(Config2ClosedLoopMatrix(
            plant, model.DirectStateMatrix(speed_rad_s, sign * (1 + off) * *margin), k));
        ok = ok && *inside < 1 && *outside >= 1 && *abscissa < 0;
      };
      check_direct(+1, m.hot_degF, &m.direct_hot_degF, &m.direct_hot_inside_rho,
                   &m.direct_hot_outside_rho, &m.direct_hot_abscissa);
      check_direct(-1, m.cold_degF, &m.direct_cold_degF, &m.direct_cold_inside_rho,
                   &m.direct_cold_outside_rho, &m.direct_cold_abscissa);
    }
    m.confirmed = ok;
    pt.confirmed = pt.confirmed && ok;
    pt.margins.push_back(m);

    double worst = 0.0, worst_current = 0.0;
    if (!band_certified || m.conv_degF <= band) {
      worst = worst_current = kInf;
    } else {
      for (const auto& r : band_responses) {
        const SavcSteadyState s = AnalyzeSavc(r, th, w);
        worst = s.converges ? std::max(worst, s.rms_vibration_m) : kInf;
        worst_current = s.converges ? std::max(worst_current, s.I_c.cwiseAbs().maxCoeff()) : kInf;
      }
    }
    pt.worst_fbavc_rms_vibration_m.push_back(worst);
    pt.worst_fbavc_peak_current_A.push_back(worst_current);
  }
  return pt;
}

bool SavcConvergesOver(const Config2SynchronousLoop& loop, double w, double bound, double step) {
  DESIGN_THROW_UNLESS(bound >= 0 && step > 0 && std::isfinite(bound),
                      "SavcConvergesOver: bound >= 0 and step > 0");
  const Eigen::MatrixXcd& th = loop.nominal.T_yu;
  const Eigen::MatrixXcd gain = UpdateGain(th, w);
  const int n = static_cast<int>(std::ceil(bound / step - 1e-9));
  for (int j = 1; j <= n; ++j) {
    const double d = std::min(j * step, bound);
    for (double sign : {1.0, -1.0}) {
      if (SpectralRadius(gain * (th - loop.At(sign * d).T_yu)) >= 1) return false;
    }
  }
  return true;
}

EffortWeightThreshold SmallestConvergentEffortWeight(
    const std::vector<Config2SynchronousLoop>& loops, double bound, double step, double failing,
    double passing, double relative_tolerance) {
  DESIGN_THROW_UNLESS(failing >= 0 && passing > failing && relative_tolerance > 0,
                      "SmallestConvergentEffortWeight: needs 0 <= failing < passing");
  auto all = [&](double w) {
    for (const auto& l : loops) {
      try {
        if (!SavcConvergesOver(l, w, bound, step)) return false;
      } catch (const InputError&) {
        return false;  // T̂ singular and w = 0
      }
    }
    return true;
  };
  DESIGN_THROW_UNLESS(all(passing), "SmallestConvergentEffortWeight: `passing` fails");
  EffortWeightThreshold t;
  double lo = failing;
  if (lo == 0) {
    for (double w = passing / 10; w > passing * 1e-12; w /= 10) {
      if (!all(w)) {
        lo = w;
        break;
      }
    }
    if (lo == 0) return t;
  } else {
    DESIGN_THROW_UNLESS(!all(lo), "SmallestConvergentEffortWeight: `failing` passes");
  }
  t.bracket_lower = lo;
  double hi = passing;
  while (hi / lo > 1 + relative_tolerance) {
    const double mid = std::sqrt(lo * hi);
    (all(mid) ? hi : lo) = mid;
  }
  t.found = true;
  t.weight = hi;
  t.failing = lo;
  return t;
}

std::vector<Config2SynchronousLoop> Config2SynchronousLoops(const Config2TemperatureModel& model,
                                                            const hinf::StateSpace& k,
                                                            const std::vector<double>& speeds,
                                                            const Config2Imbalance& imbalance) {
  std::vector<Config2SynchronousLoop> loops;
  loops.reserve(speeds.size());
  for (double w : speeds) {
    loops.push_back(
        Config2SynchronousLoopAt(model.PlantAt(w), k, Config2ImbalanceForce(model, imbalance, w)));
  }
  return loops;
}

std::vector<std::complex<double>> Config2ControlPathZeros(const Config2Plant& plant,
                                                          const hinf::StateSpace& k) {
  const Ports p = MakePorts(plant, k, Eigen::VectorXcd::Zero(plant.num_states() / 2));
  hinf::StateSpace s;
  s.A = Config2ClosedLoopMatrix(plant, plant.A0, k);
  s.B = p.B_u.real();
  s.C = p.C_y.real();
  s.D = Eigen::MatrixXd::Zero(s.C.rows(), s.B.cols());
  const hinf::ZerosResult z = hinf::TransmissionZeros(s);
  DESIGN_THROW_UNLESS(z.ok, "transmission zeros of the control path: " + z.message);
  return z.zeros;
}

std::vector<TransmissionZeroSpeed> TransmissionZeroCriticalSpeeds(
    const Config2TemperatureModel& model, const hinf::StateSpace& k, double start_speed_rad_s,
    double max_speed_rad_s, double max_damping_ratio) {
  DESIGN_THROW_UNLESS(start_speed_rad_s >= 0 && max_speed_rad_s > 0 &&
                          std::isfinite(max_speed_rad_s) && max_damping_ratio > 0,
                      "TransmissionZeroCriticalSpeeds: speeds >= 0 and a damping ratio > 0");
  auto damping = [](cd z) { return -z.real() / std::abs(z); };
  auto light = [&](cd z) {
    return z.imag() > 1e-6 && std::abs(damping(z)) < max_damping_ratio &&
           z.imag() <= 1.05 * max_speed_rad_s;
  };
  std::vector<TransmissionZeroSpeed> out;
  for (cd z0 : Config2ControlPathZeros(model.PlantAt(start_speed_rad_s), k)) {
    if (!light(z0)) continue;
    cd z = z0;
    double omega = z.imag();
    bool converged = false;
    for (int it = 0; it < 60 && !converged; ++it) {
      const auto zs = Config2ControlPathZeros(model.PlantAt(omega), k);
      cd best = zs.front();
      for (cd c : zs) {
        if (std::abs(c - z) < std::abs(best - z)) best = c;
      }
      z = best;
      const double next = std::abs(z.imag());
      converged = std::abs(next - omega) <= 1e-9 * std::max(1.0, omega);
      omega = next;
    }
    if (!converged || omega > max_speed_rad_s || !(std::abs(damping(z)) < max_damping_ratio)) {
      continue;
    }
    bool duplicate = false;
    for (const auto& o : out)
      duplicate = duplicate || std::abs(o.speed_rad_s - omega) < 1e-6 * omega;
    if (!duplicate) out.push_back({omega, z, damping(z)});
  }
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.speed_rad_s < b.speed_rad_s; });
  return out;
}

}  // namespace design::parametric
