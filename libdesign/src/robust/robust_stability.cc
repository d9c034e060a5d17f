#include "design/robust/robust_stability.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <iterator>
#include <limits>

#include "design/control/closed_loop_modes.h"
#include "design/control/levitation.h"
#include "design/core/error.h"
#include "design/core/units.h"

namespace design::robust {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kNone = static_cast<std::size_t>(-1);

bool AxisOk(const std::vector<double>& axis, bool nonnegative) {
  if (axis.empty()) return false;
  for (std::size_t i = 0; i < axis.size(); ++i) {
    if (!std::isfinite(axis[i]) || (nonnegative && axis[i] < 0)) return false;
    if (i > 0 && !(axis[i] > axis[i - 1])) return false;
  }
  return true;
}

// Trapezoid weights of an axis, normalised to sum 1 (1 for a single value).
double TrapezoidWeight(const std::vector<double>& axis, std::size_t i) {
  const std::size_t n = axis.size();
  if (n == 1) return 1.0;
  const double span = axis.back() - axis.front();
  const double left = i > 0 ? axis[i] - axis[i - 1] : 0.0;
  const double right = i + 1 < n ? axis[i + 1] - axis[i] : 0.0;
  return 0.5 * (left + right) / span;
}

std::vector<double> Linspace(double a, double b, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[i] = n == 1 ? a : a + (b - a) * i / (n - 1);
  return v;
}

// Damped frequencies [rad/s] of the lightly damped nominal closed-loop modes at a speed.
std::vector<double> NominalFrequencies(const NcvAmbDriveline& d, const control::AmbFeedback& fb,
                                       double speed, double max_damping_ratio) {
  const control::ClosedLoop loop = control::AssembleClosedLoop(d.NominalPlant(speed), fb);
  std::vector<double> out;
  for (const control::ClosedLoopMode& m : control::ClosedLoopModes(loop)) {
    if (m.frequency_hz > 0 && m.damping_ratio <= max_damping_ratio) {
      out.push_back(2 * units::kPi * m.frequency_hz);
    }
  }
  return out;
}

// `speeds` (the base speeds and the inserted ones) sorted, points closer than `merge_fraction`
// (relative) to the previous one dropped, only those within the range of `base` kept, and then
// every base speed that the merge dropped put back. The base speeds are the box the caller asked
// for: the merge alone thinned a base grid denser than merge_fraction (121 speeds over
// 3000-4815 RPM lost 72, two of them inside instability zones; issue 21) and dropped a base speed
// lying just above an inserted one (2500 RPM of {0, 2500, 5000} under the Table 4.5 PID). Putting
// them back instead of merging against them keeps every inserted point the merge kept, so a grid
// that lost no base speed is unchanged.
std::vector<double> MergedWithin(std::vector<double> speeds, const std::vector<double>& base,
                                 double merge_fraction) {
  std::sort(speeds.begin(), speeds.end());
  std::vector<double> merged;
  for (double v : speeds) {
    if (v < base.front() || v > base.back()) continue;
    if (!merged.empty() && v - merged.back() <= merge_fraction * std::max(v, 1e-12)) continue;
    merged.push_back(v);
  }
  std::vector<double> out;
  out.reserve(merged.size() + base.size());
  std::merge(merged.begin(), merged.end(), base.begin(), base.end(), std::back_inserter(out));
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The closed-loop natural frequencies (NominalFrequencies) at every base speed, after checking
// the options and the base speeds for refinement `who`.
std::vector<std::vector<double>> FrequenciesAt(const NcvAmbDriveline& driveline,
                                               const control::AmbFeedback& feedback,
                                               const std::vector<double>& base,
                                               const SpeedRefinementOptions& options,
                                               const std::string& who) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "SpeedRefinementOptions." + error);
  DESIGN_THROW_UNLESS(AxisOk(base, true),
                      who + ": base speeds must be non-empty, finite, ascending, >= 0");
  std::vector<std::vector<double>> freq(base.size());
  for (std::size_t i = 0; i < base.size(); ++i) {
    freq[i] = NominalFrequencies(driveline, feedback, base[i], options.max_damping_ratio);
  }
  return freq;
}

