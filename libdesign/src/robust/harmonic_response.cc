#include "design/robust/harmonic_response.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "design/control/amb.h"
#include "design/core/error.h"
#include "design/core/golden_section.h"
#include "design/core/units.h"

namespace design::robust {
namespace {

using Complex = std::complex<double>;
constexpr double kTwoPi = 2 * units::kPi;

// The complex coefficients (columns 0..nh) of a unit input in stacked coordinate `block` of
// axis `axis`: block 0 the mean, 2k − 1 sin kΩt (U_k = −i/2), 2k cos kΩt (U_k = 1/2).
Eigen::MatrixXcd UnitInput(int na, int nh, int block, int axis) {
  Eigen::MatrixXcd u = Eigen::MatrixXcd::Zero(na, nh + 1);
  if (block == 0) {
    u(axis, 0) = 1.0;
  } else {
    const int k = (block + 1) / 2;
    u(axis, k) = block % 2 == 1 ? Complex(0.0, -0.5) : Complex(0.5, 0.0);
  }
  return u;
}

double RelativeChange(const Eigen::MatrixXd& now, const Eigen::MatrixXd& before) {
  const double scale = now.cwiseAbs().maxCoeff();
  return scale > 0 ? (now - before).cwiseAbs().maxCoeff() / scale : 0.0;
}

}  // namespace

bool HarmonicResponseOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (num_harmonics < 1 || num_harmonics > 64) return fail("num_harmonics must be in [1, 64]");
  if (min_balance_harmonics < 0) return fail("min_balance_harmonics must be >= 0");
  if (max_balance_harmonics < std::max(num_harmonics, min_balance_harmonics) ||
      max_balance_harmonics > 400) {
    return fail("max_balance_harmonics must be >= num_harmonics and min_balance_harmonics, <= 400");
  }
  if (!(relative_tolerance > 0)) return fail("relative_tolerance must be > 0");
  return true;
}

bool AvcWeights::IsValid(std::string* error) const {
  if (!(std::isfinite(performance) && performance > 0)) {
    if (error) *error = "w_perf must be finite and > 0";
    return false;
  }
  if (!(std::isfinite(effort) && effort >= 0)) {
    if (error) *error = "w_eff must be finite and >= 0";
    return false;
  }
  return true;
}

ForcedLoop MakeForcedLoop(const DrivelinePeriodicPlant& plant, const control::AmbFeedback& feedback,
                          const Eigen::VectorXcd& imbalance_force, bool misalignment_forcing) {
  const int nq = plant.mass.rows();
  DESIGN_THROW_UNLESS(imbalance_force.size() == 0 || imbalance_force.size() == nq,
                      "harmonic response: the imbalance force has " +
                          std::to_string(imbalance_force.size()) + " entries for " +
                          std::to_string(nq) + " modal coordinates");
  ForcedLoop out;
  // The ports do not depend on the plant's values: modal forces enter the q̇ rows (B_d = [0; I;
  // 0]), u before each amplifier, y at the sensors, i at the coils.
  control::ClosedLoopPorts ports;
  ports.disturbance_forces = Eigen::MatrixXd::Identity(nq, nq);
  out.ports = control::AssembleClosedLoop(
      {plant.mass.mean(), plant.damping.mean(), plant.stiffness.mean()}, feedback, ports);
  out.system = ClosedLoopSystem(plant, feedback);
  const bool ncv = misalignment_forcing && plant.forcing.rows() == nq;
  const int k_max = ncv ? std::max(1, 2 * plant.forcing.num_harmonics()) : 1;
  Eigen::MatrixXcd d = Eigen::MatrixXcd::Zero(nq, k_max + 1);
  if (ncv) {
    d.col(0) = plant.forcing.mean().col(0).cast<Complex>();
    for (int k = 1; k <= plant.forcing.num_harmonics(); ++k) {
      d.col(2 * k) = 0.5 * (plant.forcing.cos(k).col(0).cast<Complex>() -
                            Complex(0, 1) * plant.forcing.sin(k).col(0).cast<Complex>());
    }
  }
  if (imbalance_force.size() > 0) d.col(1) += 0.5 * imbalance_force;
  out.forcing = out.ports.B_d.cast<Complex>() * d;
  return out;
}

