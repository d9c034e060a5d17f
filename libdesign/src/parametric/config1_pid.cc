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
constexpr double kTwoPi = 2 * units::kPi;
}  // namespace

std::vector<double> PlacedDriveline::amb_positions_m() const {
  std::vector<double> x;
  for (const robust::AmbSite& site : driveline->spec().ambs) x.push_back(site.at.x_m);
  return x;
}

PidStudyModel::PidStudyModel(const robust::NcvAmbDrivelineSpec& spec,
                             const robust::OperatingBox& box,
                             control::AxisControllerOptions base_controller, Criteria criteria,
                             floquet::FloquetOptions floquet,
                             const parallel::Parallelism& parallelism)
    : spec_(spec),
      box_(box),
      base_controller_(std::move(base_controller)),
      criteria_(std::move(criteria)),
      floquet_(floquet) {
  // The sweep's base speeds are the box's (the refinement adds critical and peak speeds).
  if (criteria_.imbalance) criteria_.imbalance_sweep.speeds_rad_s = box.speeds_rad_s;
  base_ = Build(spec_, parallelism);
}

PlacedDriveline PidStudyModel::Build(const robust::NcvAmbDrivelineSpec& spec,
                                     const parallel::Parallelism& parallelism) const {
  PlacedDriveline p;
  p.driveline = std::make_unique<robust::NcvAmbDriveline>(spec);
  p.kinematics = robust::ComputeBoxKinematics(*p.driveline, box_, parallelism);
  if (criteria_.imbalance) {
    if (criteria_.imbalance_static_correction && !spec.static_correction) {
      robust::NcvAmbDrivelineSpec corrected = spec;
      corrected.static_correction = true;
      p.corrected = std::make_unique<robust::NcvAmbDriveline>(corrected);
    }
    p.excitation = robust::ReferenceExcitation(p.imbalance_driveline().fe_model(),
                                               criteria_.reference_imbalance);
  }
  const control::LevitationLimit lev =
      control::FindLevitationLimit(p.driveline->NominalPlant(0.0).stiffness, p.driveline->ambs());
  p.levitation_kp_A_m = lev.kp_A_m;
  return p;
}

std::unique_ptr<PlacedDriveline> PidStudyModel::Place(
    const std::vector<double>& positions_m) const {
  DESIGN_THROW_UNLESS(positions_m.size() == spec_.ambs.size(),
                      "PidStudyModel::Place: one position per AMB expected (" +
                          std::to_string(spec_.ambs.size()) + ")");
  robust::NcvAmbDrivelineSpec spec = spec_;
  for (std::size_t k = 0; k < positions_m.size(); ++k) spec.ambs[k].at.x_m = positions_m[k];
  // Moving an AMB moves the bending pairs past the torsion modes: where N would split a pair,
  // the placement keeps the whole pair (N + 1 modes) rather than being refused.
  spec.complete_repeated_groups = true;
  std::string error;
  DESIGN_THROW_UNLESS(spec.IsValid(&error), "AMB placement: " + error);
  return std::make_unique<PlacedDriveline>(Build(spec, parallel::Parallelism{1}));
}

control::AxisControllerOptions PidStudyModel::Controller(double kp, double kd, double ki) const {
  control::AxisControllerOptions c = base_controller_;
  c.pid.kp_A_m = kp;
  c.pid.kd_A_s_m = kd;
  if (ki > 0) c.pid.ki_A_m_s = ki;
  return c;
}

robust::DrivelineOperatingPoint PidStudyModel::Point(const CriticalPoint& p) const {
  robust::OperatingBox b = base_.kinematics.box;
  b.speeds_rad_s = {p.speed_rad_s};
  return b.Point(p.case_index);  // one speed: the point index is the case index
}

DesignMetrics PidStudyModel::Evaluate(const control::AxisControllerOptions& controller,
                                      const std::vector<CriticalPoint>& points,
                                      robust::StabilityWorkspace* workspace) const {
  return Evaluate(base_, controller, points, workspace);
}