// Where g (g0 at base[i], g1 at base[i + 1]) changes sign: the crossing by linear interpolation
// and two points ± options.relative_offset around it, appended to `out` (none below
// options.min_speed_fraction of the top speed).
void AddCrossing(double g0, double g1, const std::vector<double>& base, std::size_t i,
                 const SpeedRefinementOptions& options, std::vector<double>* out) {
  if (g0 == 0 || g1 == 0 || (g0 < 0) == (g1 < 0)) return;
  const double s = base[i] + (base[i + 1] - base[i]) * g0 / (g0 - g1);
  if (s < options.min_speed_fraction * base.back()) return;
  for (double f : {1.0 - options.relative_offset, 1.0, 1.0 + options.relative_offset}) {
    out->push_back(s * f);
  }
}

}  // namespace

DrivelineOperatingPoint OperatingBox::Point(std::size_t index) const {
  const std::size_t ns = speeds_rad_s.size(), nt = torques_N_m.size(),
                    nm = misalignments_rad.size();
  DrivelineOperatingPoint p;
  p.speed_rad_s = speeds_rad_s[index % ns];
  std::size_t rest = index / ns;
  p.load_torque_N_m = torques_N_m[rest % nt];
  rest /= nt;
  const double theta = misalignments_rad[rest % nm];
  rest /= nm;
  p.misalignment_v_rad = theta * std::cos(misalignment_plane_rad);
  p.misalignment_w_rad = theta * std::sin(misalignment_plane_rad);
  p.temperature_deviation_K = temperature_deviations_K[rest];
  return p;
}

double OperatingBox::Weight(std::size_t index) const {
  const std::size_t ns = speeds_rad_s.size(), nt = torques_N_m.size(),
                    nm = misalignments_rad.size();
  std::size_t rest = index / ns;
  const std::size_t it = rest % nt;
  rest /= nt;
  const std::size_t im = rest % nm;
  rest /= nm;
  return TrapezoidWeight(speeds_rad_s, index % ns) * TrapezoidWeight(torques_N_m, it) *
         TrapezoidWeight(misalignments_rad, im) * TrapezoidWeight(temperature_deviations_K, rest);
}

bool OperatingBox::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!AxisOk(speeds_rad_s, true)) return fail("speeds_rad_s: non-empty, finite, ascending, >= 0");
  if (!AxisOk(torques_N_m, false)) return fail("torques_N_m: non-empty, finite, ascending");
  if (!AxisOk(misalignments_rad, true)) {
    return fail("misalignments_rad: non-empty, finite, ascending, >= 0");
  }
  if (!AxisOk(temperature_deviations_K, false)) {
    return fail("temperature_deviations_K: non-empty, finite, ascending");
  }
  if (!std::isfinite(misalignment_plane_rad)) return fail("misalignment_plane_rad: finite");
  return true;
}

OperatingBox DefaultBox(int num_speeds, int num_torques, int num_misalignments) {
  DESIGN_THROW_UNLESS(num_speeds >= 1 && num_torques >= 1 && num_misalignments >= 1,
                      "DefaultBox: every count must be >= 1");
  OperatingBox box;
  box.speeds_rad_s = Linspace(0.0, 5000.0 * units::kRpmToRadPerS, num_speeds);
  box.torques_N_m = Linspace(0.0, 2500.0, num_torques);
  box.misalignments_rad = Linspace(0.0, 8.0 * units::kDegToRad, num_misalignments);
  return box;
}

bool SpeedRefinementOptions::IsValid(std::string* error) const {
  if (max_order < 1) {
    if (error) *error = "max_order must be >= 1";
    return false;
  }
  if (!(max_damping_ratio > 0) || !(relative_offset > 0 && relative_offset < 0.5)) {
    if (error) *error = "max_damping_ratio > 0 and relative_offset in (0, 0.5)";
    return false;
  }
  return true;
}

