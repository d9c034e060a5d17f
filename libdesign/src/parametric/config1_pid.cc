// The Configuration I PID design problem: see design/parametric/config1_pid.h. Moved from the
// `pid_optimization` study kind unchanged (the study's results are bit-identical).

#include "design/parametric/config1_pid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "design/control/frequency_response.h"
#include "design/control/levitation.h"
#include "design/core/error.h"
#include "design/core/units.h"

namespace design::parametric::config1_pid {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
}  // namespace

PidStudyModel::PidStudyModel(const robust::NcvAmbDrivelineSpec& spec,
                             const robust::OperatingBox& box,
                             control::AxisControllerOptions base_controller, Criteria criteria,
                             floquet::FloquetOptions floquet,
                             const parallel::Parallelism& parallelism)
    : driveline_(std::make_unique<robust::NcvAmbDriveline>(spec)),
      base_(std::move(base_controller)),
      criteria_(std::move(criteria)),
      floquet_(floquet) {
  kinematics_ = robust::ComputeBoxKinematics(*driveline_, box, parallelism);
  if (criteria_.imbalance) {
    if (criteria_.imbalance_static_correction && !spec.static_correction) {
      robust::NcvAmbDrivelineSpec corrected = spec;
      corrected.static_correction = true;
      corrected_ = std::make_unique<robust::NcvAmbDriveline>(corrected);
    }
    // The sweep's base speeds are the box's (the refinement adds critical and peak speeds).
    criteria_.imbalance_sweep.speeds_rad_s = box.speeds_rad_s;
    excitation_ = robust::ReferenceExcitation(imbalance_driveline().fe_model(),
                                              criteria_.reference_imbalance);
  }
  const control::LevitationLimit lev =
      control::FindLevitationLimit(driveline_->NominalPlant(0.0).stiffness, driveline_->ambs());
  levitation_kp_ = lev.kp_A_m;
}

control::AxisControllerOptions PidStudyModel::Controller(double kp, double kd, double ki) const {
  control::AxisControllerOptions c = base_;
  c.pid.kp_A_m = kp;
  c.pid.kd_A_s_m = kd;
  if (ki > 0) c.pid.ki_A_m_s = ki;
  return c;
}

robust::DrivelineOperatingPoint PidStudyModel::Point(const CriticalPoint& p) const {
  robust::OperatingBox b = kinematics_.box;
  b.speeds_rad_s = {p.speed_rad_s};
  return b.Point(p.case_index);  // one speed: the point index is the case index
}

DesignMetrics PidStudyModel::Evaluate(const control::AxisControllerOptions& controller,
                                      const std::vector<CriticalPoint>& points,
                                      robust::StabilityWorkspace* workspace) const {
  DesignMetrics m;
  const control::AmbFeedback fb = control::UniformFeedback(driveline_->ambs(), controller);
  m.kp_over_levitation = controller.pid.kp_A_m / levitation_kp_;
  m.worst_exponent_per_s = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const robust::DrivelinePeriodicPlant plant =
        driveline_->Plant(Point(points[i]), kinematics_.cases[points[i].case_index]);
    const robust::PointStability s = robust::EvaluatePointStability(plant, fb, floquet_, workspace);
    m.exponents_per_s.push_back(s.max_real_exponent_per_s);
    if (!(s.max_real_exponent_per_s <= m.worst_exponent_per_s)) {  // NaN propagates
      m.worst_exponent_per_s = s.max_real_exponent_per_s;
      m.worst_point = i;
    }
  }
  // Nominal loop: sensitivity peaks per axis (ISO 14839-3) at the listed speeds.
  std::vector<double> omegas =
      control::LogSpace(kTwoPi * criteria_.sensitivity_low_hz,
                        kTwoPi * criteria_.sensitivity_high_hz, criteria_.sensitivity_points);
  m.peak_sensitivity = 0.0;
  for (double speed : criteria_.sensitivity_speeds_rad_s) {
    const control::ClosedLoop loop =
        control::AssembleClosedLoop(driveline_->NominalPlant(speed), fb);
    m.peak_sensitivity =
        std::max(m.peak_sensitivity, control::AxisSensitivities(loop, omegas).worst_peak_magnitude);
  }
  m.min_bending_damping_ratio = std::numeric_limits<double>::infinity();
  for (const robust::NominalMode& mode : robust::NominalModalSummary(*driveline_, fb)) {
    if (mode.kind == "bending") {
      m.min_bending_damping_ratio = std::min(m.min_bending_damping_ratio, mode.damping_ratio);
    }
  }
  // No underdamped bending mode at all: every bending mode is overdamped, which meets any bound.
  if (std::isinf(m.min_bending_damping_ratio)) m.min_bending_damping_ratio = 1.0;
  if (criteria_.imbalance) {
    const robust::NcvAmbDriveline& d = imbalance_driveline();
    m.sweep = robust::EvaluateAmbImbalance(d, control::UniformFeedback(d.ambs(), controller),
                                           excitation_, criteria_.imbalance_sweep);
    // No steady state without stability: NaN, which the driver's NaN policy moves away from.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.max_current_ratio = m.sweep.stable ? m.sweep.max_current_ratio : nan;
    m.max_force_ratio = m.sweep.stable ? m.sweep.max_force_ratio : nan;
  }
  if (criteria_.placement) {
    m.placement = robust::EvaluateFrequencyPlacement(*driveline_, fb, criteria_.placement_options);
    m.min_frequency_separation = std::min(m.placement.min_separation, kNoModeSeparation);
  }
  return m;
}

