#include "design/control/synchronous_response.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include "design/control/closed_loop_modes.h"
#include "design/core/error.h"
#include "design/core/golden_section.h"

namespace design::control {

AxisPhasors SynchronousAxisResponse(const ClosedLoop& loop, const std::vector<AmbPlacement>& ambs,
                                    const Eigen::VectorXcd& force, double omega_rad_s) {
  const int n = loop.layout.num_dofs;
  const int nx = loop.layout.num_states();
  const int na = loop.layout.num_axes;
  DESIGN_THROW_UNLESS(std::isfinite(omega_rad_s) && omega_rad_s >= 0,
                      "SynchronousAxisResponse: omega_rad_s must be >= 0 and finite");
  DESIGN_THROW_UNLESS(force.size() == n && force.allFinite(),
                      "SynchronousAxisResponse: force must have " + std::to_string(n) +
                          " finite entries (one per generalised coordinate)");
  DESIGN_THROW_UNLESS(NumAxes(ambs) == na,
                      "SynchronousAxisResponse: ambs do not match the loop's axes");
  // B_d F with B_d the q̇ rows (E ẋ = A x + B_d f, E = diag(I, M, I)): the force enters as is.
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(nx);
  rhs.segment(n, n) = force;
  const std::complex<double> iw(0.0, omega_rad_s);
  const Eigen::MatrixXcd pencil =
      iw * loop.E.cast<std::complex<double>>() - loop.A.cast<std::complex<double>>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(pencil);
  const Eigen::VectorXcd x = lu.solve(rhs);
  // An eigenvalue exactly at iω makes the pencil singular: LU then yields non-finite entries.
  DESIGN_THROW_UNLESS(x.allFinite(),
                      "SynchronousAxisResponse: the closed loop has an eigenvalue at i*omega = " +
                          std::to_string(omega_rad_s) + " rad/s (no steady state)");

  AxisPhasors out;
  out.omega_rad_s = omega_rad_s;
  out.q = x.head(n);
  const Eigen::VectorXcd current = loop.C_i.cast<std::complex<double>>() * x;
  const Eigen::VectorXcd sensor = loop.C_y.cast<std::complex<double>>() * x;
  out.current_A.assign(current.data(), current.data() + na);
  out.sensor_displacement_m.assign(sensor.data(), sensor.data() + na);
  out.actuator_displacement_m.resize(na);
  out.force_N.resize(na);
  for (std::size_t k = 0; k < ambs.size(); ++k) {
    const AmbPlacement& p = ambs[k];
    const AmbLinearization g = p.Gains();
    const Eigen::Matrix2d r = ControlAxisRotation(p.amb.control_axis_angle_rad);
    const Eigen::Vector2cd xb =
        r.cast<std::complex<double>>() * (p.actuator_rows.cast<std::complex<double>>() * out.q);
    for (int a = 0; a < 2; ++a) {
      const int j = 2 * static_cast<int>(k) + a;
      out.actuator_displacement_m[j] = xb[a];
      out.force_N[j] = g.position_stiffness_N_m * xb[a] + g.current_gain_N_A * current[j];
    }
  }
  return out;
}

AxisPhasors SynchronousAxisResponse(const SecondOrderPlant& plant, const AmbFeedback& feedback,
                                    const Eigen::VectorXcd& force, double omega_rad_s) {
  return SynchronousAxisResponse(AssembleClosedLoop(plant, feedback), feedback.ambs, force,
                                 omega_rad_s);
}

bool SynchronousSweepOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (speeds_rad_s.empty()) return fail("speeds_rad_s must hold at least one speed");
  for (std::size_t i = 0; i < speeds_rad_s.size(); ++i) {
    if (!std::isfinite(speeds_rad_s[i]) || speeds_rad_s[i] < 0) {
      return fail("speeds_rad_s[" + std::to_string(i) + "] must be >= 0 and finite");
    }
    if (i > 0 && !(speeds_rad_s[i] > speeds_rad_s[i - 1])) {
      return fail("speeds_rad_s must be strictly ascending (entry " + std::to_string(i) + ")");
    }
  }
  if (uniform_points < 0) return fail("uniform_points must be >= 0");
  if (!(max_critical_damping_ratio >= 0 && max_critical_damping_ratio <= 1)) {
    return fail("max_critical_damping_ratio must be in [0, 1]");
  }
  if (!(peak_speed_tolerance > 0 && peak_speed_tolerance < 1)) {
    return fail("peak_speed_tolerance must be in (0, 1)");
  }
  return true;
}