std::vector<double> RefineSpeedsAtCombinations(const NcvAmbDriveline& driveline,
                                               const control::AmbFeedback& feedback,
                                               const std::vector<double>& base,
                                               const SpeedRefinementOptions& options) {
  const std::vector<std::vector<double>> freq =
      FrequenciesAt(driveline, feedback, base, options, "RefineSpeedsAtCombinations");
  std::vector<double> out = base;
  for (std::size_t i = 0; i + 1 < base.size(); ++i) {
    const std::size_t nf = std::min(freq[i].size(), freq[i + 1].size());
    for (std::size_t a = 0; a < nf; ++a) {
      for (std::size_t b = a; b < nf; ++b) {
        for (int sign : {+1, -1}) {
          if (sign < 0 && a == b) continue;
          const double w0 = freq[i][a] + sign * freq[i][b];
          const double w1 = freq[i + 1][a] + sign * freq[i + 1][b];
          // Near-degenerate pairs (y–z twins, forward/backward of one mode) have difference
          // frequencies that are not zones of the periodic system: skip them.
          if (sign < 0 && std::abs(w0) < 0.05 * std::min(freq[i][a], freq[i][b])) continue;
          for (int k = 1; k <= options.max_order; ++k) {
            AddCrossing(2 * k * base[i] - std::abs(w0), 2 * k * base[i + 1] - std::abs(w1), base, i,
                        options, &out);
          }
        }
      }
    }
  }
  return MergedWithin(std::move(out), base, options.merge_fraction);
}

std::vector<double> RefineSpeedsAtResonances(const NcvAmbDriveline& driveline,
                                             const control::AmbFeedback& feedback,
                                             const std::vector<double>& base, int num_harmonics,
                                             const SpeedRefinementOptions& options) {
  DESIGN_THROW_UNLESS(num_harmonics >= 1, "RefineSpeedsAtResonances: num_harmonics must be >= 1");
  const std::vector<std::vector<double>> freq =
      FrequenciesAt(driveline, feedback, base, options, "RefineSpeedsAtResonances");
  std::vector<double> out = base;
  for (std::size_t i = 0; i + 1 < base.size(); ++i) {
    const std::size_t nf = std::min(freq[i].size(), freq[i + 1].size());
    for (std::size_t a = 0; a < nf; ++a) {
      for (int k = 1; k <= num_harmonics; ++k) {
        AddCrossing(k * base[i] - freq[i][a], k * base[i + 1] - freq[i + 1][a], base, i, options,
                    &out);
      }
    }
  }
  return MergedWithin(std::move(out), base, options.merge_fraction);
}

OperatingBoxKinematics ComputeBoxKinematics(const NcvAmbDriveline& driveline,
                                            const OperatingBox& box,
                                            const parallel::Parallelism& parallelism) {
  std::string error;
  DESIGN_THROW_UNLESS(box.IsValid(&error), "OperatingBox." + error);
  OperatingBoxKinematics out;
  out.box = box;
  out.cases.resize(box.num_cases());
  const std::size_t ns = box.speeds_rad_s.size();
  parallel::ParallelForIndex(parallelism, box.num_cases(), [&](std::size_t c, int) {
    out.cases[c] = driveline.Kinematics(box.Point(c * ns));
  });
  return out;
}

OperatingBoxKinematics DesignBoxKinematics(const NcvAmbDriveline& driveline,
                                           const control::AmbFeedback& feedback,
                                           const OperatingBoxKinematics& kinematics,
                                           const std::vector<double>& base_speeds_rad_s,
                                           const SpeedRefinementOptions& options) {
  OperatingBoxKinematics out = kinematics;
  if (!base_speeds_rad_s.empty()) {
    out.box.speeds_rad_s =
        RefineSpeedsAtCombinations(driveline, feedback, base_speeds_rad_s, options);
  }
  return out;
}

std::size_t NearestPointInCase(const OperatingBox& box, std::size_t case_index,
                               double speed_rad_s) {
  const std::vector<double>& s = box.speeds_rad_s;
  std::size_t best = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (std::abs(s[i] - speed_rad_s) < std::abs(s[best] - speed_rad_s)) best = i;
  }
  return case_index * s.size() + best;
}

