#include "design/robust/avc_simulation_case.h"

#include <algorithm>
#include <cmath>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::robust {

bool AvcSimulationCase::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(std::isfinite(point.speed_rad_s) && point.speed_rad_s > 0))
    return fail("point.speed_rad_s must be > 0");
  if (num_harmonics < 1) return fail("num_harmonics must be >= 1");
  if (estimate_speeds < 2) return fail("estimate_speeds must be >= 2");
  if (!imbalance.IsValid(error)) return false;
  if (!simulation.IsValid(error)) return false;
  if (!simulation.speed_schedule.empty() &&
      (point.load_torque_N_m != 0 || point.misalignment_v_rad != 0 ||
       point.misalignment_w_rad != 0)) {
    return fail(
        "a speed schedule (run-up) needs an aligned, untorqued driveline: the NCV terms change "
        "with speed");
  }
  if (start_on_orbit && !simulation.speed_schedule.empty())
    return fail("start_on_orbit needs a constant speed");
  return true;
}

PreparedAvcSimulation PrepareAvcSimulation(const NcvAmbDriveline& driveline,
                                           const control::AmbFeedback& feedback,
                                           const AvcSimulationCase& c) {
  std::string why;
  DESIGN_THROW_UNLESS(c.IsValid(&why), "AVC simulation case: " + why);
  PreparedAvcSimulation out;
  const analysis::SynchronousExcitation excitation =
      ReferenceExcitation(driveline.fe_model(), c.imbalance);
  const double speed = c.point.speed_rad_s;
  const Eigen::VectorXcd force = ModalSynchronousForce(driveline, excitation, speed);
  HarmonicResponseOptions ho = c.harmonic;
  ho.num_harmonics = c.num_harmonics;

  // T̂ as the avc study takes it.
  AvcBoxOptions bo;
  bo.harmonic = ho;
  bo.estimate = c.estimate;
  OperatingBox one;
  one.speeds_rad_s = {speed};
  one.torques_N_m = {0.0};
  one.misalignments_rad = {0.0};
  one.temperature_deviations_K = {c.point.temperature_deviation_K};
  const bool run_up = !c.simulation.speed_schedule.empty();
  if (!run_up) {
    out.estimate = EstimateResponses(driveline, feedback, excitation, one, bo).front();
    DESIGN_THROW_UNLESS(!c.simulation.avc || out.estimate.status.ok,
                        "AVC simulation: the loop the estimate comes from has no steady state: " +
                            out.estimate.status.message);
  }
  SimulatedLoop loop;
  if (run_up) {
    loop = MakeRunUpLoop(driveline, feedback, force, speed);
  } else {
    const DrivelinePeriodicPlant plant = driveline.Plant(c.point, driveline.Kinematics(c.point));
    out.actual = ComputeHarmonicResponse(plant, feedback, force, ho);
    DESIGN_THROW_UNLESS(out.actual.status.ok, "AVC simulation: " + out.actual.status.message);
    loop = MakeSimulatedLoop(MakeForcedLoop(plant, feedback, force, ho.misalignment_forcing),
                             feedback, speed);
    if (c.simulation.avc) {
      out.predicted = AnalyzeAvc(WithZeroOrderHold(out.actual, 1 / c.simulation.sample_rate_Hz),
                                 out.estimate, c.simulation.weights);
      out.predicted_continuous = AnalyzeAvc(out.actual, out.estimate, c.simulation.weights);
    }
  }
  out.initial_state =
      c.start_on_orbit ? PeriodicOrbitStart(loop) : Eigen::VectorXd::Zero(loop.system.num_states());
  if (run_up && c.simulation.avc) {
    // T̂ scheduled over the run-up's speeds, as the avc study takes it at each.
    double lo = c.simulation.speed_schedule.front().speed_rad_s, hi = lo;
    for (const SpeedPoint& sp : c.simulation.speed_schedule) {
      lo = std::min(lo, sp.speed_rad_s);
      hi = std::max(hi, sp.speed_rad_s);
    }
    OperatingBox box = one;
    box.speeds_rad_s.clear();
    const int n = hi > lo ? c.estimate_speeds : 1;
    for (int k = 0; k < n; ++k)
      box.speeds_rad_s.push_back(n > 1 ? lo + (hi - lo) * k / (n - 1) : lo);
    const std::vector<HarmonicResponse> r =
        EstimateResponses(driveline, feedback, excitation, box, bo);
    std::vector<Eigen::MatrixXd> t;
    for (const HarmonicResponse& e : r) {
      DESIGN_THROW_UNLESS(e.status.ok, "AVC simulation: no estimate at " +
                                           std::to_string(e.point.speed_rad_s) +
                                           " rad/s: " + e.status.message);
      t.push_back(e.T_yu);
    }
    out.simulation.emplace(std::move(loop), c.simulation, box.speeds_rad_s, std::move(t),
                           c.num_harmonics);
    return out;
  }
  out.simulation.emplace(std::move(loop), c.simulation,
                         c.simulation.avc ? out.estimate.T_yu : Eigen::MatrixXd(), c.num_harmonics);
  return out;
}

