#include "design/robust/avc_simulation_case.h"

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