std::size_t CorrespondingPoint(const OperatingBox& from, std::size_t index,
                               const OperatingBox& to) {
  if (index >= from.size() || to.speeds_rad_s.empty()) return static_cast<std::size_t>(-1);
  return NearestPointInCase(to, from.CaseOf(index),
                            from.speeds_rad_s[index % from.speeds_rad_s.size()]);
}

bool RobustStabilityOptions::IsValid(std::string* error) const { return floquet.IsValid(error); }

RobustStabilityResult SummarizeRobustStability(const OperatingBox& box,
                                               std::vector<double> exponents_per_s,
                                               const std::vector<bool>& stable) {
  const std::size_t n = box.size();
  DESIGN_THROW_UNLESS(exponents_per_s.size() == n && stable.size() == n,
                      "SummarizeRobustStability: one exponent and one verdict per box point");
  RobustStabilityResult r;
  r.worst_exponent_per_s = -std::numeric_limits<double>::infinity();
  double stable_weight = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = exponents_per_s[i];
    if (std::isnan(e)) continue;
    ++r.evaluated;
    if (e > r.worst_exponent_per_s) {
      r.worst_exponent_per_s = e;
      r.worst_point = i;
    }
    // Marginal points count as unstable (Eq. 4.28: stable iff ρ < 1).
    if (stable[i]) {
      stable_weight += box.Weight(i);
    } else {
      ++r.unstable_count;
      if (r.first_unstable_point == kNone) r.first_unstable_point = i;
    }
  }
  r.complete = r.evaluated == n;
  r.robustly_stable = r.complete && r.unstable_count == 0;
  r.index = !r.complete ? kNaN : r.robustly_stable ? 1.0 : std::min(1.0, stable_weight);
  r.exponents_per_s = std::move(exponents_per_s);
  return r;
}

// decide_verdicts_first: a point is a worst-point candidate while its exponent plus this many
// error estimates reaches the best exponent minus as many. The estimates already bound the error
// from above (they are the N vs 2N differences, see AnalyzeFloquet), so 2 is a margin on a bound.
constexpr double kWorstPointErrorFactor = 2.0;

RobustStabilityResult EvaluateRobustStability(const NcvAmbDriveline& driveline,
                                              const OperatingBoxKinematics& kinematics,
                                              const control::AmbFeedback& feedback,
                                              const RobustStabilityOptions& options,
                                              StabilityWorkspace* workspace) {
  DESIGN_DEMAND(workspace != nullptr);
  const OperatingBox& box = kinematics.box;
  return EvaluateRobustStability(
      box, options, [&](std::size_t i, int, const floquet::FloquetOptions& fo) {
        const DrivelinePeriodicPlant plant =
            driveline.Plant(box.Point(i), kinematics.cases[box.CaseOf(i)]);
        return EvaluatePointStability(plant, feedback, fo, workspace);
      });
}