HarmonicResponse ComputeHarmonicResponse(const DrivelinePeriodicPlant& plant,
                                         const control::AmbFeedback& feedback,
                                         const Eigen::VectorXcd& imbalance_force,
                                         const HarmonicResponseOptions& options) {
  std::string why;
  DESIGN_THROW_UNLESS(options.IsValid(&why), "harmonic response options: " + why);
  const double omega = plant.point.speed_rad_s;
  DESIGN_THROW_UNLESS(std::isfinite(omega) && omega > 0,
                      "harmonic response: the speed must be > 0 (harmonics of a standing shaft "
                      "do not exist)");
  const int nh = options.num_harmonics;
  const ForcedLoop forced =
      MakeForcedLoop(plant, feedback, imbalance_force, options.misalignment_forcing);
  const control::ClosedLoop& loop = forced.ports;
  const int na = loop.layout.num_axes;
  // The coil planes' displacements along the control axes and the AMB gains per axis: the force
  // F = k_x x_b + k_i i (as control::SynchronousAxisResponse forms it).
  Eigen::MatrixXd c_x = Eigen::MatrixXd::Zero(na, loop.layout.num_states());
  Eigen::VectorXd k_x(na), k_i(na), capacity(na);
  std::vector<control::AmbOptions> axis_ambs(static_cast<std::size_t>(na));
  for (std::size_t k = 0; k < feedback.ambs.size(); ++k) {
    const control::AmbPlacement& p = feedback.ambs[k];
    const control::AmbLinearization g = p.Gains();
    const int j = 2 * static_cast<int>(k);
    c_x.block(j, 0, 2, loop.layout.num_dofs) =
        control::ControlAxisRotation(p.amb.control_axis_angle_rad) * p.actuator_rows;
    k_x.segment(j, 2).setConstant(g.position_stiffness_N_m);
    k_i.segment(j, 2).setConstant(g.current_gain_N_A);
    capacity.segment(j, 2).setConstant(p.amb.peak_force_N);
    axis_ambs[static_cast<std::size_t>(j)] = axis_ambs[static_cast<std::size_t>(j) + 1] = p.amb;
  }
  auto force = [&](const Eigen::MatrixXcd& x, const Eigen::MatrixXcd& i) {
    return harmonic::StackSineCosine(k_x.cast<Complex>().asDiagonal() * (c_x.cast<Complex>() * x) +
                                         k_i.cast<Complex>().asDiagonal() * i,
                                     nh);
  };

  HarmonicResponse out;
  out.point = plant.point;
  out.num_harmonics = nh;
  out.num_axes = na;
  out.force_capacity_N = capacity;
  out.axis_ambs = std::move(axis_ambs);
  if (options.check_stability) {
    StabilityWorkspace workspace;
    out.stability = EvaluatePointStability(plant, feedback, options.floquet, &workspace);
    if (out.stability.verdict != floquet::Verdict::kStable) {
      out.status.ok = false;
      out.status.message = "the PID loop is not stable at this operating point (max Re lambda = " +
                           std::to_string(out.stability.max_real_exponent_per_s) +
                           " 1/s): no steady state exists";
      return out;
    }
  }
  const int first = std::max(nh, options.min_balance_harmonics);
  for (int n = first; n <= options.max_balance_harmonics; n += 2) {
    // The disturbance up to the truncation.
    const Eigen::MatrixXcd f =
        forced.forcing.leftCols(std::min<Eigen::Index>(forced.forcing.cols(), n + 1));
    harmonic::HarmonicBalance hb({n, 2});
    out.status = hb.Factorize(forced.system);
    if (!out.status.ok) {
      out.T_yu.resize(0, 0);
      out.T_iu.resize(0, 0);
      out.Y_d.resize(0);
      out.I_d.resize(0);
      out.T_fu.resize(0, 0);
      out.F_d.resize(0);
      out.T_xu.resize(0, 0);
      out.X_d.resize(0);
      return out;
    }
    const int size = (2 * nh + 1) * na;
    Eigen::MatrixXd t_yu(size, size), t_iu(size, size), t_fu(size, size), t_xu(size, size);
    for (int block = 0; block <= 2 * nh; ++block) {
      for (int axis = 0; axis < na; ++axis) {
        const Eigen::MatrixXcd u = UnitInput(na, nh, block, axis);
        const Eigen::MatrixXcd x = hb.Solve(loop.B_u.cast<Complex>() * u).leftCols(nh + 1);
        const int col = block * na + axis;
        t_yu.col(col) = harmonic::StackSineCosine(loop.C_y.cast<Complex>() * x, nh);
        const Eigen::MatrixXcd i = loop.C_i.cast<Complex>() * x + loop.D_iu.cast<Complex>() * u;
        t_iu.col(col) = harmonic::StackSineCosine(i, nh);
        t_fu.col(col) = force(x, i);
        t_xu.col(col) = harmonic::StackSineCosine(c_x.cast<Complex>() * x, nh);
      }
    }
    const Eigen::MatrixXcd xd = hb.Solve(f).leftCols(nh + 1);
    const Eigen::VectorXd y_d = harmonic::StackSineCosine(loop.C_y.cast<Complex>() * xd, nh);
    const Eigen::VectorXd i_d = harmonic::StackSineCosine(loop.C_i.cast<Complex>() * xd, nh);
    const Eigen::VectorXd f_d = force(xd, loop.C_i.cast<Complex>() * xd);
    const Eigen::VectorXd x_d = harmonic::StackSineCosine(c_x.cast<Complex>() * xd, nh);
    if (out.T_yu.size() > 0) {
      out.relative_change =
          std::max({RelativeChange(t_yu, out.T_yu), RelativeChange(t_iu, out.T_iu),
                    RelativeChange(y_d, out.Y_d), RelativeChange(i_d, out.I_d)});
    }
    const bool settled = out.T_yu.size() > 0 && out.relative_change <= options.relative_tolerance;
    out.T_yu = std::move(t_yu);
    out.T_iu = std::move(t_iu);
    out.Y_d = y_d;
    out.I_d = i_d;
    out.T_fu = std::move(t_fu);
    out.F_d = f_d;
    out.T_xu = std::move(t_xu);
    out.X_d = x_d;
    out.balance_harmonics = n;
    if (settled) {
      out.converged = true;
      return out;
    }
  }
  return out;
}

