#include "design/robust/avc_simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>

#include "design/control/amb.h"
#include "design/core/error.h"
#include "design/core/units.h"
#include "design/floquet/expm.h"
#include "design/floquet/periodic_system.h"
#include "design/harmonic/harmonic_balance.h"

namespace design::robust {

using units::kPi;

bool BackupBearingContact::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(std::isfinite(stiffness_N_m) && stiffness_N_m > 0))
    return fail("stiffness_N_m must be > 0");
  if (!(std::isfinite(damping_N_s_m) && damping_N_s_m >= 0))
    return fail("damping_N_s_m must be >= 0");
  if (!(std::isfinite(friction_coefficient) && friction_coefficient >= 0))
    return fail("friction_coefficient must be >= 0");
  if (!(std::isfinite(journal_radius_m) && journal_radius_m > 0))
    return fail("journal_radius_m must be > 0");
  if (!(std::isfinite(slip_velocity_m_s) && slip_velocity_m_s > 0))
    return fail("slip_velocity_m_s must be > 0");
  return true;
}

bool AvcSimulationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(std::isfinite(duration_s) && duration_s > 0)) return fail("duration_s must be > 0");
  if (!(std::isfinite(sample_rate_Hz) && sample_rate_Hz > 0))
    return fail("sample_rate_Hz must be > 0");
  if (steps_per_sample < 0) return fail("steps_per_sample must be >= 0 (0: automatic)");
  if (!(step_factor > 0 && step_factor <= 2)) return fail("step_factor must be in (0, 2]");
  if (!(std::isfinite(avc_start_s) && avc_start_s >= 0)) return fail("avc_start_s must be >= 0");
  if (!(std::isfinite(update_period_s) && update_period_s > 0))
    return fail("update_period_s must be > 0");
  if (update_period_s * sample_rate_Hz < 2)
    return fail("update_period_s must hold at least 2 samples");
  if (estimator_revolutions < 0) return fail("estimator_revolutions must be >= 0 (0: automatic)");
  if (!weights.IsValid(error)) return false;
  if (!(std::isfinite(noise_std_m) && noise_std_m >= 0)) return fail("noise_std_m must be >= 0");
  if (contact.enabled && !contact.IsValid(error)) return false;
  for (std::size_t k = 0; k < speed_schedule.size(); ++k) {
    const SpeedPoint& p = speed_schedule[k];
    if (!(std::isfinite(p.time_s) && std::isfinite(p.speed_rad_s) && p.speed_rad_s > 0))
      return fail("speed_schedule[" + std::to_string(k) + "]: speeds must be > 0");
    if (k > 0 && !(p.time_s > speed_schedule[k - 1].time_s))
      return fail("speed_schedule[" + std::to_string(k) + "]: times must increase");
  }
  if (record_every_samples < 1) return fail("record_every_samples must be >= 1");
  return true;
}

SimulatedLoop MakeSimulatedLoop(const ForcedLoop& loop, const control::AmbFeedback& feedback,
                                double reference_speed_rad_s) {
  DESIGN_THROW_UNLESS(reference_speed_rad_s > 0, "simulation: the speed must be > 0");
  SimulatedLoop out;
  out.system = loop.system;
  out.ports = loop.ports;
  out.forcing = loop.forcing;
  out.ambs = feedback.ambs;
  out.reference_speed_rad_s = reference_speed_rad_s;
  return out;
}

SimulatedLoop MakeRunUpLoop(const NcvAmbDriveline& driveline, const control::AmbFeedback& feedback,
                            const Eigen::VectorXcd& imbalance_force_at_reference,
                            double reference_speed_rad_s) {
  DESIGN_THROW_UNLESS(reference_speed_rad_s > 1, "run-up loop: the reference speed must be > 1");
  const int nq = driveline.num_modes();
  control::ClosedLoopPorts ports;
  ports.disturbance_forces = Eigen::MatrixXd::Identity(nq, nq);
  const control::ClosedLoop mid =
      control::AssembleClosedLoop(driveline.NominalPlant(reference_speed_rad_s), feedback, ports);
  const control::ClosedLoop lo = control::AssembleClosedLoop(
      driveline.NominalPlant(reference_speed_rad_s - 1.0), feedback, ports);
  const control::ClosedLoop hi = control::AssembleClosedLoop(
      driveline.NominalPlant(reference_speed_rad_s + 1.0), feedback, ports);
  const double curvature = (hi.A - 2 * mid.A + lo.A).cwiseAbs().maxCoeff();
  DESIGN_THROW_UNLESS(curvature <= 1e-9 * mid.A.cwiseAbs().maxCoeff() &&
                          (hi.E - mid.E).cwiseAbs().maxCoeff() == 0.0,
                      "run-up loop: the nominal loop is not affine in the speed");
  SimulatedLoop out;
  out.system.period_s = kPi / reference_speed_rad_s;
  out.system.A.mean = mid.A;
  floquet::FourierMatrix e;
  e.mean = mid.E;
  out.system.E = e;
  out.ports = mid;
  DESIGN_THROW_UNLESS(
      imbalance_force_at_reference.size() == 0 || imbalance_force_at_reference.size() == nq,
      "run-up loop: the imbalance force has the wrong size");
  out.forcing = Eigen::MatrixXcd::Zero(mid.A.rows(), 2);
  if (imbalance_force_at_reference.size() > 0)
    out.forcing.col(1) =
        mid.B_d.cast<std::complex<double>>() * (0.5 * imbalance_force_at_reference);
  out.ambs = feedback.ambs;
  out.reference_speed_rad_s = reference_speed_rad_s;
  out.state_matrix_per_speed = 0.5 * (hi.A - lo.A);
  return out;
}