namespace {

// Per-axis amplitudes at one speed.
struct Sample {
  Eigen::VectorXd current, force;
};

Sample Evaluate(const PlantAtSpeed& plant, const AmbFeedback& feedback, const ForceAtSpeed& force,
                double speed) {
  const AxisPhasors p = SynchronousAxisResponse(plant(speed), feedback, force(speed), speed);
  Sample s;
  const int na = static_cast<int>(p.current_A.size());
  s.current.resize(na);
  s.force.resize(na);
  for (int j = 0; j < na; ++j) {
    s.current[j] = std::abs(p.current_A[j]);
    s.force[j] = std::abs(p.force_N[j]);
  }
  return s;
}

// Metric of AMB k on a sample: the larger of its two axes' current (which = 0) or force (1).
double AmbValue(const Sample& s, int k, int which) {
  const Eigen::VectorXd& v = which == 0 ? s.current : s.force;
  return std::max(v[2 * k], v[2 * k + 1]);
}

}  // namespace

SynchronousSweepResult SynchronousSweep(const PlantAtSpeed& plant, const AmbFeedback& feedback,
                                        const ForceAtSpeed& force,
                                        const SynchronousSweepOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "SynchronousSweepOptions." + error);
  DESIGN_THROW_UNLESS(plant && force, "SynchronousSweep: plant and force must be callable");
  const std::vector<double>& base = options.speeds_rad_s;
  const int num_ambs = static_cast<int>(feedback.ambs.size());
  DESIGN_THROW_UNLESS(num_ambs > 0, "SynchronousSweep: feedback has no AMB");
  SynchronousSweepResult r;

  // Stability and lightly damped mode frequencies at the base speeds.
  std::vector<double> grid = base;
  r.max_spectral_abscissa_per_s = -HUGE_VAL;
  std::vector<std::vector<double>> critical(base.size());
  for (std::size_t b = 0; b < base.size(); ++b) {
    const ClosedLoop loop = AssembleClosedLoop(plant(base[b]), feedback);
    for (const ClosedLoopMode& m : ClosedLoopModes(loop)) {
      r.max_spectral_abscissa_per_s = std::max(r.max_spectral_abscissa_per_s, m.eigenvalue.real());
      if (m.eigenvalue.imag() > 0 && m.damping_ratio < options.max_critical_damping_ratio) {
        critical[b].push_back(m.eigenvalue.imag());
      }
    }
  }
  r.stable = r.max_spectral_abscissa_per_s < 0;
  if (options.insert_critical_speeds) {
    for (std::size_t b = 0; b + 1 < base.size(); ++b) {
      for (std::size_t e : {b, b + 1}) {
        for (double w : critical[e]) {
          if (w > base[b] && w < base[b + 1]) grid.push_back(w);
        }
      }
    }
  }
  const double lo = base.front(), hi = base.back();
  if (options.uniform_points > 0 && hi > lo) {
    for (int i = 0; i < options.uniform_points; ++i) {
      grid.push_back(lo + (hi - lo) * (i + 1.0) / (options.uniform_points + 1.0));
    }
  }
  std::sort(grid.begin(), grid.end());
  std::map<double, Sample> samples;
  for (double w : grid) {
    if (samples.count(w) == 0) samples.emplace(w, Evaluate(plant, feedback, force, w));
  }

  if (options.refine_peaks) {
    // The grid's samples before refinement, so new samples do not create brackets of their own.
    std::vector<double> w;
    std::vector<const Sample*> v;
    for (const auto& [speed, sample] : samples) {
      w.push_back(speed);
      v.push_back(&sample);
    }
    std::vector<std::pair<double, Sample>> added;
    for (int k = 0; k < num_ambs; ++k) {
      for (int which = 0; which < 2; ++which) {
        double global = 0.0;
        for (const Sample* s : v) global = std::max(global, AmbValue(*s, k, which));
        for (std::size_t i = 1; i + 1 < w.size(); ++i) {
          const double here = AmbValue(*v[i], k, which);
          // A local maximum that could matter: within a decade of the grid's largest value.
          if (!(here > AmbValue(*v[i - 1], k, which) && here >= AmbValue(*v[i + 1], k, which) &&
                here >= 0.1 * global)) {
            continue;
          }
          double a = w[i - 1], b = w[i + 1];
          auto at = [&](double x) {
            Sample s = Evaluate(plant, feedback, force, x);
            const double val = AmbValue(s, k, which);
            added.emplace_back(x, std::move(s));
            return val;
          };
          GoldenSectionMaximize(
              at, a, b, std::numeric_limits<int>::max(), [&](double left, double right) {
                return right - left <= options.peak_speed_tolerance * 0.5 * (left + right);
              });
        }
      }
    }
    for (auto& [speed, sample] : added) samples.emplace(speed, std::move(sample));
  }

  const int ns = static_cast<int>(samples.size());
  const int na = NumAxes(feedback.ambs);
  r.current_amplitude_A.resize(ns, na);
  r.force_amplitude_N.resize(ns, na);
  int row = 0;
  for (const auto& [speed, sample] : samples) {
    r.speeds_rad_s.push_back(speed);
    r.current_amplitude_A.row(row) = sample.current.transpose();
    r.force_amplitude_N.row(row) = sample.force.transpose();
    ++row;
  }
  r.ambs.resize(num_ambs);
  r.max_current_ratio = r.max_force_ratio = -1.0;
  for (int k = 0; k < num_ambs; ++k) {
    AmbPeak& p = r.ambs[k];
    const AmbOptions& amb = feedback.ambs[k].amb;
    p.current_limit_A = MaxControlCurrent(amb);
    p.force_limit_N = amb.peak_force_N;
    for (int s = 0; s < ns; ++s) {
      for (int a = 0; a < 2; ++a) {
        const double i = r.current_amplitude_A(s, 2 * k + a), f = r.force_amplitude_N(s, 2 * k + a);
        if (i > p.peak_current_A) {
          p.peak_current_A = i;
          p.current_speed_rad_s = r.speeds_rad_s[s];
          p.current_axis = a;
        }
        if (f > p.peak_force_N) {
          p.peak_force_N = f;
          p.force_speed_rad_s = r.speeds_rad_s[s];
          p.force_axis = a;
        }
      }
    }
    p.current_ratio = p.peak_current_A / p.current_limit_A;
    p.force_ratio = p.peak_force_N / p.force_limit_N;
    if (p.current_ratio > r.max_current_ratio) {
      r.max_current_ratio = p.current_ratio;
      r.worst_current_amb = k;
    }
    if (p.force_ratio > r.max_force_ratio) {
      r.max_force_ratio = p.force_ratio;
      r.worst_force_amb = k;
    }
  }
  std::ostringstream msg;
  const AmbPeak& wc = r.ambs[r.worst_current_amb];
  const AmbPeak& wf = r.ambs[r.worst_force_amb];
  msg << "peak control current " << wc.peak_current_A << " A (" << wc.current_ratio
      << " of the limit) at AMB " << r.worst_current_amb << ", " << wc.current_speed_rad_s
      << " rad/s; peak force " << wf.peak_force_N << " N (" << wf.force_ratio
      << " of the capacity) at AMB " << r.worst_force_amb << ", " << wf.force_speed_rad_s
      << " rad/s; " << ns << " speeds";
  if (!r.stable) {
    msg << "; NOT MEANINGFUL: the closed loop is unstable at a base speed (max Re lambda "
        << r.max_spectral_abscissa_per_s << " 1/s)";
  }
  r.message = msg.str();
  return r;
}

}  // namespace design::control