DesignMetrics PidStudyModel::Evaluate(const PlacedDriveline& placed,
                                      const control::AxisControllerOptions& controller,
                                      const std::vector<CriticalPoint>& points,
                                      robust::StabilityWorkspace* workspace) const {
  const robust::NcvAmbDriveline& driveline = *placed.driveline;
  DesignMetrics m;
  const control::AmbFeedback fb = control::UniformFeedback(driveline.ambs(), controller);
  m.kp_over_levitation = controller.pid.kp_A_m / placed.levitation_kp_A_m;
  m.worst_exponent_per_s = -std::numeric_limits<double>::infinity();
  const std::vector<double>& base = criteria_.tracked_base_speeds_rad_s;
  // The design's own zone points (tracking only).
  const std::vector<double> zones =
      base.empty() ? std::vector<double>{}
                   : ZoneSpeeds(robust::RefineSpeedsAtCombinations(driveline, fb, base), base);
  for (std::size_t i = 0; i < points.size(); ++i) {
    CriticalPoint p = points[i];
    p.speed_rad_s = TrackedSpeed(p.speed_rad_s, base, zones, criteria_.track_fraction);
    m.speeds_rad_s.push_back(p.speed_rad_s);
    const robust::DrivelinePeriodicPlant plant =
        driveline.Plant(Point(p), placed.kinematics.cases[p.case_index]);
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
    const control::ClosedLoop loop = control::AssembleClosedLoop(driveline.NominalPlant(speed), fb);
    m.peak_sensitivity =
        std::max(m.peak_sensitivity, control::AxisSensitivities(loop, omegas).worst_peak_magnitude);
  }
  m.min_bending_damping_ratio = std::numeric_limits<double>::infinity();
  for (const robust::NominalMode& mode : robust::NominalModalSummary(driveline, fb)) {
    if (mode.kind == "bending") {
      m.min_bending_damping_ratio = std::min(m.min_bending_damping_ratio, mode.damping_ratio);
    }
  }
  // No underdamped bending mode at all: every bending mode is overdamped, which meets any bound.
  if (std::isinf(m.min_bending_damping_ratio)) m.min_bending_damping_ratio = 1.0;
  if (criteria_.imbalance) {
    const robust::NcvAmbDriveline& d = placed.imbalance_driveline();
    m.sweep = robust::EvaluateAmbImbalance(d, control::UniformFeedback(d.ambs(), controller),
                                           placed.excitation, criteria_.imbalance_sweep);
    // No steady state without stability: NaN, which the driver's NaN policy moves away from.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.max_current_ratio = m.sweep.stable ? m.sweep.max_current_ratio : nan;
    m.max_force_ratio = m.sweep.stable ? m.sweep.max_force_ratio : nan;
  }
  if (criteria_.placement) {
    m.placement = robust::EvaluateFrequencyPlacement(driveline, fb, criteria_.placement_options);
    m.min_frequency_separation = std::min(m.placement.min_separation, kNoModeSeparation);
  }
  return m;
}

double PidStudyModel::Objective(const DesignMetrics& m) const {
  return m.worst_exponent_per_s / criteria_.exponent_scale_per_s +
         criteria_.tie_break_weight * m.peak_sensitivity;
}

std::vector<double> GainSpace::Positions(const std::vector<double>& baseline,
                                         const std::vector<double>& x) const {
  std::vector<double> p = baseline;
  for (std::size_t k = 0; k < amb_positions.size(); ++k) {
    p.at(amb_positions[k].amb) = x.at(num_gains() + k);
  }
  return p;
}

double PlacementClearance(const robust::NcvAmbDrivelineSpec& spec,
                          const std::vector<double>& positions_m, const PlacementLimits& limits) {
  std::vector<robust::AmbSite> ambs = spec.ambs;
  for (std::size_t k = 0; k < ambs.size(); ++k) ambs[k].at.x_m = positions_m.at(k);
  return AmbPlacementClearance(spec.rotor, ambs, limits);
}