Eigen::VectorXd PeriodicOrbitStart(const SimulatedLoop& loop, int balance_harmonics) {
  DESIGN_THROW_UNLESS(balance_harmonics >= static_cast<int>(loop.forcing.cols()) - 1,
                      "orbit start: the truncation must hold the forcing's harmonics");
  harmonic::HarmonicBalance hb({balance_harmonics, 2});
  const harmonic::FactorizationStatus status = hb.Factorize(loop.system);
  DESIGN_THROW_UNLESS(status.ok, "orbit start: " + status.message);
  const Eigen::MatrixXcd x = hb.Solve(loop.forcing);
  return harmonic::EvaluateSeries(x, loop.reference_speed_rad_s, 0.0);
}

double SampledFeedbackSpectralRadius(const SimulatedLoop& loop, double sample_period_s) {
  DESIGN_THROW_UNLESS(sample_period_s > 0, "sampled feedback: T_s must be > 0");
  const control::ClosedLoop& p = loop.ports;
  const int n = loop.system.num_states(), na = p.layout.num_axes;
  const Eigen::MatrixXd e0 = loop.system.E ? loop.system.E->mean : Eigen::MatrixXd::Identity(n, n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(e0);
  // exp of [F, E⁻¹B_u; 0, 0] T_s holds e^{FT_s} and Γ.
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + na, n + na);
  aug.topLeftCorner(n, n) = lu.solve(loop.system.A.mean - p.B_u * p.C_c);
  aug.topRightCorner(n, na) = lu.solve(p.B_u);
  Eigen::MatrixXd ex(n + na, n + na);
  floquet::ExpmWorkspace ws(n + na);
  floquet::Expm(sample_period_s * aug, &ws, ex);
  const Eigen::MatrixXd phi = ex.topLeftCorner(n, n) + ex.topRightCorner(n, na) * p.C_c;
  return phi.eigenvalues().cwiseAbs().maxCoeff();
}

Eigen::MatrixXd ZeroOrderHoldMap(int num_axes, int num_harmonics, double speed_rad_s,
                                 double sample_period_s) {
  DESIGN_THROW_UNLESS(num_axes >= 1 && num_harmonics >= 0 && sample_period_s > 0,
                      "zero-order hold map: needs axes >= 1, harmonics >= 0, T_s > 0");
  const int na = num_axes;
  Eigen::MatrixXd z =
      Eigen::MatrixXd::Identity((2 * num_harmonics + 1) * na, (2 * num_harmonics + 1) * na);
  for (int k = 1; k <= num_harmonics; ++k) {
    const double phi = 0.5 * k * speed_rad_s * sample_period_s;
    const double droop = std::sin(phi) / phi;
    // Phasor P = u_c − i u_s times droop·e^{−iφ} = a + ib: u_c' = a u_c + b u_s,
    // u_s' = a u_s − b u_c.
    const double a = droop * std::cos(phi), b = -droop * std::sin(phi);
    const int sr = (2 * k - 1) * na, cr = 2 * k * na;
    for (int j = 0; j < na; ++j) {
      z(sr + j, sr + j) = a;
      z(sr + j, cr + j) = -b;
      z(cr + j, sr + j) = b;
      z(cr + j, cr + j) = a;
    }
  }
  return z;
}

HarmonicResponse WithZeroOrderHold(const HarmonicResponse& response, double sample_period_s) {
  HarmonicResponse out = response;
  if (response.T_yu.size() == 0) return out;
  const Eigen::MatrixXd z = ZeroOrderHoldMap(response.num_axes, response.num_harmonics,
                                             response.point.speed_rad_s, sample_period_s);
  out.T_yu = response.T_yu * z;
  out.T_iu = response.T_iu * z;
  // The AMB force k_x x_b + k_i i and the coil-plane displacement follow the same held input.
  if (response.T_fu.size() > 0) out.T_fu = response.T_fu * z;
  if (response.T_xu.size() > 0) out.T_xu = response.T_xu * z;
  return out;
}