RobustStabilityResult EvaluateRobustStability(const OperatingBox& box,
                                              const RobustStabilityOptions& options,
                                              const BoxPointEvaluator& evaluate_point) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "RobustStabilityOptions." + error);
  const std::size_t n = box.size();
  std::vector<double> exponents(n, kNaN);
  std::vector<bool> stable(n, false);
  std::vector<std::size_t> order;
  order.reserve(n);
  const bool hint = options.stop_at_first_unstable && options.first_point_hint < n;
  if (hint) order.push_back(options.first_point_hint);
  for (std::size_t i = 0; i < n; ++i) {
    if (!hint || i != options.first_point_hint) order.push_back(i);
  }
  floquet::FloquetOptions first = options.floquet;
  if (options.decide_verdicts_first) first.decide_verdict_early = true;
  std::vector<double> errors(n, 0.0);
  std::vector<bool> converged(n, true), early(n, false);
  auto evaluate = [&](std::size_t i, int pass) {
    const PointStability s = evaluate_point(i, pass, pass == 0 ? first : options.floquet);
    converged[i] = s.converged;
    early[i] = s.decided_early;
    exponents[i] = s.max_real_exponent_per_s;
    errors[i] = s.exponent_error_per_s;
    stable[i] = s.verdict == floquet::Verdict::kStable;
  };
  bool stopped = false;
  for (std::size_t i : order) {
    evaluate(i, 0);
    if (!stable[i] && options.stop_at_first_unstable) {
      stopped = true;
      break;
    }
  }
  std::size_t recomputed = 0;
  if (options.decide_verdicts_first && !options.floquet.decide_verdict_early && !stopped) {
    // Recompute, with the caller's options, every point decided early that can hold the
    // largest exponent: candidates by decreasing upper bound e + c δ, each exact value raising
    // the lower bound that the remaining candidates must reach. Points that met the tolerance
    // in the first pass are already what brute force gives.
    const double c = kWorstPointErrorFactor;
    double best_lower = -std::numeric_limits<double>::infinity();
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isnan(exponents[i])) continue;
      best_lower = std::max(best_lower, exponents[i] - c * errors[i]);
      if (early[i]) candidates.push_back(i);  // the others already met the tolerance
    }
    auto upper = [&](std::size_t i) { return exponents[i] + c * errors[i]; };
    std::sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
      return upper(a) > upper(b) || (upper(a) == upper(b) && a < b);
    });
    for (std::size_t i : candidates) {
      if (upper(i) < best_lower) break;
      evaluate(i, 1);
      ++recomputed;
      best_lower = std::max(best_lower, exponents[i] - c * errors[i]);
    }
  }
  int unconverged = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isnan(exponents[i]) && !converged[i]) ++unconverged;
  }
  RobustStabilityResult r = SummarizeRobustStability(box, std::move(exponents), stable);
  r.unconverged = unconverged;
  r.recomputed = recomputed;
  return r;
}

RobustStabilityResult EvaluateRobustStabilityParallel(const NcvAmbDriveline& driveline,
                                                      const OperatingBoxKinematics& kinematics,
                                                      const control::AmbFeedback& feedback,
                                                      const floquet::FloquetOptions& options,
                                                      const parallel::Parallelism& parallelism) {
  const OperatingBox& box = kinematics.box;
  const std::size_t n = box.size();
  std::vector<PointStability> points(n);
  parallel::ParallelFor<StabilityWorkspace>(
      parallelism, n, [] { return StabilityWorkspace{}; },
      [&](std::size_t i, StabilityWorkspace& ws) {
        const DrivelinePeriodicPlant plant =
            driveline.Plant(box.Point(i), kinematics.cases[box.CaseOf(i)]);
        points[i] = EvaluatePointStability(plant, feedback, options, &ws);
      });
  std::vector<double> exponents(n);
  std::vector<bool> stable(n);
  int unconverged = 0;
  for (std::size_t i = 0; i < n; ++i) {
    exponents[i] = points[i].max_real_exponent_per_s;
    stable[i] = points[i].verdict == floquet::Verdict::kStable;
    if (!points[i].converged) ++unconverged;
  }
  RobustStabilityResult r = SummarizeRobustStability(box, std::move(exponents), stable);
  r.unconverged = unconverged;
  return r;
}

bool GainMapOptions::IsValid(std::string* error) const {
  if (kp_A_m.empty() || kd_A_s_m.empty()) {
    if (error) *error = "kp_A_m and kd_A_s_m must be non-empty";
    return false;
  }
  if (!controller.IsValid(error)) return false;
  return floquet.IsValid(error);
}