std::vector<Eigen::Index> AvcInputs(const Eigen::MatrixXd& th) {
  const double largest = th.colwise().norm().maxCoeff();
  std::vector<Eigen::Index> keep;
  for (Eigen::Index j = 0; j < th.cols(); ++j) {
    if (th.col(j).norm() > kInactiveInput * largest) keep.push_back(j);
  }
  return keep;
}

namespace {

// The columns `keep` of `m`.
Eigen::MatrixXd Columns(const Eigen::MatrixXd& m, const std::vector<Eigen::Index>& keep) {
  Eigen::MatrixXd out(m.rows(), static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k)
    out.col(static_cast<Eigen::Index>(k)) = m.col(keep[k]);
  return out;
}

}  // namespace

Eigen::VectorXd AvcUpdate(const Eigen::MatrixXd& th, const AvcWeights& weights,
                          const Eigen::VectorXd& input, const Eigen::VectorXd& measured) {
  std::string why;
  DESIGN_THROW_UNLESS(weights.IsValid(&why), "AVC weights: " + why);
  DESIGN_THROW_UNLESS(th.rows() == measured.size() && th.cols() == input.size(),
                      "AVC update: sizes of T-hat, U and Y disagree");
  const std::vector<Eigen::Index> keep = AvcInputs(th);
  const Eigen::MatrixXd tk = Columns(th, keep);
  Eigen::VectorXd uk(static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) uk(static_cast<Eigen::Index>(k)) = input(keep[k]);
  const Eigen::MatrixXd a = weights.performance * tk.transpose() * tk +
                            weights.effort * Eigen::MatrixXd::Identity(tk.cols(), tk.cols());
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  DESIGN_THROW_UNLESS(lu.isInvertible(), "AVC update: T-hat' W T-hat + R is singular");
  const Eigen::VectorXd next =
      lu.solve(weights.performance * tk.transpose() * (tk * uk - measured));
  Eigen::VectorXd out = Eigen::VectorXd::Zero(input.size());
  for (std::size_t k = 0; k < keep.size(); ++k) out(keep[k]) = next(static_cast<Eigen::Index>(k));
  return out;
}