namespace {

constexpr double kTwoPi = 2 * kPi;

// Spectral radius of a square matrix (0 for an empty one).
double SpectralRadius(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  return m.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

// The prepared pieces of the equations and of the ETDRK4 step.
struct AvcSimulation::Impl {
  int n{0}, nq{0}, na{0};
  // E differs from the identity only in rows/columns `s` (the q̇ block of diag(I, M, I)).
  std::vector<int> s;
  bool block_descriptor{true};
  Eigen::MatrixXd e_mean_s;                       // E_0 on s × s (or full)
  std::vector<int> e_orders;                      // in units of 2θ
  std::vector<Eigen::MatrixXd> e_sin_s, e_cos_s;  // on s × s (or full)
  Eigen::MatrixXd a_mean;
  std::vector<int> a_orders;
  std::vector<Eigen::MatrixXd> a_sin, a_cos;
  Eigen::MatrixXd L;  // E_0⁻¹ A_0
  // ETDRK4 with step h: φ_0(hL/2), φ_1(hL/2), φ_0(hL) and the three weights.
  Eigen::MatrixXd e2, p2, e1, w1, w2, w3;
  double h{0.0};
  std::vector<Eigen::MatrixXd> actuator;  // 2 × nq per AMB
  std::vector<double> gap, current_limit;
  long total_samples{0};
  long start_sample{0}, update_samples{1}, window_samples{1};
};

namespace {

// Per-call scratch of the equations.
struct Scratch {
  Eigen::VectorXd rhs, g, v, i, rs;
  Eigen::MatrixXd e;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
};

}  // namespace

AvcSimulation::~AvcSimulation() = default;
AvcSimulation::AvcSimulation(AvcSimulation&&) noexcept = default;

AvcSimulation::AvcSimulation(SimulatedLoop loop, const AvcSimulationOptions& options,
                             Eigen::MatrixXd estimate_T_yu, int num_harmonics)
    : AvcSimulation(std::move(loop), options, {0.0}, {std::move(estimate_T_yu)}, num_harmonics) {}

AvcSimulation::AvcSimulation(SimulatedLoop loop, const AvcSimulationOptions& options,
                             std::vector<double> estimate_speeds_rad_s,
                             std::vector<Eigen::MatrixXd> estimates, int num_harmonics)
    : loop_(std::move(loop)),
      options_(options),
      estimate_speeds_(std::move(estimate_speeds_rad_s)),
      estimates_(std::move(estimates)),
      num_harmonics_(num_harmonics),
      impl_(std::make_unique<Impl>()) {
  DESIGN_THROW_UNLESS(!estimates_.empty() && estimates_.size() == estimate_speeds_.size(),
                      "simulation: one speed per estimate, and at least one estimate");
  for (std::size_t k = 1; k < estimate_speeds_.size(); ++k)
    DESIGN_THROW_UNLESS(estimate_speeds_[k] > estimate_speeds_[k - 1],
                        "simulation: the estimate speeds must increase");
  std::string why;
  DESIGN_THROW_UNLESS(options_.IsValid(&why), "simulation options: " + why);
  DESIGN_THROW_UNLESS(loop_.system.IsValid(&why), "simulation loop: " + why);
  DESIGN_THROW_UNLESS(loop_.reference_speed_rad_s > 0, "simulation: the speed must be > 0");
  DESIGN_THROW_UNLESS(num_harmonics_ >= 1, "simulation: n_h must be >= 1");
  Impl& m = *impl_;
  const control::ClosedLoop& p = loop_.ports;
  m.n = loop_.system.num_states();
  m.nq = p.layout.num_dofs;
  m.na = p.layout.num_axes;
  DESIGN_THROW_UNLESS(p.B_u.rows() == m.n && p.C_y.cols() == m.n && p.B_d.cols() == m.nq &&
                          static_cast<int>(loop_.ambs.size()) * 2 == m.na &&
                          loop_.forcing.rows() == m.n,
                      "simulation: the loop's ports do not match its state");
  const int size = (2 * num_harmonics_ + 1) * m.na;
  for (const Eigen::VectorXd& u : options_.prescribed_inputs)
    DESIGN_THROW_UNLESS(u.size() == size, "simulation: a prescribed input must have " +
                                              std::to_string(size) + " entries");
  for (Eigen::MatrixXd& e : estimates_) {
    if (!options_.prescribed_inputs.empty() && e.size() == 0) e = Eigen::MatrixXd::Zero(size, size);
    DESIGN_THROW_UNLESS(!options_.avc || (e.rows() == size && e.cols() == size),
                        "simulation: the estimate T-hat must be " + std::to_string(size) +
                            " square for n_h = " + std::to_string(num_harmonics_));
  }
  const bool schedule = !options_.speed_schedule.empty();
  const bool periodic =
      !loop_.system.A.IsConstant() || (loop_.system.E && !loop_.system.E->IsConstant());
  DESIGN_THROW_UNLESS(!schedule || (!periodic && loop_.state_matrix_per_speed.rows() == m.n),
                      "simulation: a speed schedule needs a loop without periodic terms and "
                      "with dA/dOmega (MakeRunUpLoop); the NCV terms of a misaligned loop "
                      "change with speed");
  DESIGN_THROW_UNLESS(!schedule || loop_.forcing.cols() <= 2,
                      "simulation: a speed schedule takes the imbalance only (no NCV forcing)");

  // The descriptor's structure.
  const Eigen::MatrixXd e0 =
      loop_.system.E ? loop_.system.E->mean : Eigen::MatrixXd::Identity(m.n, m.n);
  std::vector<bool> in_s(m.n, false);
  auto mark = [&](const Eigen::MatrixXd& e, bool identity) {
    for (int r = 0; r < m.n; ++r)
      for (int c = 0; c < m.n; ++c)
        if (e(r, c) != ((identity && r == c) ? 1.0 : 0.0)) in_s[r] = in_s[c] = true;
  };
  mark(e0, true);
  if (loop_.system.E) {
    for (const floquet::MatrixHarmonic& h : loop_.system.E->harmonics) {
      if (h.sine.size()) mark(h.sine, false);
      if (h.cosine.size()) mark(h.cosine, false);
    }
  }
  for (int r = 0; r < m.n; ++r)
    if (in_s[r]) m.s.push_back(r);
  auto block = [&](const Eigen::MatrixXd& e) {
    Eigen::MatrixXd out(m.s.size(), m.s.size());
    for (std::size_t r = 0; r < m.s.size(); ++r)
      for (std::size_t c = 0; c < m.s.size(); ++c) out(r, c) = e(m.s[r], m.s[c]);
    return out;
  };
  m.e_mean_s = block(e0);
  if (loop_.system.E) {
    for (const floquet::MatrixHarmonic& h : loop_.system.E->harmonics) {
      m.e_orders.push_back(h.order);
      m.e_sin_s.push_back(h.sine.size() ? block(h.sine)
                                        : Eigen::MatrixXd::Zero(m.s.size(), m.s.size()));
      m.e_cos_s.push_back(h.cosine.size() ? block(h.cosine)
                                          : Eigen::MatrixXd::Zero(m.s.size(), m.s.size()));
    }
  }
  m.a_mean = loop_.system.A.mean;
  for (const floquet::MatrixHarmonic& h : loop_.system.A.harmonics) {
    m.a_orders.push_back(h.order);
    m.a_sin.push_back(h.sine.size() ? h.sine : Eigen::MatrixXd::Zero(m.n, m.n));
    m.a_cos.push_back(h.cosine.size() ? h.cosine : Eigen::MatrixXd::Zero(m.n, m.n));
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> e0lu(e0);
  m.L = e0lu.solve(m.a_mean);

  // AMB data.
  for (const control::AmbPlacement& a : loop_.ambs) {
    DESIGN_THROW_UNLESS(a.actuator_rows.rows() == 2 && a.actuator_rows.cols() == m.nq,
                        "simulation: AMB actuator rows do not match the modal coordinates");
    m.actuator.push_back(a.actuator_rows);
    m.gap.push_back(a.amb.backup_gap_m);
    const double limit = control::MaxControlCurrent(a.amb);
    m.current_limit.push_back(limit);
    m.current_limit.push_back(limit);
  }

  // The rate of the explicit part, and the step.
  if (periodic) rate_ += floquet::PreparedSystem(loop_.system).periodic_part_norm_bound();
  // N varies in time at the loop's harmonics (2 k Ω) and the forcing's (k Ω): resolve the
  // fastest of them as well.
  int top_order = static_cast<int>(loop_.forcing.cols()) - 1;
  for (const floquet::MatrixHarmonic& h : loop_.system.A.harmonics)
    top_order = std::max(top_order, 2 * h.order);
  if (loop_.system.E)
    for (const floquet::MatrixHarmonic& h : loop_.system.E->harmonics)
      top_order = std::max(top_order, 2 * h.order);
  double top_speed = loop_.reference_speed_rad_s;
  for (const SpeedPoint& sp : options_.speed_schedule)
    top_speed = std::max(top_speed, sp.speed_rad_s);
  rate_ += top_order * top_speed;
  if (schedule) {
    double dmax = 0.0;
    for (const SpeedPoint& sp : options_.speed_schedule)
      dmax = std::max(dmax, std::abs(sp.speed_rad_s - loop_.reference_speed_rad_s));
    rate_ += dmax * SpectralRadius(e0lu.solve(loop_.state_matrix_per_speed));
  }
  if (options_.saturation)
    rate_ += SpectralRadius(e0lu.solve(Eigen::MatrixXd(p.B_d * p.Q_amb * p.C_i)));
  if (options_.sampled_feedback)
    rate_ += SpectralRadius(e0lu.solve(Eigen::MatrixXd(p.B_u * p.C_c)));
  if (options_.contact.enabled) {
    // T M_0⁻¹ Tᵀ from the velocity rows of E_0⁻¹ B_d.
    const Eigen::MatrixXd minv = e0lu.solve(p.B_d).middleRows(m.nq, m.nq);
    double lmax = 0.0;
    for (const Eigen::MatrixXd& t : m.actuator)
      lmax = std::max(lmax, SpectralRadius(t * minv * t.transpose()));
    rate_ +=
        std::sqrt(options_.contact.stiffness_N_m * lmax) + options_.contact.damping_N_s_m * lmax;
  }
  const double ts = 1.0 / options_.sample_rate_Hz;
  steps_ = options_.steps_per_sample > 0
               ? options_.steps_per_sample
               : std::max(1, static_cast<int>(std::ceil(ts * rate_ / options_.step_factor)));
  m.h = ts / steps_;
  const floquet::PhiFunctions full = floquet::ComputePhiFunctions(m.h * m.L);
  const floquet::PhiFunctions half = floquet::ComputePhiFunctions(0.5 * m.h * m.L);
  m.e2 = half.phi[0];
  m.p2 = 0.5 * m.h * half.phi[1];
  m.e1 = full.phi[0];
  m.w1 = m.h * (full.phi[1] - 3 * full.phi[2] + 4 * full.phi[3]);
  m.w2 = m.h * 2 * (full.phi[2] - 2 * full.phi[3]);
  m.w3 = m.h * (4 * full.phi[3] - full.phi[2]);

  // Sampling schedule.
  m.total_samples = std::lround(options_.duration_s * options_.sample_rate_Hz);
  m.start_sample = std::lround(options_.avc_start_s * options_.sample_rate_Hz);
  m.update_samples = std::max(1L, std::lround(options_.update_period_s * options_.sample_rate_Hz));
  const double rev_s = kTwoPi / Speed(options_.avc_start_s);
  revolutions_ = options_.estimator_revolutions > 0
                     ? options_.estimator_revolutions
                     : std::max(1, static_cast<int>(0.5 * options_.update_period_s / rev_s));
  m.window_samples = std::lround(revolutions_ * rev_s * options_.sample_rate_Hz);
  DESIGN_THROW_UNLESS(m.window_samples >= 1 && m.window_samples <= m.update_samples,
                      "simulation: the estimator window (" + std::to_string(revolutions_) +
                          " revolutions) must fit in the update period");
}

int AvcSimulation::num_states() const { return impl_->n; }
int AvcSimulation::num_axes() const { return impl_->na; }
double AvcSimulation::step_s() const { return impl_->h; }
double AvcSimulation::estimator_window_s() const {
  return impl_->window_samples / options_.sample_rate_Hz;
}

double AvcSimulation::Speed(double t_s) const {
  const std::vector<SpeedPoint>& s = options_.speed_schedule;
  if (s.empty()) return loop_.reference_speed_rad_s;
  if (t_s <= s.front().time_s) return s.front().speed_rad_s;
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (t_s <= s[k].time_s) {
      const double f = (t_s - s[k - 1].time_s) / (s[k].time_s - s[k - 1].time_s);
      return s[k - 1].speed_rad_s + f * (s[k].speed_rad_s - s[k - 1].speed_rad_s);
    }
  }
  return s.back().speed_rad_s;
}

namespace {

// θ(t) = ∫_0^t Ω: exact for the piecewise-linear schedule.
double AngleAt(const AvcSimulation& sim, double t) {
  const std::vector<SpeedPoint>& s = sim.options().speed_schedule;
  if (s.empty()) return sim.loop().reference_speed_rad_s * t;
  double angle = 0.0, from = 0.0;
  auto add = [&](double a, double b) {  // ∫_a^b Ω, Ω linear on [a, b]
    if (b > a) angle += 0.5 * (sim.Speed(a) + sim.Speed(b)) * (b - a);
  };
  for (const SpeedPoint& p : s) {
    if (p.time_s <= from) continue;
    const double to = std::min(t, p.time_s);
    add(from, to);
    from = to;
    if (from >= t) return angle;
  }
  add(from, t);
  return angle;
}

}  // namespace

Eigen::Vector2d AvcSimulation::ContactForce(int amb, const Eigen::Vector2d& d,
                                            const Eigen::Vector2d& dv, double speed) const {
  const BackupBearingContact& c = options_.contact;
  const double r = d.norm();
  const double depth = r - impl_->gap[amb];
  if (!c.enabled || depth <= 0) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d nrm = d / r;
  const Eigen::Vector2d tan(-nrm(1), nrm(0));  // x̂ × n̂: the direction of positive spin
  const double fn = std::max(0.0, c.stiffness_N_m * depth + c.damping_N_s_m * dv.dot(nrm));
  const double slip = dv.dot(tan) + speed * c.journal_radius_m;
  return -fn * nrm - c.friction_coefficient * fn * std::tanh(slip / c.slip_velocity_m_s) * tan;
}

namespace {

void Evaluate(const AvcSimulation& sim, const AvcSimulation::Impl& m, double t, double angle,
              const Eigen::VectorXd& x, const Eigen::VectorXd& u, const Eigen::VectorXd& held,
              Scratch* w, Eigen::VectorXd* xdot) {
  const SimulatedLoop& loop = sim.loop();
  const AvcSimulationOptions& o = sim.options();
  const control::ClosedLoop& p = loop.ports;
  const double speed = sim.Speed(t);
  Eigen::VectorXd& rhs = w->rhs;
  rhs.noalias() = m.a_mean * x;
  const double phase = 2 * angle;  // the loop's harmonics are in 2θ (period π/Ω)
  for (std::size_t k = 0; k < m.a_orders.size(); ++k) {
    rhs.noalias() += std::sin(m.a_orders[k] * phase) * (m.a_sin[k] * x);
    rhs.noalias() += std::cos(m.a_orders[k] * phase) * (m.a_cos[k] * x);
  }
  if (loop.state_matrix_per_speed.size() > 0 && !o.speed_schedule.empty())
    rhs.noalias() += (speed - loop.reference_speed_rad_s) * (loop.state_matrix_per_speed * x);
  for (int k = 0; k < loop.forcing.cols(); ++k) {
    double scale = k == 0 ? 1.0 : 2.0;
    if (k == 1 && !o.speed_schedule.empty() && loop.imbalance_scales_with_speed)
      scale *= (speed / loop.reference_speed_rad_s) * (speed / loop.reference_speed_rad_s);
    const std::complex<double> e = std::polar(scale, k * angle);
    rhs += (loop.forcing.col(k) * e).real();
  }
  w->v = u;
  if (o.sampled_feedback) w->v += held - p.C_c * x;
  rhs.noalias() += p.B_u * w->v;
  w->g.setZero(m.nq);
  if (o.saturation) {
    w->i.noalias() = p.C_i * x + p.D_iu * w->v;
    w->rs = w->i;
    for (int a = 0; a < m.na; ++a)
      w->rs(a) = std::clamp(w->i(a), -m.current_limit[a], m.current_limit[a]) - w->i(a);
    if (w->rs.cwiseAbs().maxCoeff() > 0) w->g.noalias() += p.Q_amb * w->rs;
  }
  if (o.contact.enabled) {
    for (std::size_t k = 0; k < m.actuator.size(); ++k) {
      const Eigen::Vector2d d = m.actuator[k] * x.head(m.nq);
      if (d.norm() <= m.gap[k]) continue;
      const Eigen::Vector2d dv = m.actuator[k] * x.segment(m.nq, m.nq);
      w->g.noalias() +=
          m.actuator[k].transpose() * sim.ContactForce(static_cast<int>(k), d, dv, speed);
    }
  }
  rhs.noalias() += p.B_d * w->g;
  *xdot = rhs;
  // E(θ) ẋ = rhs: only the block s of E differs from the identity.
  const int ns = static_cast<int>(m.s.size());
  if (ns == 0) return;
  w->e = m.e_mean_s;
  for (std::size_t k = 0; k < m.e_orders.size(); ++k) {
    w->e += std::sin(m.e_orders[k] * phase) * m.e_sin_s[k];
    w->e += std::cos(m.e_orders[k] * phase) * m.e_cos_s[k];
  }
  Eigen::VectorXd b(ns);
  for (int r = 0; r < ns; ++r) b(r) = rhs(m.s[r]);
  // Any off-identity entry put both its row and its column in s, so E = blockdiag(E_ss, I).
  w->lu.compute(w->e);
  const Eigen::VectorXd sol = w->lu.solve(b);
  for (int r = 0; r < ns; ++r) (*xdot)(m.s[r]) = sol(r);
}

}  // namespace

void AvcSimulation::Derivative(double t_s, double angle_rad, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& u, const Eigen::VectorXd& held_command,
                               Eigen::VectorXd* xdot) const {
  Scratch w;
  Evaluate(*this, *impl_, t_s, angle_rad, x, u, held_command, &w, xdot);
}

AvcSimulationState AvcSimulation::InitialState() const {
  AvcSimulationState s;
  s.x = Eigen::VectorXd::Zero(impl_->n);
  s.U = Eigen::VectorXd::Zero((2 * num_harmonics_ + 1) * impl_->na);
  s.estimator_sums = Eigen::MatrixXd::Zero(impl_->na, 2 * num_harmonics_ + 1);
  s.revolution_sums = Eigen::MatrixXd::Zero(impl_->na, 5);
  std::mt19937_64 engine(options_.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::ostringstream os;
  os << engine << ' ' << normal;
  s.noise_state = os.str();
  return s;
}

namespace {

Eigen::VectorXd Synthesize(const Eigen::VectorXd& U, int na, int nh, double angle) {
  Eigen::VectorXd u = U.head(na);
  for (int k = 1; k <= nh; ++k) {
    u += std::sin(k * angle) * U.segment((2 * k - 1) * na, na) +
         std::cos(k * angle) * U.segment(2 * k * na, na);
  }
  return u;
}

void CloseRevolution(AvcSimulationState* s, double t, double speed, int na) {
  if (s->revolution_samples == 0) return;
  RevolutionSummary r;
  r.end_time_s = t;
  r.speed_rad_s = speed;
  const double n = static_cast<double>(s->revolution_samples);
  r.rms_displacement_m = (s->revolution_sums.col(0).head(na) / n).cwiseSqrt();
  r.peak_displacement_m = s->revolution_sums.col(1).head(na);
  r.rms_current_A = (s->revolution_sums.col(2).head(na) / n).cwiseSqrt();
  r.peak_current_A = s->revolution_sums.col(3).head(na);
  r.peak_radius_m = s->revolution_sums.col(4).head(na / 2);
  r.saturated_samples = s->revolution_saturated;
  r.contact_samples = s->revolution_contact;
  s->revolutions.push_back(std::move(r));
  s->revolution_sums.setZero();
  s->revolution_samples = 0;
  s->revolution_saturated = s->revolution_contact = 0;
}

}  // namespace

bool AdvanceAvcSimulation(const AvcSimulation& sim, AvcSimulationState* state, long max_samples,
                          const std::function<bool(const AvcSimulationState&)>& progress) {
  const AvcSimulation::Impl& m = *sim.impl_;
  const AvcSimulationOptions& o = sim.options();
  const control::ClosedLoop& p = sim.loop().ports;
  const int na = m.na, nh = sim.num_harmonics(), nq = m.nq;
  DESIGN_THROW_UNLESS(state->x.size() == m.n && state->U.size() == (2 * nh + 1) * na &&
                          state->estimator_sums.rows() == na &&
                          state->estimator_sums.cols() == 2 * nh + 1,
                      "simulation: the state does not belong to this simulation");
  if (state->finished) return true;
  const double ts = 1.0 / o.sample_rate_Hz;
  HarmonicCoefficientEstimator estimator(na, nh);
  estimator.Restore(state->estimator_sums, state->estimator_samples, state->estimator_angle_rad);
  std::mt19937_64 engine;
  std::normal_distribution<double> normal;
  {
    std::istringstream is(state->noise_state);
    is >> engine >> normal;
  }
  Scratch w;
  Eigen::VectorXd n0(m.n), na_(m.n), nb(m.n), nc(m.n), a(m.n), b(m.n), c(m.n), xdot(m.n);
  Eigen::VectorXd sat_i(na);
  const long end =
      max_samples < 0 ? m.total_samples : std::min(m.total_samples, state->sample + max_samples);
  // The estimator's sums and the noise generator into the state (a complete checkpoint).
  auto save = [&] {
    state->estimator_sums = estimator.sums();
    state->estimator_samples = estimator.samples();
    state->estimator_angle_rad = estimator.swept_angle_rad();
    std::ostringstream os;
    os << engine << ' ' << normal;
    state->noise_state = os.str();
  };
  auto nonlinear = [&](double t, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                       const Eigen::VectorXd& held, Eigen::VectorXd* out) {
    Evaluate(sim, m, t, AngleAt(sim, t), x, u, held, &w, &xdot);
    out->noalias() = xdot - m.L * x;
  };
  while (state->sample < end) {
    const long k = state->sample;
    const double t = k * ts;
    const double angle = AngleAt(sim, t);
    const double speed = sim.Speed(t);
    state->angle_rad = angle;
    // The MHAVC update at its instants, from the window that just closed.
    if (o.avc && k >= m.start_sample && (k - m.start_sample) % m.update_samples == 0) {
      AvcUpdateRecord r;
      r.time_s = t;
      r.input = state->U;
      r.measured = estimator.Estimate();
      const std::size_t i = static_cast<std::size_t>(state->updates_done);
      if (o.prescribed_inputs.empty()) {
        std::size_t nearest = 0;
        for (std::size_t e = 1; e < sim.estimate_speeds_.size(); ++e)
          if (std::abs(sim.estimate_speeds_[e] - speed) <
              std::abs(sim.estimate_speeds_[nearest] - speed))
            nearest = e;
        r.next = AvcUpdate(sim.estimates_[nearest], o.weights, state->U, r.measured);
      } else {
        r.next = o.prescribed_inputs[std::min(i, o.prescribed_inputs.size() - 1)];
      }
      state->U = r.next;
      state->updates.push_back(std::move(r));
      ++state->updates_done;
      estimator.Reset();
    }
    const Eigen::VectorXd u =
        o.avc ? Synthesize(state->U, na, nh, angle) : Eigen::VectorXd::Zero(na);
    const Eigen::VectorXd held = p.C_c * state->x;
    const Eigen::VectorXd y = p.C_y * state->x;
    // The current applied at the sample (the held command equals c here).
    sat_i = p.C_i * state->x + p.D_iu * u;
    bool saturated = false;
    if (o.saturation) {
      for (int j = 0; j < na; ++j) {
        if (std::abs(sat_i(j)) > m.current_limit[j]) saturated = true;
        sat_i(j) = std::clamp(sat_i(j), -m.current_limit[j], m.current_limit[j]);
      }
    }
    // The estimator's window: the last window_samples before the next update.
    if (o.avc) {
      const long next_update =
          k < m.start_sample
              ? m.start_sample
              : m.start_sample + ((k - m.start_sample) / m.update_samples + 1) * m.update_samples;
      if (k >= next_update - m.window_samples) {
        Eigen::VectorXd measured = y;
        if (o.noise_std_m > 0)
          for (int j = 0; j < na; ++j) measured(j) += o.noise_std_m * normal(engine);
        estimator.Add(measured, angle, speed * ts);
      }
    }
    // Revolutions.
    const long rev = static_cast<long>(std::floor(angle / (2 * kPi)));
    if (rev > state->revolution) {
      CloseRevolution(state, t, speed, na);
      state->revolution = rev;
    }
    bool contact = false;
    for (int j = 0; j < na; ++j) {
      state->revolution_sums(j, 0) += y(j) * y(j);
      state->revolution_sums(j, 1) = std::max(state->revolution_sums(j, 1), std::abs(y(j)));
      state->revolution_sums(j, 2) += sat_i(j) * sat_i(j);
      state->revolution_sums(j, 3) = std::max(state->revolution_sums(j, 3), std::abs(sat_i(j)));
    }
    Eigen::VectorXd orbit(na);
    for (std::size_t j = 0; j < m.actuator.size(); ++j) {
      const Eigen::Vector2d d = m.actuator[j] * state->x.head(nq);
      orbit.segment<2>(2 * j) = d;
      state->revolution_sums(j, 4) = std::max(state->revolution_sums(j, 4), d.norm());
      if (d.norm() > m.gap[j]) contact = true;
    }
    ++state->revolution_samples;
    state->revolution_saturated += saturated ? 1 : 0;
    state->revolution_contact += contact ? 1 : 0;
    if (k % o.record_every_samples == 0) {
      state->history.time_s.push_back(t);
      state->history.speed_rad_s.push_back(speed);
      state->history.displacement_m.push_back(y);
      state->history.current_A.push_back(sat_i);
      state->history.avc_input_A.push_back(u);
      state->history.orbit_m.push_back(orbit);
    }
    // Integrate to the next sample with u and the command held (ETDRK4 steps).
    Eigen::VectorXd& x = state->x;
    for (int step = 0; step < sim.steps_per_sample(); ++step) {
      const double t0 = t + step * m.h;
      nonlinear(t0, x, u, held, &n0);
      a.noalias() = m.e2 * x + m.p2 * n0;
      nonlinear(t0 + 0.5 * m.h, a, u, held, &na_);
      b.noalias() = m.e2 * x + m.p2 * na_;
      nonlinear(t0 + 0.5 * m.h, b, u, held, &nb);
      c.noalias() = m.e2 * a + m.p2 * (2 * nb - n0);
      nonlinear(t0 + m.h, c, u, held, &nc);
      Eigen::VectorXd next = m.e1 * x;
      next.noalias() += m.w1 * n0 + m.w2 * (na_ + nb) + m.w3 * nc;
      x = next;
    }
    DESIGN_THROW_UNLESS(x.allFinite(), "simulation: the state is no longer finite at t = " +
                                           std::to_string(t) + " s (the loop diverged)");
    ++state->sample;
    if (state->sample == m.total_samples) {
      CloseRevolution(state, state->sample * ts, sim.Speed(state->sample * ts), na);
      state->finished = true;
    }
    if (progress && state->sample % 1000 == 0) {
      save();
      if (!progress(*state)) break;
    }
  }
  save();
  return state->finished;
}

// ---- checkpoints ------------------------------------------------------------------------------

namespace {

constexpr char kMagic[] = "design-avc-simulation-state-1";

class Writer {
 public:
  template <class T>
  void Pod(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void Str(const std::string& s) {
    Pod<std::uint64_t>(s.size());
    out_ += s;
  }
  void Vec(const Eigen::VectorXd& v) {
    Pod<std::int64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), sizeof(double) * v.size());
  }
  void Mat(const Eigen::MatrixXd& v) {
    Pod<std::int64_t>(v.rows());
    Pod<std::int64_t>(v.cols());
    out_.append(reinterpret_cast<const char*>(v.data()), sizeof(double) * v.size());
  }
  void Vecs(const std::vector<Eigen::VectorXd>& v) {
    Pod<std::uint64_t>(v.size());
    for (const Eigen::VectorXd& e : v) Vec(e);
  }
  void Doubles(const std::vector<double>& v) {
    Pod<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), sizeof(double) * v.size());
  }
  std::string out_;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <class T>
  T Pod() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string Str() {
    const auto n = Pod<std::uint64_t>();
    Need(n);
    std::string s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  Eigen::VectorXd Vec() {
    const auto n = Pod<std::int64_t>();
    DESIGN_THROW_UNLESS(n >= 0, "simulation checkpoint: corrupt");
    Need(sizeof(double) * n);
    Eigen::VectorXd v(n);
    std::memcpy(v.data(), in_.data() + pos_, sizeof(double) * n);
    pos_ += sizeof(double) * n;
    return v;
  }
  Eigen::MatrixXd Mat() {
    const auto r = Pod<std::int64_t>(), c = Pod<std::int64_t>();
    DESIGN_THROW_UNLESS(r >= 0 && c >= 0, "simulation checkpoint: corrupt");
    Need(sizeof(double) * r * c);
    Eigen::MatrixXd v(r, c);
    std::memcpy(v.data(), in_.data() + pos_, sizeof(double) * r * c);
    pos_ += sizeof(double) * r * c;
    return v;
  }
  std::vector<Eigen::VectorXd> Vecs() {
    const auto n = Pod<std::uint64_t>();
    std::vector<Eigen::VectorXd> v;
    for (std::uint64_t k = 0; k < n; ++k) v.push_back(Vec());
    return v;
  }
  std::vector<double> Doubles() {
    const auto n = Pod<std::uint64_t>();
    Need(sizeof(double) * n);
    std::vector<double> v(n);
    std::memcpy(v.data(), in_.data() + pos_, sizeof(double) * n);
    pos_ += sizeof(double) * n;
    return v;
  }
  bool AtEnd() const { return pos_ == in_.size(); }

 private:
  void Need(std::size_t n) const {
    DESIGN_THROW_UNLESS(pos_ + n <= in_.size(), "simulation checkpoint: truncated file");
  }
  const std::string& in_;
  std::size_t pos_{0};
};

}  // namespace

std::string SerializeAvcSimulationState(const AvcSimulationState& s) {
  Writer w;
  w.Str(kMagic);
  w.Pod(s.sample);
  w.Pod(s.angle_rad);
  w.Vec(s.x);
  w.Vec(s.U);
  w.Pod(s.updates_done);
  w.Mat(s.estimator_sums);
  w.Pod(s.estimator_samples);
  w.Pod(s.estimator_angle_rad);
  w.Str(s.noise_state);
  w.Pod(s.revolution);
  w.Mat(s.revolution_sums);
  w.Pod(s.revolution_samples);
  w.Pod(s.revolution_saturated);
  w.Pod(s.revolution_contact);
  w.Doubles(s.history.time_s);
  w.Doubles(s.history.speed_rad_s);
  w.Vecs(s.history.displacement_m);
  w.Vecs(s.history.current_A);
  w.Vecs(s.history.avc_input_A);
  w.Vecs(s.history.orbit_m);
  w.Pod<std::uint64_t>(s.updates.size());
  for (const AvcUpdateRecord& r : s.updates) {
    w.Pod(r.time_s);
    w.Vec(r.input);
    w.Vec(r.measured);
    w.Vec(r.next);
  }
  w.Pod<std::uint64_t>(s.revolutions.size());
  for (const RevolutionSummary& r : s.revolutions) {
    w.Pod(r.end_time_s);
    w.Pod(r.speed_rad_s);
    w.Vec(r.rms_displacement_m);
    w.Vec(r.peak_displacement_m);
    w.Vec(r.rms_current_A);
    w.Vec(r.peak_current_A);
    w.Vec(r.peak_radius_m);
    w.Pod(r.saturated_samples);
    w.Pod(r.contact_samples);
  }
  w.Pod(s.finished);
  return w.out_;
}

AvcSimulationState DeserializeAvcSimulationState(const std::string& bytes) {
  Reader r(bytes);
  DESIGN_THROW_UNLESS(r.Str() == kMagic, "simulation checkpoint: not a checkpoint of this format");
  AvcSimulationState s;
  s.sample = r.Pod<long>();
  s.angle_rad = r.Pod<double>();
  s.x = r.Vec();
  s.U = r.Vec();
  s.updates_done = r.Pod<int>();
  s.estimator_sums = r.Mat();
  s.estimator_samples = r.Pod<long>();
  s.estimator_angle_rad = r.Pod<double>();
  s.noise_state = r.Str();
  s.revolution = r.Pod<long>();
  s.revolution_sums = r.Mat();
  s.revolution_samples = r.Pod<long>();
  s.revolution_saturated = r.Pod<int>();
  s.revolution_contact = r.Pod<int>();
  s.history.time_s = r.Doubles();
  s.history.speed_rad_s = r.Doubles();
  s.history.displacement_m = r.Vecs();
  s.history.current_A = r.Vecs();
  s.history.avc_input_A = r.Vecs();
  s.history.orbit_m = r.Vecs();
  const auto nu = r.Pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nu; ++k) {
    AvcUpdateRecord u;
    u.time_s = r.Pod<double>();
    u.input = r.Vec();
    u.measured = r.Vec();
    u.next = r.Vec();
    s.updates.push_back(std::move(u));
  }
  const auto nr = r.Pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nr; ++k) {
    RevolutionSummary v;
    v.end_time_s = r.Pod<double>();
    v.speed_rad_s = r.Pod<double>();
    v.rms_displacement_m = r.Vec();
    v.peak_displacement_m = r.Vec();
    v.rms_current_A = r.Vec();
    v.peak_current_A = r.Vec();
    v.peak_radius_m = r.Vec();
    v.saturated_samples = r.Pod<int>();
    v.contact_samples = r.Pod<int>();
    s.revolutions.push_back(std::move(v));
  }
  s.finished = r.Pod<bool>();
  DESIGN_THROW_UNLESS(r.AtEnd(), "simulation checkpoint: trailing data");
  return s;
}

}  // namespace design::robust