GainMapResult ComputeGainMap(const NcvAmbDriveline& driveline,
                             const OperatingBoxKinematics& kinematics,
                             const GainMapOptions& options,
                             const parallel::Parallelism& parallelism) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "GainMapOptions." + error);
  const int nr = static_cast<int>(options.kp_A_m.size());
  const int nc = static_cast<int>(options.kd_A_s_m.size());
  GainMapResult out;
  out.index = Eigen::MatrixXd::Constant(nr, nc, kNaN);
  out.worst_exponent_per_s = Eigen::MatrixXd::Constant(nr, nc, kNaN);
  out.robust = Eigen::MatrixXi::Zero(nr, nc);
  out.points_evaluated = Eigen::MatrixXi::Zero(nr, nc);
  const control::LevitationLimit lev =
      control::FindLevitationLimit(driveline.NominalPlant(0.0).stiffness, driveline.ambs());
  out.levitation_limit_kp_A_m = lev.kp_A_m;
  struct Ws {
    StabilityWorkspace stability;
  };
  parallel::ParallelFor<Ws>(
      parallelism, static_cast<std::size_t>(nr) * nc, [] { return Ws{}; },
      [&](std::size_t cell, Ws& ws) {
        const int i = static_cast<int>(cell / nc), j = static_cast<int>(cell % nc);
        control::AxisControllerOptions c = options.controller;
        c.pid.kp_A_m = options.kp_A_m[i];
        c.pid.kd_A_s_m = options.kd_A_s_m[j];
        const control::AmbFeedback fb = control::UniformFeedback(driveline.ambs(), c);
        const OperatingBoxKinematics own =
            DesignBoxKinematics(driveline, fb, kinematics, options.refine_base_speeds_rad_s);
        RobustStabilityOptions ro;
        ro.floquet = options.floquet;
        ro.decide_verdicts_first = true;  // S and the margin as brute force, cheaper
        ro.stop_at_first_unstable = options.verdict_only;
        ro.first_point_hint = CorrespondingPoint(kinematics.box, options.first_point_hint, own.box);
        const RobustStabilityResult r =
            EvaluateRobustStability(driveline, own, fb, ro, &ws.stability);
        out.points_evaluated(i, j) = static_cast<int>(r.evaluated);
        out.robust(i, j) = r.robustly_stable ? 1 : 0;
        if (r.complete) {
          out.index(i, j) = r.index;
          out.worst_exponent_per_s(i, j) = r.worst_exponent_per_s;
        }
      });
  return out;
}

bool RobustRegionOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (kp_A_m.empty()) return fail("kp_A_m must be non-empty");
  for (double kp : kp_A_m) {
    if (!(kp > 0) || !std::isfinite(kp)) return fail("kp_A_m entries must be > 0 and finite");
  }
  if (!(kd_min_A_s_m > 0) || !(kd_max_A_s_m > kd_min_A_s_m) || !std::isfinite(kd_max_A_s_m)) {
    return fail("kd_min_A_s_m > 0 and kd_max_A_s_m > kd_min_A_s_m (finite)");
  }
  if (coarse_points < 2) return fail("coarse_points must be >= 2");
  if (!(kd_relative_tolerance > 0)) return fail("kd_relative_tolerance must be > 0");
  if (!controller.IsValid(error)) return false;
  return floquet.IsValid(error);
}