SimulatedAvcState SimulateConvergedAvc(const NcvAmbDriveline& driveline,
                                       const control::AmbFeedback& feedback,
                                       const AvcSimulationCase& c, double tolerance) {
  DESIGN_THROW_UNLESS(c.simulation.avc && c.simulation.speed_schedule.empty(),
                      "converged AVC simulation: needs the MHAVC on at a constant speed");
  DESIGN_THROW_UNLESS(std::isfinite(tolerance) && tolerance > 0,
                      "converged AVC simulation: the convergence tolerance must be > 0");
  AvcSimulationCase run = c;
  run.simulation.record_every_samples = 1;  // kept for the final window only (below)
  const PreparedAvcSimulation p = PrepareAvcSimulation(driveline, feedback, run);
  const AvcSimulation& sim = *p.simulation;
  const AvcSimulationOptions& o = sim.options();
  const double fs = o.sample_rate_Hz, ts = 1 / fs;
  const long total = std::lround(o.duration_s * fs);
  const long window = std::lround(sim.estimator_window_s() * fs);
  const long start = std::lround(o.avc_start_s * fs);
  const long period = std::max(1L, std::lround(o.update_period_s * fs));
  // The updates happen at samples start + j period < total (AdvanceAvcSimulation).
  const long updates = total > start ? (total - 1 - start) / period + 1 : 0;
  DESIGN_THROW_UNLESS(updates >= 2,
                      "converged AVC simulation: the run holds " + std::to_string(updates) +
                          " MHAVC updates; at least 2 are needed to judge convergence");
  DESIGN_THROW_UNLESS(start + (updates - 1) * period <= total - window,
                      "converged AVC simulation: the last update must precede the final "
                      "estimator window (duration = start + N update periods)");

  AvcSimulationState s = sim.InitialState();
  s.x = p.initial_state;
  const long first = total - window;
  while (s.sample < first) {
    AdvanceAvcSimulation(sim, &s, std::min(first - s.sample, 20000L));
    s.history = AvcTimeHistory{};
  }
  AdvanceAvcSimulation(sim, &s);

  const int na = sim.num_axes(), nh = sim.num_harmonics();
  const double omega = sim.loop().reference_speed_rad_s;
  // Per AMB: the coil-plane displacement along the control axes and the linearised gains.
  std::vector<Eigen::Matrix2d> rotation;
  std::vector<control::AmbLinearization> gains;
  for (const control::AmbPlacement& a : sim.loop().ambs) {
    rotation.push_back(control::ControlAxisRotation(a.amb.control_axis_angle_rad));
    gains.push_back(a.Gains());
  }
  // The current is C_i x, sampled (x is continuous), plus D_iu u, held over each sample (a
  // staircase): sampling the staircase at the start of each step would miss the hold's half-sample
  // delay, so its coefficients are integrated exactly over each step. y and x_b are sampled.
  const Eigen::MatrixXd& d_iu = sim.loop().ports.D_iu;
  Eigen::VectorXd k_i(na);
  for (std::size_t b = 0; b < gains.size(); ++b)
    k_i.segment<2>(2 * static_cast<int>(b)).setConstant(gains[b].current_gain_N_A);
  HarmonicCoefficientEstimator estimator(4 * na, nh);
  Eigen::MatrixXd held = Eigen::MatrixXd::Zero(na, 2 * nh + 1);  // as the estimator's sums
  Eigen::VectorXd sample(4 * na), staircase(na);
  SimulatedAvcState out;
  const AvcTimeHistory& h = s.history;
  const double step = omega * ts;
  double swept = 0;
  for (std::size_t k = 0; k < h.time_s.size(); ++k) {
    staircase.noalias() = d_iu * h.avc_input_A[k];
    const Eigen::VectorXd continuous = h.current_A[k] - staircase;
    sample.head(na) = h.displacement_m[k];
    sample.segment(na, na) = continuous;
    for (std::size_t b = 0; b < rotation.size(); ++b) {
      const int j = 2 * static_cast<int>(b);
      const Eigen::Vector2d x_b = rotation[b] * h.orbit_m[k].segment<2>(j);
      sample.segment<2>(2 * na + j) = gains[b].position_stiffness_N_m * x_b +
                                      gains[b].current_gain_N_A * continuous.segment<2>(j);
      sample.segment<2>(3 * na + j) = x_b;
    }
    // The angle as the simulation's own (Ω_ref t at a constant speed).
    const double angle = omega * h.time_s[k];
    estimator.Add(sample, angle, step);
    held.col(0) += staircase * step;
    for (int m = 1; m <= nh; ++m) {  // ∫ sin mθ, ∫ cos mθ over [θ_k, θ_k + Δθ]
      held.col(2 * m - 1) += staircase * (std::cos(m * angle) - std::cos(m * (angle + step))) / m;
      held.col(2 * m) += staircase * (std::sin(m * (angle + step)) - std::sin(m * angle)) / m;
    }
    swept += step;
    out.peak_sampled_current_A =
        std::max(out.peak_sampled_current_A, h.current_A[k].cwiseAbs().maxCoeff());
  }
  const Eigen::VectorXd e = estimator.Estimate();
  const int blocks = 2 * nh + 1;
  out.Y.resize(blocks * na);
  out.I.resize(blocks * na);
  out.F.resize(blocks * na);
  out.X.resize(blocks * na);
  for (int b = 0; b < blocks; ++b) {  // Eq. 7.7 stacking: block b holds every channel
    const Eigen::VectorXd h_b = held.col(b) * ((b == 0 ? 1.0 : 2.0) / swept);
    out.Y.segment(b * na, na) = e.segment(b * 4 * na, na);
    out.I.segment(b * na, na) = e.segment(b * 4 * na + na, na) + h_b;
    out.F.segment(b * na, na) = e.segment(b * 4 * na + 2 * na, na) + k_i.cwiseProduct(h_b);
    out.X.segment(b * na, na) = e.segment(b * 4 * na + 3 * na, na);
  }
  out.final_window_s = window * ts;
  out.updates = static_cast<int>(s.updates.size());
  out.simulated = ConvergedLevels(p.actual, out.Y, out.I, out.F, out.X);
  out.pid_alone = ConvergedLevels(p.actual, p.actual.Y_d, p.actual.I_d, p.actual.F_d, p.actual.X_d);
  out.predicted = ConvergedLevels(p.actual, p.predicted->Y_c, p.predicted->I_c, p.predicted->F_c,
                                  p.predicted->X_c);
  out.predicted_continuous =
      ConvergedLevels(p.actual, p.predicted_continuous->Y_c, p.predicted_continuous->I_c,
                      p.predicted_continuous->F_c, p.predicted_continuous->X_c);
  out.spectral_radius = p.predicted->spectral_radius;
  out.spectral_radius_continuous = p.predicted_continuous->spectral_radius;

  const AvcUpdateRecord& last = s.updates.back();
  const double tiny = std::numeric_limits<double>::min();
  out.input_change = (last.next - last.input).norm() / std::max(last.next.norm(), tiny);
  const Eigen::Index tail = out.Y.size() - na;
  out.window_change = (out.Y - last.measured).tail(tail).norm() /
                      std::max(s.updates.front().measured.tail(tail).norm(), tiny);
  out.converged = out.input_change <= tolerance && out.window_change <= tolerance;
  char b[256];
  std::snprintf(b, sizeof b,
                "%d MHAVC updates: last input step %.3g, last window change %.3g (tolerance "
                "%.3g)",
                out.updates, out.input_change, out.window_change, tolerance);
  out.message = b;
  if (!out.converged) out.message = "the simulated MHAVC has not converged: " + out.message;
  return out;
}