AvcSteadyState AnalyzeAvc(const HarmonicResponse& actual, const HarmonicResponse& estimate,
                          const AvcWeights& weights) {
  std::string why;
  DESIGN_THROW_UNLESS(weights.IsValid(&why), "AVC weights: " + why);
  DESIGN_THROW_UNLESS(actual.status.ok && estimate.status.ok,
                      "AVC: a loop without a steady state has no MHAVC (the PID loop is not "
                      "stable there)");
  DESIGN_THROW_UNLESS(
      actual.T_yu.rows() == estimate.T_yu.rows() && actual.T_yu.cols() == estimate.T_yu.cols(),
      "AVC: the actual and estimated loops have different harmonics or axes");
  const std::vector<Eigen::Index> keep = AvcInputs(estimate.T_yu);
  const Eigen::MatrixXd t = Columns(actual.T_yu, keep);
  const Eigen::MatrixXd th = Columns(estimate.T_yu, keep);
  const Eigen::Index m = t.cols();
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd thw = weights.performance * th.transpose();
  const Eigen::FullPivLU<Eigen::MatrixXd> a(thw * th + weights.effort * id);
  DESIGN_THROW_UNLESS(a.isInvertible(),
                      "AVC: T-hat' W T-hat + R is singular to working precision: the estimate is "
                      "rank-deficient on the inputs it moves; raise w_eff");
  const Eigen::FullPivLU<Eigen::MatrixXd> b(thw * t + weights.effort * id);
  DESIGN_THROW_UNLESS(b.isInvertible(),
                      "AVC: T-hat' W T + R is singular: the MHAVC has no fixed point");
  const Eigen::MatrixXd lambda = a.solve(thw * (th - t));
  AvcSteadyState out;
  out.spectral_radius = m > 0 ? lambda.eigenvalues().cwiseAbs().maxCoeff() : 0.0;
  out.converges = out.spectral_radius < 1.0;
  const Eigen::VectorXd uk = -b.solve(thw * actual.Y_d);
  out.U_c = Eigen::VectorXd::Zero(actual.T_yu.cols());
  for (std::size_t k = 0; k < keep.size(); ++k) out.U_c(keep[k]) = uk(static_cast<Eigen::Index>(k));
  out.Y_c = actual.T_yu * out.U_c + actual.Y_d;
  out.I_c = actual.T_iu * out.U_c + actual.I_d;
  out.F_c = actual.T_fu * out.U_c + actual.F_d;
  out.X_c = actual.T_xu * out.U_c + actual.X_d;
  return out;
}

double PeriodPeak(const std::function<double(double)>& f, int samples) {
  DESIGN_THROW_UNLESS(samples >= 3, "PeriodPeak: at least 3 samples per period");
  const double h = kTwoPi / samples;
  int best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (int s = 0; s < samples; ++s) {
    const double v = f(s * h);
    if (v > best_value) {
      best_value = v;
      best = s;
    }
  }
  const GoldenSectionResult g = GoldenSectionMaximize(
      f, (best - 1) * h, (best + 1) * h, 60, [&](double lo, double hi) { return hi - lo < 1e-10; });
  return std::max(best_value, g.value);
}

SteadyStateLevels Levels(const Eigen::VectorXd& y, int na, int nh) {
  DESIGN_THROW_UNLESS(
      na >= 1 && nh >= 0 && y.size() == static_cast<Eigen::Index>(na) * (2 * nh + 1),
      "Levels: the stacked vector must have (2 n_h + 1) n_a entries");
  SteadyStateLevels out;
  out.rms.resize(na);
  out.peak.resize(na);
  out.harmonic_amplitude.resize(na, nh + 1);
  double sum_ms = 0.0;
  for (int i = 0; i < na; ++i) {
    const double y0 = y(i);
    double ms = y0 * y0;
    out.harmonic_amplitude(i, 0) = std::abs(y0);
    for (int k = 1; k <= nh; ++k) {
      const double s = y((2 * k - 1) * na + i), c = y(2 * k * na + i);
      ms += 0.5 * (s * s + c * c);
      out.harmonic_amplitude(i, k) = std::hypot(s, c);
    }
    out.rms(i) = std::sqrt(ms);
    sum_ms += ms;
    auto value = [&](double phase) {
      double v = y0;
      for (int k = 1; k <= nh; ++k) {
        v +=
            y((2 * k - 1) * na + i) * std::sin(k * phase) + y(2 * k * na + i) * std::cos(k * phase);
      }
      return std::abs(v);
    };
    out.peak(i) = PeriodPeak(value, 64 * std::max(1, nh));
  }
  out.overall_rms = std::sqrt(sum_ms / na);
  out.overall_peak = out.peak.maxCoeff();
  return out;
}

}  // namespace design::robust