std::vector<RobustRow> TraceRobustRegion(const NcvAmbDriveline& driveline,
                                         const OperatingBoxKinematics& kinematics,
                                         const RobustRegionOptions& options,
                                         const parallel::Parallelism& parallelism) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "RobustRegionOptions." + error);
  std::vector<RobustRow> rows(options.kp_A_m.size());
  struct Ws {
    StabilityWorkspace stability;
  };
  parallel::ParallelFor<Ws>(
      parallelism, rows.size(), [] { return Ws{}; },
      [&](std::size_t row, Ws& ws) {
        RobustRow& out = rows[row];
        out.kp_A_m = options.kp_A_m[row];
        // The hint is per row (not per thread), so the row's result and cost do not depend
        // on which thread ran which row before.
        // The last unstable point as (kinematic case, speed): designs may have their own boxes.
        std::size_t hint_case = kNone;
        double hint_speed_rad_s = 0.0;
        auto robust_at = [&](double kd) {
          control::AxisControllerOptions c = options.controller;
          c.pid.kp_A_m = out.kp_A_m;
          c.pid.kd_A_s_m = kd;
          const control::AmbFeedback fb = control::UniformFeedback(driveline.ambs(), c);
          const OperatingBoxKinematics own =
              DesignBoxKinematics(driveline, fb, kinematics, options.refine_base_speeds_rad_s);
          RobustStabilityOptions ro;
          ro.floquet = options.floquet;
          ro.floquet.decide_verdict_early = true;  // only verdicts are asked
          ro.stop_at_first_unstable = true;
          ro.first_point_hint =
              hint_case == kNone ? kNone : NearestPointInCase(own.box, hint_case, hint_speed_rad_s);
          const RobustStabilityResult r =
              EvaluateRobustStability(driveline, own, fb, ro, &ws.stability);
          if (r.first_unstable_point != kNone) {
            hint_case = own.box.CaseOf(r.first_unstable_point);
            hint_speed_rad_s = own.box.Point(r.first_unstable_point).speed_rad_s;
          }
          ++out.designs_evaluated;
          out.points_evaluated += r.evaluated;
          return r.robustly_stable;
        };
        const int n = options.coarse_points;
        std::vector<double> kd(n);
        std::vector<bool> ok(n);
        const double a = std::log(options.kd_min_A_s_m), b = std::log(options.kd_max_A_s_m);
        for (int i = 0; i < n; ++i) {
          kd[i] = i == 0       ? options.kd_min_A_s_m
                  : i == n - 1 ? options.kd_max_A_s_m
                               : std::exp(a + (b - a) * i / (n - 1));
          ok[i] = robust_at(kd[i]);
        }
        // Bisect a bracket [lo, hi] with ok(lo) != ok(hi); returns the robust end.
        auto bisect = [&](double lo, double hi, bool ok_lo) {
          while (hi / lo > 1.0 + options.kd_relative_tolerance) {
            const double mid = std::sqrt(lo * hi);
            if (robust_at(mid) == ok_lo) {
              lo = mid;
            } else {
              hi = mid;
            }
          }
          return ok_lo ? lo : hi;
        };
        for (int i = 0; i < n;) {
          if (!ok[i]) {
            ++i;
            continue;
          }
          const double lo = i == 0 ? kd[0] : bisect(kd[i - 1], kd[i], false);
          int j = i;
          while (j + 1 < n && ok[j + 1]) ++j;
          const double hi = j == n - 1 ? kd[n - 1] : bisect(kd[j], kd[j + 1], true);
          out.kd_intervals_A_s_m.push_back({lo, hi});
          i = j + 1;
        }
      });
  return rows;
}

std::vector<NominalMode> NominalModalSummary(const NcvAmbDriveline& driveline,
                                             const control::AmbFeedback& feedback) {
  const control::SecondOrderPlant p = driveline.NominalPlant(0.0);
  std::vector<int> ti, ai, bi;  // torsion, axial and lateral basis modes
  for (int i = 0; i < driveline.num_modes(); ++i) {
    const model::ModeKind kind = driveline.basis_mode_kinds()[i];
    (kind == model::ModeKind::kTorsional ? ti
     : kind == model::ModeKind::kAxial   ? ai
                                         : bi)
        .push_back(i);
  }
  auto sub = [](const Eigen::MatrixXd& a, const std::vector<int>& idx) {
    Eigen::MatrixXd s(idx.size(), idx.size());
    for (std::size_t r = 0; r < idx.size(); ++r) {
      for (std::size_t c = 0; c < idx.size(); ++c) s(r, c) = a(idx[r], idx[c]);
    }
    return s;
  };
  std::vector<NominalMode> out;
  // Torsion and axial blocks: no AMB acts on them at zero misalignment (the radial AMBs see
  // neither twist nor axial motion), so their modes are the structure's.
  auto structural_modes = [&](const std::vector<int>& idx, const char* kind) {
    if (idx.empty()) return;
    const Eigen::MatrixXd m = sub(p.mass, idx), c = sub(p.damping, idx), k = sub(p.stiffness, idx);
    const int nt = static_cast<int>(idx.size());
    Eigen::MatrixXd e = Eigen::MatrixXd::Identity(2 * nt, 2 * nt),
                    a = Eigen::MatrixXd::Zero(2 * nt, 2 * nt);
    e.bottomRightCorner(nt, nt) = m;
    a.topRightCorner(nt, nt).setIdentity();
    a.bottomLeftCorner(nt, nt) = -k;
    a.bottomRightCorner(nt, nt) = -c;
    for (const std::complex<double>& l : control::DescriptorEigenvalues(e, a)) {
      if (l.imag() > 0) out.push_back({kind, l.imag() / (2 * units::kPi), -l.real() / std::abs(l)});
    }
  };
  structural_modes(ti, "torsion");
  structural_modes(ai, "axial");
  // Bending: the closed loop on the bending basis modes only.
  control::SecondOrderPlant pb{sub(p.mass, bi), sub(p.damping, bi), sub(p.stiffness, bi)};
  control::AmbFeedback fb = feedback;
  for (control::AmbPlacement& amb : fb.ambs) {
    Eigen::MatrixXd act(2, bi.size()), sen(2, bi.size());
    for (std::size_t c = 0; c < bi.size(); ++c) {
      act.col(c) = amb.actuator_rows.col(bi[c]);
      sen.col(c) = amb.sensor_rows.col(bi[c]);
    }
    amb.actuator_rows = act;
    amb.sensor_rows = sen;
  }
  const control::ClosedLoop loop = control::AssembleClosedLoop(pb, fb);
  std::vector<NominalMode> bending;
  for (const control::ClosedLoopMode& m : control::ClosedLoopModes(loop)) {
    if (m.frequency_hz <= 0 || m.damping_ratio >= 0.999) continue;
    // y–z pairs are degenerate at Ω = 0: list each pair once.
    if (!bending.empty() &&
        std::abs(bending.back().frequency_hz - m.frequency_hz) <= 1e-6 * m.frequency_hz) {
      continue;
    }
    bending.push_back({"bending", m.frequency_hz, m.damping_ratio});
  }
  out.insert(out.end(), bending.begin(), bending.end());
  std::stable_sort(out.begin(), out.end(), [](const NominalMode& a, const NominalMode& b) {
    return a.kind != b.kind ? a.kind < b.kind : a.frequency_hz < b.frequency_hz;
  });
  return out;
}