HarmonicTrack TrackHarmonics(const AvcTimeHistory& history,
                             const std::vector<Eigen::VectorXd>& series,
                             const std::vector<int>& channels, int num_harmonics, int revolutions,
                             int every_revolutions) {
  DESIGN_THROW_UNLESS(series.size() == history.time_s.size() && revolutions >= 1 &&
                          every_revolutions >= 1 && !channels.empty(),
                      "harmonic track: series and history disagree, or no window");
  HarmonicTrack out;
  const std::size_t n = series.size();
  if (n < 2) return out;
  const double dt = history.time_s[1] - history.time_s[0];
  std::vector<double> angle(n, 0.0);
  for (std::size_t k = 1; k < n; ++k)
    angle[k] = angle[k - 1] + 0.5 * (history.speed_rad_s[k - 1] + history.speed_rad_s[k]) * dt;
  const double window = 2 * units::kPi * revolutions, step = 2 * units::kPi * every_revolutions;
  const int nc = static_cast<int>(channels.size());
  std::size_t first = 0;
  for (double end = window; end <= angle.back(); end += step) {
    while (first < n && angle[first] < end - window) ++first;
    HarmonicCoefficientEstimator est(nc, num_harmonics);
    std::size_t k = first;
    Eigen::VectorXd y(nc);
    for (; k < n && angle[k] < end; ++k) {
      for (int j = 0; j < nc; ++j) y(j) = series[k](channels[j]);
      est.Add(y, angle[k], history.speed_rad_s[k] * dt);
    }
    const Eigen::VectorXd e = est.Estimate();
    Eigen::MatrixXd mag(nc, num_harmonics), ph(nc, num_harmonics);
    for (int h = 1; h <= num_harmonics; ++h) {
      for (int j = 0; j < nc; ++j) {
        const double s = e((2 * h - 1) * nc + j), cc = e(2 * h * nc + j);
        mag(j, h - 1) = std::hypot(s, cc);
        ph(j, h - 1) = std::atan2(-s, cc);
      }
    }
    out.time_s.push_back(history.time_s[k - 1] + dt);
    out.magnitude.push_back(mag);
    out.phase_rad.push_back(ph);
  }
  return out;
}

}  // namespace design::robust