double PidStudyModel::Objective(const DesignMetrics& m) const {
  return m.worst_exponent_per_s / criteria_.exponent_scale_per_s +
         criteria_.tie_break_weight * m.peak_sensitivity;
}

namespace {

class PidEvaluator final : public optimize::Evaluator {
 public:
  PidEvaluator(const PidStudyModel& model, const std::vector<CriticalPoint>& points, bool ki_free)
      : model_(model), points_(points), ki_free_(ki_free) {}
  void Evaluate(const optimize::DesignPoint& x, optimize::Evaluation* out) override {
    const control::AxisControllerOptions c =
        model_.Controller(x.continuous[0], x.continuous[1], ki_free_ ? x.continuous[2] : -1.0);
    const DesignMetrics m = model_.Evaluate(c, points_, &workspace_);
    out->objectives = {m.worst_exponent_per_s, m.peak_sensitivity};
    out->constraints = {m.kp_over_levitation, m.min_bending_damping_ratio, m.peak_sensitivity};
    const Criteria& cr = model_.criteria();
    if (cr.max_current_ratio > 0) out->constraints.push_back(m.max_current_ratio);
    if (cr.max_force_ratio > 0) out->constraints.push_back(m.max_force_ratio);
    if (cr.min_frequency_separation > 0) out->constraints.push_back(m.min_frequency_separation);
  }

 private:
  const PidStudyModel& model_;
  const std::vector<CriticalPoint>& points_;
  bool ki_free_;
  robust::StabilityWorkspace workspace_;
};

}  // namespace

optimize::Problem MakeProblem(const PidStudyModel& model, const GainSpace& space,
                              const std::vector<CriticalPoint>& points,
                              const std::vector<double>& initial) {
  using optimize::Scaling;
  optimize::Problem p;
  p.space.continuous = {
      {"kp", "A/m", space.kp_lower_A_m, space.kp_upper_A_m, Scaling::kLog, initial.at(0)},
      {"kd", "A*s/m", space.kd_lower_A_s_m, space.kd_upper_A_s_m, Scaling::kLog, initial.at(1)}};
  if (space.ki_free) {
    p.space.continuous.push_back({"ki", "A/(m*s)", space.ki_lower_A_m_s, space.ki_upper_A_m_s,
                                  Scaling::kLog, initial.at(2)});
  }
  const Criteria& c = model.criteria();
  p.objectives = {
      {"worst_exponent", "1/s", optimize::Sense::kMinimize, c.exponent_scale_per_s, 1.0},
      {"tie_break_peak_sensitivity", "", optimize::Sense::kMinimize, 1.0, c.tie_break_weight}};
  p.constraints = {
      {"kp_over_levitation_limit", "", optimize::Bound::kGreaterEqual, c.levitation_factor, 0.1},
      {"min_bending_damping_ratio", "", optimize::Bound::kGreaterEqual, c.min_bending_damping_ratio,
       1e-3},
      {"peak_sensitivity", "", optimize::Bound::kLessEqual, c.max_peak_sensitivity, 0.1}};
  // Same order as PidEvaluator pushes them.
  if (c.max_current_ratio > 0) {
    p.constraints.push_back(
        {"max_current_ratio", "", optimize::Bound::kLessEqual, c.max_current_ratio, 0.1});
  }
  if (c.max_force_ratio > 0) {
    p.constraints.push_back(
        {"max_force_ratio", "", optimize::Bound::kLessEqual, c.max_force_ratio, 0.1});
  }
  if (c.min_frequency_separation > 0) {
    p.constraints.push_back({"min_frequency_separation", "", optimize::Bound::kGreaterEqual,
                             c.min_frequency_separation, 0.01});
  }
  const bool ki_free = space.ki_free;
  p.make_evaluator = [&model, &points, ki_free]() -> std::unique_ptr<optimize::Evaluator> {
    return std::make_unique<PidEvaluator>(model, points, ki_free);
  };
  return p;
}

}  // namespace design::parametric::config1_pid