DesignProblem MakeDesignProblem(const PidStudyModel& model, const GainSpace& space,
                                const std::vector<double>& initial, bool refine_speeds) {
  using optimize::Bound;
  using optimize::Scaling;
  DesignProblem p;
  p.baseline.driveline = DrivelineFromNcvSpec(model.driveline().spec(), model.base_controller());
  p.variables = {{"kp",
                  VariableKind::kProportionalGain,
                  "",
                  {},
                  space.kp_lower_A_m,
                  space.kp_upper_A_m,
                  Scaling::kLog,
                  initial.at(0)},
                 {"kd",
                  VariableKind::kDerivativeGain,
                  "",
                  {},
                  space.kd_lower_A_s_m,
                  space.kd_upper_A_s_m,
                  Scaling::kLog,
                  initial.at(1)}};
  if (space.ki_free) {
    p.variables.push_back({"ki",
                           VariableKind::kIntegralGain,
                           "",
                           {},
                           space.ki_lower_A_m_s,
                           space.ki_upper_A_m_s,
                           Scaling::kLog,
                           initial.at(2)});
  }
  const std::vector<robust::AmbSite>& sites = model.driveline().spec().ambs;
  for (std::size_t k = 0; k < space.amb_positions.size(); ++k) {
    const AmbPositionRange& r = space.amb_positions[k];
    DESIGN_THROW_UNLESS(r.amb < sites.size(), "GainSpace.amb_positions[" + std::to_string(k) +
                                                  "]: no AMB " + std::to_string(r.amb));
    const std::string& name = sites[r.amb].name;
    p.variables.push_back({name + "_position",
                           VariableKind::kAmbPosition,
                           name,
                           {},
                           r.lower_m,
                           r.upper_m,
                           Scaling::kLinear,
                           initial.at(space.num_gains() + k)});
  }
  const Criteria& c = model.criteria();
  p.objective = {"worst_floquet_exponent_per_s", optimize::Sense::kMinimize,
                 c.exponent_scale_per_s};
  p.objective_terms = {
      {"ncv_peak_sensitivity", optimize::Sense::kMinimize, 1.0, c.tie_break_weight}};
  p.constraints = {
      {"ncv_levitation_ratio", Bound::kGreaterEqual, c.levitation_factor, 0.1},
      {"ncv_min_bending_damping_ratio", Bound::kGreaterEqual, c.min_bending_damping_ratio, 1e-3},
      {"ncv_peak_sensitivity", Bound::kLessEqual, c.max_peak_sensitivity, 0.1}};
  if (c.max_current_ratio > 0) {
    p.constraints.push_back(
        {"ncv_max_amb_current_ratio", Bound::kLessEqual, c.max_current_ratio, 0.1});
  }
  if (c.max_force_ratio > 0) {
    p.constraints.push_back({"ncv_max_amb_force_ratio", Bound::kLessEqual, c.max_force_ratio, 0.1});
  }
  if (c.min_frequency_separation > 0) {
    p.constraints.push_back(
        {"ncv_min_frequency_separation", Bound::kGreaterEqual, c.min_frequency_separation, 0.01});
  }
  if (!space.amb_positions.empty()) {
    p.constraints.push_back({"amb_placement_clearance_m", Bound::kGreaterEqual, 0.0, 0.05});
    p.refuse_misplaced_ambs = true;
  }
  EvaluatorSettings& s = p.settings;
  s.robust.box = model.box();
  s.robust.refine_speeds = refine_speeds;
  s.robust.floquet = model.floquet();
  s.robust.track_critical_points = !c.tracked_base_speeds_rad_s.empty();
  s.robust.track_fraction = c.track_fraction;
  s.placement = space.placement;
  s.sensitivity_speeds_rad_s = c.sensitivity_speeds_rad_s;
  s.sensitivity_low_Hz = c.sensitivity_low_hz;
  s.sensitivity_high_Hz = c.sensitivity_high_hz;
  s.sensitivity_points = c.sensitivity_points;
  s.imbalance = c.reference_imbalance;
  s.imbalance_sweep = c.imbalance_sweep;  // its speeds are the box's (PidStudyModel)
  s.imbalance_static_correction = c.imbalance_static_correction;
  s.frequency_placement = c.placement_options;
  return p;
}

}  // namespace design::parametric::config1_pid