bool BendingDampingFloor::AtFloor(double tolerance) const {
  if (!found) return false;
  const double tol = tolerance * std::abs(damping_ratio);
  return std::abs(scaled_min_ratio - damping_ratio) <= tol &&
         std::abs(scaled_max_ratio - damping_ratio) <= tol;
}

BendingDampingFloor FindBendingDampingFloor(
    const std::vector<NominalMode>& modes,
    const std::function<std::vector<NominalMode>(double scale)>& scaled, double gain_scale) {
  BendingDampingFloor f;
  f.gain_scale = gain_scale;
  for (const NominalMode& m : modes) {
    if (m.kind == "bending" && (!f.found || m.damping_ratio < f.damping_ratio)) {
      f.found = true;
      f.frequency_hz = m.frequency_hz;
      f.damping_ratio = m.damping_ratio;
    }
  }
  if (!f.found) return f;
  f.scaled_min_ratio = f.scaled_max_ratio = f.damping_ratio;
  for (const double s : {1.0 / gain_scale, gain_scale}) {
    const std::vector<NominalMode> at_scale = scaled(s);
    const NominalMode* nearest = nullptr;
    for (const NominalMode& m : at_scale) {
      if (m.kind != "bending") continue;
      if (!nearest || std::abs(m.frequency_hz - f.frequency_hz) <
                          std::abs(nearest->frequency_hz - f.frequency_hz)) {
        nearest = &m;
      }
    }
    // Vanished (overdamped, or moved by more than a fifth in frequency, so that the nearest
    // mode is another one) under the scaled gains: the gains move it as far as can be.
    const bool same = nearest != nullptr &&
                      std::abs(nearest->frequency_hz - f.frequency_hz) <= 0.2 * f.frequency_hz;
    const double z = same ? nearest->damping_ratio : 1.0;
    f.scaled_min_ratio = std::min(f.scaled_min_ratio, z);
    f.scaled_max_ratio = std::max(f.scaled_max_ratio, z);
  }
  return f;
}

double TorsionDecayFloor(const std::vector<NominalMode>& modes) {
  double floor = -std::numeric_limits<double>::infinity();
  for (const NominalMode& m : modes) {
    if (m.kind != "torsion") continue;
    const double z = m.damping_ratio;
    const double wn = 2 * units::kPi * m.frequency_hz / std::sqrt(std::max(1e-300, 1 - z * z));
    floor = std::max(floor, -z * wn);
  }
  return floor;
}

}  // namespace design::robust
