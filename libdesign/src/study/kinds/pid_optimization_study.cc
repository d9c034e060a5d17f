// The `pid_optimization` study: Configuration I (thesis Ch. 4) PID gains chosen by optimisation
// instead of "by eye" from the Fig. 4.3 map (Ch. 4.4.1).
//
// The robust margin of a design is the worst Floquet exponent over the operating box (Eq. 4.28:
// max Re λ; < 0 is robustly stable). One full coarse box costs ~35–75 s on 2 cores, so the
// optimiser never sees the full box. It works on a small *critical set* of operating points and
// an outer active-set loop (outer approximation of a semi-infinite constraint) keeps that set
// honest:
//   round 0   the start design (Table 4.5) over the full box; the critical set is its worst
//             points;
//   round r   minimise over the critical set (NLopt, derivative-free, multistart), then verify
//             the optimum over the full box (speeds refined at the optimum's own combination
//             speeds); if the full-box worst exceeds the critical-set worst by more than the
//             agreement tolerance, add the full box's worst points to the set and repeat.
// The loop is the library's robust driver (parametric::SolveRobustDesign); this file gives it
// the Configuration I problem and a journalled full-box verification. The result says how many
// full-box verifications it took and whether they agreed.
//
// Objective. The worst exponent of a stable design is often set by a mode the AMBs cannot move
// (the torsion mode on the load inertia, ≈ −ζ_φ ω ≈ −0.049 1/s; AMBs act laterally) — a plateau.
// F = worst/σ + w × (peak sensitivity) with a small w: off the plateau the exponent dominates
// (σ = 0.01 1/s, w = 0.01: one unit of sensitivity is worth 1e-4 1/s of exponent); on it the
// tie-break prefers the design with the lower peak sensitivity (ISO 14839-3). Constraints:
// k_p ≥ 1.2 × levitation limit, nominal bending damping ≥ bound, peak sensitivity ≤ 3 (zone A).
// The worst case over points is a max (kinked), so the drivers are derivative-free: COBYLA
// (native inequality constraints) from several Latin-hypercube starts for globality.
//
// Map. A (kp, kd) grid over the design space with both designs marked, each design judged
// either over the final critical set ([map] over = "critical_set": seconds, but its "stable"
// is not robust stability) or over its full box exactly as a verification judges a design
// (over = "full_box": S of Eq. 4.29 per design through robust::EvaluateRobustStability, with
// its verdict-only early stop; minutes). One journalled sweep point per design either way.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "design/analysis/modes.h"
#include "design/control/closed_loop.h"
#include "design/control/closed_loop_modes.h"
#include "design/control/eigenvalue_tracking.h"
#include "design/control/frequency_response.h"
#include "design/control/levitation.h"
#include "design/core/error.h"
#include "design/core/units.h"
#include "design/optimize/optimize.h"
#include "design/parametric/config1_pid.h"
#include "design/parametric/robust_design_problem.h"
#include "design/study/configuration_one.h"
#include "design/study/kinds.h"
#include "design/study/results/pid_optimization.h"
#include "design/study/sweep.h"
#include "ncv_amb_input.h"

namespace design::study {
namespace pid_optimization = parametric::config1_pid;

namespace {

using pid_optimization::CriticalPoint;
using pid_optimization::DesignMetrics;
using pid_optimization::PidStudyModel;
using pid_optimization::PlacedDriveline;

using units::kPi;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kRadSToRpm = 60.0 / (2 * kPi);

/// What the (kp, kd) map evaluates each design over ([map] over).
enum class MapDomain { kCriticalSet, kFullBox };

struct Inputs {
  robust::NcvAmbDrivelineSpec driveline = study::ConfigurationOneSpec();
  control::AxisControllerOptions controller{};  // the reference (Table 4.5) and start design
  robust::OperatingBox box{};
  bool refine_speeds{true};
  floquet::FloquetOptions floquet{};
  pid_optimization::Criteria criteria{};
  pid_optimization::GainSpace space{};
  optimize::NloptAlgorithm algorithm{optimize::NloptAlgorithm::kCobyla};
  int starts{4};
  int max_evaluations{60};
  double initial_step{0.1};
  double x_tolerance{1e-3};
  std::uint64_t seed{1};
  int initial_points{8};
  int points_added{4};
  double agreement_tolerance_per_s{1e-3};
  int max_rounds{4};
  int map_count{6};
  /// Where the map's designs are judged: the final critical set (cheap: seconds) or, as the
  /// study verifies a design, the full box with its own refined speeds (S of Eq. 4.29).
  MapDomain map_over{MapDomain::kCriticalSet};
  /// Full-box map only: stop each design at its first unstable point (S and the margin are
  /// then only known for robustly stable designs).
  bool map_verdict_only{false};
  /// Map axes' ends [A/m], [A s/m]; empty: the design space's bounds.
  std::vector<double> map_kp_A_m, map_kd_A_s_m;
};

/// The full-box verification of one design.
struct FullBox {
  bool complete{false};
  SweepResult sweep;
  robust::OperatingBox box;
  std::vector<double> exponents;  ///< per box index
  double index{0.0};              ///< S
  double worst{0.0};
  std::size_t worst_point{0};
  std::size_t unstable{0};
};

std::string Format(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

class PidOptimizationStudy final : public PreparedStudy {
  /// The study's robust problem for parametric::SolveRobustDesign: over the critical set, the
  /// design layer's problem (config1_pid::MakeDesignProblem: the one design_optimization solves,
  /// evaluated by the named evaluators), and the journalled full-box verification, each kept in
  /// `boxes` by tag.
  class PidRobustProblem final : public parametric::RobustDesignProblem {
   public:
    PidRobustProblem(const PidOptimizationStudy& study, RunContext& context,
                     const PidStudyModel& model, const parametric::DesignProblem& design,
                     std::map<std::string, FullBox>* boxes)
        : study_(study),
          context_(context),
          model_(model),
          grid_(design, registry_, options_),
          boxes_(boxes) {}
    optimize::Problem Problem(const std::vector<CriticalPoint>& critical,
                              const std::vector<double>& start) const override {
      return grid_.Problem(critical, start);
    }
    parametric::GridVerification Verify(const std::vector<double>& x,
                                        const std::string& tag) const override {
      FullBox& fb = (*boxes_)[tag];
      parametric::GridVerification v;
      const std::unique_ptr<PlacedDriveline> placed = study_.Place(model_, x);
      v.complete = study_.VerifyFullBox(context_, model_, placed ? *placed : model_.baseline(),
                                        study_.Controller(model_, x), tag, &fb);
      if (!v.complete) return v;
      const std::size_t ns = fb.box.speeds_rad_s.size();
      for (std::size_t i = 0; i < fb.box.size(); ++i) {
        v.points.push_back({fb.box.speeds_rad_s[i % ns], fb.box.CaseOf(i)});
      }
      v.values = fb.exponents;
      v.worst = fb.worst;
      return v;
    }

   private:
    const PidOptimizationStudy& study_;
    RunContext& context_;
    const PidStudyModel& model_;
    const parametric::EvaluatorRegistry registry_ = parametric::BuiltinEvaluators();
    const parametric::RobustSolveOptions options_{};  // the grid problem's verification is unused
    const parametric::DesignGridProblem grid_;
    std::map<std::string, FullBox>* boxes_;
  };

 public:
  explicit PidOptimizationStudy(Inputs in) : in_(std::move(in)) {}

  StudyStatus Run(RunContext& context) const override {
    DESIGN_THROW_UNLESS(context.options().shard_count == 1,
                        "pid_optimization runs as one process (its rounds depend on each other); "
                        "use --threads instead of --shard");
    const auto t0 = std::chrono::steady_clock::now();
    const PidStudyModel model(in_.driveline, in_.box, in_.controller, in_.criteria, in_.floquet,
                              context.options().parallelism);
    PidOptimizationStudyResults report;
    const robust::NcvAmbDriveline& d = model.driveline();
    report.modes = d.num_modes();
    report.closed_loop_states = 2 * d.num_modes() + 6;
    report.levitation_limit_kp_A_m = model.levitation_limit_kp_A_m();
    report.method.algorithm = in_.algorithm;
    report.method.exponent_scale_per_s = in_.criteria.exponent_scale_per_s;
    report.method.tie_break_weight = in_.criteria.tie_break_weight;
    report.method.starts = in_.starts;
    report.method.max_evaluations_per_start = in_.max_evaluations;
    report.method.agreement_tolerance_per_s = in_.agreement_tolerance_per_s;

    const control::AxisControllerOptions thesis = in_.controller;
    std::vector<double> x = {thesis.pid.kp_A_m, thesis.pid.kd_A_s_m};
    if (in_.space.ki_free) x.push_back(thesis.pid.ki_A_m_s);
    for (const pid_optimization::AmbPositionRange& r : in_.space.amb_positions) {
      x.push_back(in_.driveline.ambs[r.amb].at.x_m);
    }

    if (!in_.criteria.tracked_base_speeds_rad_s.empty()) {
      report.method.track_fraction = in_.criteria.track_fraction;
    }
    // The robust driver: round 0 is the Table 4.5 design over the full box.
    std::map<std::string, FullBox> boxes;  // every verification, by tag
    const parametric::DesignProblem design =
        pid_optimization::MakeDesignProblem(model, in_.space, x, in_.refine_speeds);
    const PidRobustProblem problem(*this, context, model, design, &boxes);
    parametric::RobustDesignOptions ro;
    ro.active_set.initial_points = in_.initial_points;
    ro.active_set.points_added = in_.points_added;
    ro.active_set.agreement_tolerance = in_.agreement_tolerance_per_s;
    ro.active_set.max_rounds = in_.max_rounds;
    ro.active_set.start_tag = "full_box_thesis";
    ro.active_set.round_tag = "full_box_round";
    ro.optimize = [&](int round) {
      optimize::OptimizeOptions o;
      o.driver.nlopt.algorithm = in_.algorithm;
      o.driver.nlopt.initial_step = in_.initial_step;
      o.driver.max_evaluations = in_.max_evaluations;
      o.driver.x_tolerance = in_.x_tolerance;
      o.driver.f_tolerance = 1e-6;
      o.driver.nan_policy = optimize::NanPolicy::kPenalty;
      o.multistart.num_starts = in_.starts;
      o.multistart.seed = in_.seed;
      o.parallelism = context.options().parallelism;
      o.processes = context.options().processes;  // starts shared out under MPI
      o.history.path = context.output().File(HistoryFile(round));
      o.history.resume = context.options().resume;
      DESIGN_THROW_UNLESS(
          context.options().resume || !std::filesystem::exists(o.history.path),
          o.history.path + " exists: run with --resume to continue it, or choose another --out");
      o.cancel = context.cancel();
      // Progress of the round: evaluations against the budget (an upper bound: a start may
      // converge before it).
      context.progress().Start("round " + std::to_string(round) + " evaluations (at most)",
                               static_cast<std::size_t>(in_.starts) * in_.max_evaluations, 0);
      o.on_evaluation = [&context](std::size_t n) { context.progress().Update(n); };
      return o;
    };
    ro.optimised = [&](int, const optimize::OptimizeResult&) { context.progress().Finish(); };
    ro.note = [&](const std::string& m) { context.progress().Note(m); };
    ro.cancelled = [&] { return context.cancelled(); };
    const parametric::RobustDesignResult robust = parametric::SolveRobustDesign(problem, x, ro);
    using RobustStatus = parametric::RobustDesignResult::Status;
    if (robust.status == RobustStatus::kIncomplete) {
      return IncompleteStatus(context, {robust.incomplete_tag, {}, {}},
                              boxes[robust.incomplete_tag].sweep);
    }
    if (robust.status == RobustStatus::kCancelled) {
      return {StudyStatus::Code::kPartial,
              "interrupted in round " + std::to_string(robust.interrupted_round) +
                  "; evaluations so far are in " +
                  context.output().File(HistoryFile(robust.interrupted_round)) +
                  "; run again with --resume to finish"};
    }
    if (robust.status == RobustStatus::kFailed) {
      throw std::runtime_error("pid_optimization " + robust.message);
    }
    const FullBox& thesis_box = boxes.at(ro.active_set.start_tag);
    for (const parametric::RobustRound& rr : robust.rounds) {
      const FullBox& fb = boxes.at(ro.active_set.round_tag + std::to_string(rr.round));
      report.rounds.push_back({rr, in_.space.ki_free, fb.worst, fb.index, HistoryFile(rr.round),
                               Positions(model, rr.x)});
    }
    // The best verified round's optimum (the last round's unless a later one verified worse).
    const parametric::RobustRound& chosen = *robust.best();
    const optimize::OptimizeResult& best = chosen.result;
    const FullBox& best_box = boxes.at(ro.active_set.round_tag + std::to_string(chosen.round));
    report.optimised_round = chosen.round;
    x = robust.x;
    const bool agreed = robust.status == RobustStatus::kAgreed;
    const int verifications = robust.verifications;
    const std::size_t evaluations = robust.evaluations, replayed = robust.replayed;
    const std::vector<CriticalPoint>& final_set = robust.final_set;
    report.full_box_verifications = verifications;
    report.verification_agreed = agreed;
    report.evaluations = evaluations;
    report.replayed = replayed;
    for (const CriticalPoint& p : final_set) {
      report.critical_set.push_back({model.Point(p), p.speed_rad_s, p.case_index});
    }

    // Both designs on the final critical set and over their full boxes.
    robust::StabilityWorkspace ws;
    const control::AxisControllerOptions opt = Controller(model, x);
    const std::unique_ptr<PlacedDriveline> placed_opt = Place(model, x);
    const PlacedDriveline& at_opt = placed_opt ? *placed_opt : model.baseline();
    const DesignMetrics mt = model.Evaluate(thesis, final_set, &ws);
    const DesignMetrics mo = model.Evaluate(at_opt, opt, final_set, &ws);
    report.thesis_design = Report(model, model.baseline(), thesis, mt, thesis_box);
    report.optimised_design = Report(model, at_opt, opt, mo, best_box);
    if (in_.criteria.imbalance) {
      WriteImbalanceTable(context, model, thesis, mt, "imbalance_thesis.csv");
      WriteImbalanceTable(context, model, opt, mo, "imbalance_optimised.csv");
    }
    if (!in_.space.amb_positions.empty()) {
      // The optimised gains with the AMBs where the baseline has them (Table 4.2 for the
      // built-in driveline): what the placement adds beyond the gains.
      const std::string tag = "full_box_baseline_positions";
      FullBox fb;
      if (!VerifyFullBox(context, model, model.baseline(), opt, tag, &fb)) {
        return IncompleteStatus(context, {tag, {}, {}}, fb.sweep);
      }
      const DesignMetrics mb = model.Evaluate(opt, final_set, &ws);
      report.optimised_gains_at_baseline_positions = Report(model, model.baseline(), opt, mb, fb);
    }
    report.optimised_design.optimum = {best.constraints, best.status};

    // The floors as Report computed them.
    WarnAbout(context, "the Table 4.5 start design", mt, thesis_box, report.thesis_design);
    WarnAbout(context, "the optimised design", mo, best_box, report.optimised_design);
    if (!agreed) {
      context.Warn("verification_not_agreed",
                   "the critical set and the full box did not agree within " +
                       Format(in_.agreement_tolerance_per_s) + " 1/s after " +
                       std::to_string(robust.rounds.size()) +
                       " rounds: the reported design is the best verified one, its margin the "
                       "full box's (raise [active_set] max_rounds or points_added)");
    }
    // Plots of what the study computed above (files added; nothing above changes).
    WriteConvergence(context, problem, robust);
    AddFullBoxMaps(context, ro.active_set.start_tag, thesis_box,
                   ro.active_set.round_tag + std::to_string(chosen.round), chosen.round, best_box);
    if (in_.criteria.imbalance) AddImbalancePlots(context, model, mt.sweep, mo.sweep);
    WriteCampbell(context, at_opt, opt);
    const StudyStatus map =
        RunMap(context, model, final_set, thesis_box, thesis, opt, &report.gain_map);
    if (map.code != StudyStatus::Code::kComplete) return map;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report.wall_seconds = seconds;
    context.results() = ToJson(report);
    std::ostringstream msg;
    msg << "optimised kp = " << x[0] << " A/m, kd = " << x[1]
        << " A s/m: full-box S = " << best_box.index << ", worst exponent " << best_box.worst
        << " 1/s (thesis design: S = " << thesis_box.index << ", " << thesis_box.worst << " 1/s); "
        << verifications << " full-box verifications, " << (agreed ? "agreed" : "NOT agreed");
    if (chosen.round != robust.rounds.back().round) {
      msg << "; the optimum is round " << chosen.round << "'s, the best verified";
    }
    return {StudyStatus::Code::kComplete, msg.str()};
  }

 private:
  /// The optimiser's journal of round `round`.
  static std::string HistoryFile(int round) {
    return "history_round" + std::to_string(round) + ".jsonl";
  }

  /// The placement of design vector `x`: null when the study frees no AMB position (the
  /// baseline's), else built (PidStudyModel::Place).
  std::unique_ptr<PlacedDriveline> Place(const PidStudyModel& model,
                                         const std::vector<double>& x) const {
    if (in_.space.amb_positions.empty()) return nullptr;
    return model.Place(in_.space.Positions(model.baseline().amb_positions_m(), x));
  }

  control::AxisControllerOptions Controller(const PidStudyModel& model,
                                            const std::vector<double>& x) const {
    return model.Controller(x[0], x[1], in_.space.ki_free ? x[2] : -1.0);
  }

  /// Warnings for what a reported design's numbers would otherwise pass unflagged.
  /// The decay rate of the nominal torsion modes, which the AMB gains do not move
  /// (robust::TorsionDecayFloor) [1/s].
  static double TorsionFloor(const PlacedDriveline& placed,
                             const control::AxisControllerOptions& c) {
    const robust::NcvAmbDriveline& d = *placed.driveline;
    return robust::TorsionDecayFloor(
        robust::NominalModalSummary(d, control::UniformFeedback(d.ambs(), c)));
  }

  /// The least-damped bending mode of the nominal loop and the range the gains move its
  /// damping over (robust::FindBendingDampingFloor: all gains halved and doubled).
  static robust::BendingDampingFloor BendingFloor(const PlacedDriveline& placed,
                                                  const control::AxisControllerOptions& c) {
    const robust::NcvAmbDriveline& d = *placed.driveline;
    auto summary = [&](double scale) {
      control::AxisControllerOptions cs = c;
      cs.pid.kp_A_m *= scale;
      cs.pid.kd_A_s_m *= scale;
      cs.pid.ki_A_m_s *= scale;
      return robust::NominalModalSummary(d, control::UniformFeedback(d.ambs(), cs));
    };
    return robust::FindBendingDampingFloor(summary(1.0), summary);
  }

  /// The sensitivity peak of the nominal loop found by refinement
  /// (control::FindSensitivityPeak over the criterion's grid at each sensitivity speed), beside
  /// the criterion itself, which is the grid's maximum (what the optimiser ranks designs by).
  std::optional<PidOptimizationStudyResults::RefinedPeak> FindRefinedPeak(
      const PlacedDriveline& placed, const control::AxisControllerOptions& c) const {
    const pid_optimization::Criteria& cr = in_.criteria;
    const robust::NcvAmbDriveline& d = *placed.driveline;
    const std::vector<double> grid = control::LogSpace(
        2 * kPi * cr.sensitivity_low_hz, 2 * kPi * cr.sensitivity_high_hz, cr.sensitivity_points);
    std::optional<PidOptimizationStudyResults::RefinedPeak> best;
    double worst = -1;
    for (double speed : cr.sensitivity_speeds_rad_s) {
      const control::RefinedSensitivityPeak p = control::FindSensitivityPeak(
          control::AssembleClosedLoop(d.NominalPlant(speed), control::UniformFeedback(d.ambs(), c)),
          grid);
      if (p.magnitude > worst) {
        worst = p.magnitude;
        best = PidOptimizationStudyResults::RefinedPeak{p, speed};
      }
    }
    return best;
  }

  /// The warnings about one reported design; `design` is its Report (the floors and the
  /// refined sensitivity peak as computed there).
  void WarnAbout(RunContext& context, const std::string& who, const DesignMetrics& m,
                 const FullBox& fb, const PidOptimizationStudyResults::Design& design) const {
    const double torsion_floor = design.torsion_floor_per_s;
    const robust::BendingDampingFloor& bending_floor = design.bending_damping_floor;
    const std::optional<PidOptimizationStudyResults::RefinedPeak>& peak =
        design.peak_sensitivity_refined;
    if (peak && peak->peak.at_grid_end) {
      context.Warn("peak_at_grid_end",
                   who + ": the largest sensitivity " + Format(peak->peak.magnitude) +
                       " lies at the end of the frequency grid (" +
                       Format(peak->peak.omega_rad_s / (2 * kPi)) +
                       " Hz): the true peak is outside it, and peak_sensitivity (" +
                       Format(m.peak_sensitivity) + ") is only a lower bound of it (the grid is " +
                       Format(in_.criteria.sensitivity_low_hz) + " to " +
                       Format(in_.criteria.sensitivity_high_hz) + " Hz)");
    }
    // A worst exponent at (within 5 % of) the torsion floor measures that mode's damping, not the
    // gains (at speed and misalignment the mode moves a little: 2 % for Configuration I).
    if (fb.unstable == 0 && std::isfinite(torsion_floor) &&
        std::abs(fb.worst - torsion_floor) <= 0.05 * std::abs(torsion_floor)) {
      context.Warn("objective_at_floor",
                   who + ": the worst exponent " + Format(fb.worst) +
                       " 1/s is within 5 % of the decay rate of the nominal torsion mode (" +
                       Format(torsion_floor) +
                       " 1/s), which the AMB gains do not move; the margin says nothing more "
                       "about the gains than that every other mode decays faster");
    }
    const pid_optimization::Criteria& cr = in_.criteria;
    // A bending-damping constraint that the gains cannot move: it is met or missed whatever the
    // design (the least-damped bending mode barely moves the AMB planes).
    if (cr.min_bending_damping_ratio > 0 && bending_floor.found && bending_floor.AtFloor()) {
      context.Warn("constraint_at_floor",
                   who + ": min_bending_damping_ratio " + Format(m.min_bending_damping_ratio) +
                       " is the damping of the " + Format(bending_floor.frequency_hz) +
                       " Hz bending mode, which the AMB gains do not move (" +
                       Format(bending_floor.scaled_min_ratio) + " to " +
                       Format(bending_floor.scaled_max_ratio) +
                       " with every gain halved or doubled): the constraint (>= " +
                       Format(cr.min_bending_damping_ratio) +
                       ") judges the structure's material damping, not the design");
    }
    if (cr.imbalance && m.sweep.stable) {
      if (m.max_force_ratio > 1.0) {
        context.Warn("force_capacity",
                     who + " needs " + Format(m.max_force_ratio) +
                         " of the AMB peak force capacity at the reference imbalance");
      }
      if (m.max_current_ratio > 1.0) {
        context.Warn("current_limit", who + " needs " + Format(m.max_current_ratio) +
                                          " of the AMB control-current limit at the reference "
                                          "imbalance");
      }
    }
    if (cr.placement && m.placement.worst.crossing) {
      context.Warn("mode_on_order_line",
                   who + ": a mode at " + Format(m.placement.worst.mode_frequency_hz) +
                       " Hz (damping ratio " + Format(m.placement.worst.damping_ratio) +
                       ") crosses the " + std::to_string(m.placement.worst.order) +
                       "x line inside the operating band");
    }
    if (fb.unstable > 0) {
      context.Warn("not_robust", who + " is unstable at " + std::to_string(fb.unstable) +
                                     " of the " + std::to_string(fb.box.size()) +
                                     " points of its full box (S = " + Format(fb.index) + ")");
    }
  }

  /// The free AMB positions of design vector `x`, by AMB name [m] (empty: none free).
  std::vector<std::pair<std::string, double>> Positions(const PidStudyModel& model,
                                                        const std::vector<double>& x) const {
    std::vector<std::pair<std::string, double>> at;
    const std::vector<robust::AmbSite>& sites = model.driveline().spec().ambs;
    for (std::size_t k = 0; k < in_.space.amb_positions.size(); ++k) {
      at.emplace_back(sites[in_.space.amb_positions[k].amb].name, x[in_.space.num_gains() + k]);
    }
    return at;
  }

  /// One reported design: its gains, floors and refined sensitivity peak, its full box and
  /// what the optional criteria measured.
  PidOptimizationStudyResults::Design Report(const PidStudyModel& model,
                                             const PlacedDriveline& placed,
                                             const control::AxisControllerOptions& c,
                                             const DesignMetrics& m, const FullBox& fb) const {
    PidOptimizationStudyResults::Design d;
    d.kp_A_m = c.pid.kp_A_m;
    d.kd_A_s_m = c.pid.kd_A_s_m;
    d.ki_A_m_s = c.pid.ki_A_m_s;
    d.torsion_floor_per_s = TorsionFloor(placed, c);
    d.bending_damping_floor = BendingFloor(placed, c);
    d.full_box = {fb.box.size(), fb.unstable, fb.index, fb.worst, fb.box.Point(fb.worst_point)};
    d.critical_set_worst_exponent_per_s = m.worst_exponent_per_s;
    d.objective_F = model.Objective(m);
    d.peak_sensitivity = m.peak_sensitivity;
    d.peak_sensitivity_refined = FindRefinedPeak(placed, c);
    d.min_bending_damping_ratio = m.min_bending_damping_ratio;
    d.kp_over_levitation_limit = m.kp_over_levitation;
    if (!in_.space.amb_positions.empty()) {
      PidOptimizationStudyResults::Placement& at = d.placement.emplace();
      for (const robust::AmbSite& site : placed.driveline->spec().ambs) {
        at.amb_positions_m.emplace_back(site.name, site.at.x_m);
      }
      at.levitation_limit_kp_A_m = placed.levitation_kp_A_m;
    }
    const pid_optimization::Criteria& cr = model.criteria();
    if (cr.imbalance) {
      PidOptimizationStudyResults::Imbalance& im = d.imbalance.emplace();
      const std::vector<robust::AmbSite>& sites = model.imbalance_driveline().spec().ambs;
      for (std::size_t k = 0; k < m.sweep.ambs.size(); ++k) {
        im.ambs.push_back({sites[k].name, m.sweep.ambs[k]});
      }
      im.nominal_loop_stable = m.sweep.stable;
      im.max_current_ratio = m.sweep.max_current_ratio;
      im.max_force_ratio = m.sweep.max_force_ratio;
      im.speeds = m.sweep.speeds_rad_s.size();
    }
    if (cr.placement) d.frequency_placement = {m.min_frequency_separation, m.placement};
    return d;
  }

  /// convergence.csv and convergence.png: every evaluation of every round from the round's
  /// journal (history_round<r>.jsonl, completion order), numbered through the run: F (the
  /// scalar the driver minimised over that round's critical set), the normalised violation and
  /// the best feasible F so far within the round; those two again per round as own columns (NaN
  /// outside the round), so that the plot draws one series per round.
  void WriteConvergence(RunContext& context, const PidRobustProblem& robust_problem,
                        const parametric::RobustDesignResult& robust) const {
    // F and the violation depend on the objectives' scales and the constraints' bounds only,
    // not on the critical set the problem is built on.
    const optimize::Problem problem = robust_problem.Problem(robust.final_set, robust.x);
    const double tolerance = optimize::DriverOptions{}.constraint_tolerance;  // the study's
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CsvTable t;
    t.comment =
        "Every evaluation of every active-set round from history_round<r>.jsonl (completion "
        "order): F = worst exponent / " +
        Format(in_.criteria.exponent_scale_per_s) + " 1/s + " +
        Format(in_.criteria.tie_break_weight) +
        " x peak sensitivity on the round's critical set, the normalised constraint "
        "violation, the best feasible F so far in the round (violation <= " +
        Format(tolerance) + "); round<r>_* repeat F and the best for round r only (NaN elsewhere)";
    t.columns = {"evaluation",  "round",         "worst_exponent_per_s", "peak_sensitivity",
                 "objective_F", "max_violation", "best_feasible_F"};
    const std::size_t first_round_column = t.columns.size();
    for (const parametric::RobustRound& rr : robust.rounds) {
      t.columns.push_back("round" + std::to_string(rr.round) + "_objective_F");
      t.columns.push_back("round" + std::to_string(rr.round) + "_best_feasible_F");
    }
    auto number = [nan](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : nan; };
    std::size_t n = 0;
    for (std::size_t k = 0; k < robust.rounds.size(); ++k) {
      const int round = robust.rounds[k].round;
      std::ifstream is(context.output().File(HistoryFile(round)));
      double best = nan;
      std::string line;
      while (std::getline(is, line)) {
        const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.contains("x")) continue;  // the header, a torn last line
        optimize::Evaluation e;
        for (const nlohmann::json& v : j["objectives"]) e.objectives.push_back(number(v));
        for (const nlohmann::json& v : j["constraints"]) e.constraints.push_back(number(v));
        if (e.objectives.size() != problem.objectives.size() ||
            e.constraints.size() != problem.constraints.size()) {
          continue;
        }
        const double f = problem.ScalarObjective(e), violation = problem.MaxViolation(e);
        if (std::isfinite(f) && violation <= tolerance && (std::isnan(best) || f < best)) best = f;
        std::vector<double> row = {static_cast<double>(++n),
                                   static_cast<double>(round),
                                   e.objectives[0],
                                   e.objectives[1],
                                   f,
                                   violation,
                                   best};
        row.resize(t.columns.size(), nan);
        row[first_round_column + 2 * k] = f;
        row[first_round_column + 2 * k + 1] = best;
        t.rows.push_back(row);
      }
    }
    context.output().WriteTable("convergence.csv", t);
    // Linear around the rounds' final best values (within twice the largest |best F| a round
    // ends with), logarithmic beyond: an unstable design's F (an exponent of order 1/s over
    // σ = 0.01 1/s, the start design's too when it is not stable on the set) would flatten the
    // rest.
    double largest_best = 0.0;
    for (std::size_t k = 0; k < robust.rounds.size(); ++k) {
      double last = nan;
      for (const std::vector<double>& row : t.rows) {
        const double b = row[first_round_column + 2 * k + 1];
        if (!std::isnan(b)) last = b;
      }
      if (std::isfinite(last)) largest_best = std::max(largest_best, std::abs(last));
    }
    PlotSpec p;
    p.file = "convergence.png";
    p.title = "Convergence per active-set round: F of every evaluation, best feasible so far";
    p.csv = "convergence.csv";
    p.x = "evaluation";
    p.xlabel = "evaluation (all rounds, in completion order)";
    p.ylabel = "F = worst exponent / σ + w × peak sensitivity";
    p.symlog_y = largest_best > 0 ? 2 * largest_best : 1.0;
    for (std::size_t k = 0; k < robust.rounds.size(); ++k) {
      const std::string r = std::to_string(robust.rounds[k].round);
      const std::string colour = "C" + std::to_string(k % 10);
      p.y.push_back("round" + r + "_objective_F");
      p.y.push_back("round" + r + "_best_feasible_F");
      p.labels.push_back("round " + r + ": evaluated");
      p.labels.push_back("round " + r + ": best feasible so far");
      p.styles.push_back(colour + ".");
      p.styles.push_back(colour + "-");
    }
    context.output().AddPlot(p);
  }

  /// The two full-box verifications the study reports (the start design's and the optimum's)
  /// as speed × misalignment maps of max Re λ, one panel per load torque, on one diverging
  /// colour scale centred on 0 (the sign is the verdict) shared by both, each worst point
  /// starred. From the verifications' own tables (<tag>.csv).
  void AddFullBoxMaps(RunContext& context, const std::string& thesis_tag, const FullBox& thesis,
                      const std::string& optimum_tag, int optimum_round,
                      const FullBox& optimum) const {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const FullBox* fb : {&thesis, &optimum}) {
      for (double v : fb->exponents) {
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    // One side empty (every point stable, or every one unstable): the other side mirrored, so
    // that the bar still reads from stable to unstable around 0.
    if (hi <= 0.0) hi = -lo;
    if (lo >= 0.0) lo = -hi;
    auto add = [&](const std::string& tag, const std::string& who, const FullBox& fb,
                   const std::string& file) {
      PlotSpec p;
      p.kind = "heatmap";
      p.file = file;
      p.title = "Full box, " + who + ": max Re λ per operating point (S = " + Format(fb.index) +
                ", worst " + Format(fb.worst) + " 1/s)";
      p.csv = tag + ".csv";
      p.x = "speed_rad_s";
      p.x_scale = kRadSToRpm;
      p.y = {"misalignment_rad", "max_real_exponent_per_s"};
      p.y_scales = {kRadToDeg, 1.0};
      p.xlabel = "shaft speed [RPM]";
      p.ylabel = "misalignment [°]";
      p.clabel = "max Re λ [1/s] (> 0: unstable)";
      p.center = 0.0;
      if (std::isfinite(lo)) {
        p.vmin = lo;
        p.vmax = hi;
      }
      p.mark_samples = true;
      p.facet = "load_torque_N_m";
      p.facet_label = "load torque {:g} N·m";
      // The worst point by its grid values (the table's own numbers, so the panel matches).
      const robust::OperatingBox& box = fb.box;
      const std::size_t c = box.CaseOf(fb.worst_point), nt = box.torques_N_m.size();
      p.markers = nlohmann::json::array(
          {{{"x", box.speeds_rad_s[fb.worst_point % box.speeds_rad_s.size()] * kRadSToRpm},
            {"y", box.misalignments_rad[c / nt] * kRadToDeg},
            {"facet", box.torques_N_m[c % nt]},
            {"marker", "*"},
            {"size", 13},
            {"color", "gold"},
            {"edge", "black"},
            {"label", "worst point"}}});
      context.output().AddPlot(p);
    };
    add(thesis_tag, "Table 4.5 design", thesis, "full_box_map_thesis.png");
    add(optimum_tag, "optimised design (round " + std::to_string(optimum_round) + ")", optimum,
        "full_box_map_optimised.png");
  }

  /// The synchronous AMB current and force of both designs vs speed at the reference imbalance
  /// (imbalance_{optimised,thesis}.csv, each on its own speeds), with the control-current
  /// limit and the force capacity as horizontal lines. One curve per AMB and design; both axes
  /// of an AMB only where they differ (an isotropic rotor's orbits are circles: b2 = b3).
  void AddImbalancePlots(RunContext& context, const PidStudyModel& model,
                         const control::SynchronousSweepResult& thesis,
                         const control::SynchronousSweepResult& optimum) const {
    const std::vector<robust::AmbSite>& sites = model.imbalance_driveline().spec().ambs;
    for (const bool current : {true, false}) {
      // Axes 2k, 2k + 1 are AMB k's b2, b3 (AmbFeedback::axes).
      bool circular = true;
      for (const control::SynchronousSweepResult* r : {&thesis, &optimum}) {
        const Eigen::MatrixXd& a = current ? r->current_amplitude_A : r->force_amplitude_N;
        for (Eigen::Index k = 0; k + 1 < a.cols(); k += 2) {
          const Eigen::ArrayXd b2 = a.col(k).array(), b3 = a.col(k + 1).array();
          if (((b2 - b3).abs() > 1e-6 * b2.abs().max(b3.abs())).any()) circular = false;
        }
      }
      PlotSpec p;
      p.file = current ? "imbalance_current.png" : "imbalance_force.png";
      p.title = std::string(current ? "AMB control current" : "AMB force") +
                " at the reference imbalance (nominal loop), both designs";
      p.csv = "imbalance_optimised.csv";
      p.x = "speed_rpm";
      p.xlabel = "shaft speed [RPM]";
      p.ylabel = std::string(current ? "synchronous control current" : "synchronous force") +
                 (circular ? ", b2 axis (= b3)" : "") + (current ? " [A]" : " [N]");
      const std::string q = current ? "_current_A" : "_force_N";
      for (const bool opt : {true, false}) {
        for (std::size_t k = 0; k < sites.size(); ++k) {
          for (const std::string axis : {"b2", "b3"}) {
            if (circular && axis == "b3") continue;
            p.y.push_back(sites[k].name + "_" + axis + q);
            p.y_csv.push_back(opt ? "" : "imbalance_thesis.csv");
            p.labels.push_back(sites[k].name + (circular ? "" : " " + axis) +
                               (opt ? ", optimised" : ", Table 4.5"));
            const bool b3 = axis == "b3";
            p.styles.push_back("C" + std::to_string(k % 10) +
                               (opt ? (b3 ? "-." : "-") : (b3 ? ":" : "--")));
          }
        }
      }
      // One line per distinct limit (the AMBs of a driveline usually share theirs).
      std::vector<double> limits;
      for (const control::AmbPeak& a : optimum.ambs) {
        const double v = current ? a.current_limit_A : a.force_limit_N;
        if (std::isfinite(v) && std::find(limits.begin(), limits.end(), v) == limits.end()) {
          limits.push_back(v);
        }
      }
      for (double v : limits) {
        p.hlines.push_back({{"value", v},
                            {"label", (current ? "control-current limit " : "force capacity ") +
                                          Format(v) + (current ? " A" : " N")},
                            {"color", "black"},
                            {"label_at", "left"},  // the curves peak at the right
                            {"style", "--"},
                            {"width", 1.0}});
      }
      context.output().AddPlot(p);
    }
  }

  /// campbell_optimised.csv and .png: the damped natural frequencies of the optimum's nominal
  /// closed loop (zero torque and misalignment: NcvAmbDriveline::NominalPlant under the design's
  /// feedback, the loop the frequency placement judges) at 101 speeds from 0 to the top of the
  /// box and of the operating band. Modes are the eigenvalues with Im λ > 0 (ClosedLoopModes),
  /// followed from speed to speed by the nearest eigenvalue (greedy, relative distance < 0.5);
  /// branches above the frequency cap at every speed are left out of the table. The whirl of
  /// every mode from its eigenvector mapped to the FE model (basis × modal shape) and classified
  /// over the rotating nodes as the rotordynamics Campbell is (analysis::ClassifyWhirl): forward
  /// index +1 forward, −1 backward.
  void WriteCampbell(RunContext& context, const PlacedDriveline& placed,
                     const control::AxisControllerOptions& c) const {
    const robust::NcvAmbDriveline& d = *placed.driveline;
    const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), c);
    const control::FrequencyPlacementOptions& fp = in_.criteria.placement_options;
    const double band_lo = fp.operating_speed_rad_s * (1 - fp.band_fraction);
    const double band_hi = fp.operating_speed_rad_s * (1 + fp.band_fraction);
    const bool band = in_.criteria.placement;
    const double top =
        band ? std::max(in_.box.speeds_rad_s.back(), band_hi) : in_.box.speeds_rad_s.back();
    const int max_order = *std::max_element(fp.orders.begin(), fp.orders.end());
    const double cap_hz =
        fp.max_frequency_hz > 0 ? fp.max_frequency_hz : (max_order + 1) * top / (2 * kPi);
    constexpr int kSpeeds = 101;
    constexpr double kOverdampedRatio = 0.7;  // as the rotordynamics Campbell
    std::vector<double> speeds(kSpeeds);
    std::vector<std::vector<std::complex<double>>> samples(kSpeeds);  // Im λ > 0, per speed
    std::vector<std::vector<double>> forward(kSpeeds);  // forward index of samples[s][k]
    const analysis::DampedModesOptions whirl_options;
    for (int s = 0; s < kSpeeds; ++s) {
      speeds[s] = s == kSpeeds - 1 ? top : top * s / (kSpeeds - 1);
      std::vector<control::ClosedLoopModeShape> shapes =
          control::ClosedLoopModeShapes(control::AssembleClosedLoop(d.NominalPlant(speeds[s]), fb));
      // Ascending natural frequency, as ClosedLoopModes lists them.
      std::sort(shapes.begin(), shapes.end(), [](const auto& a, const auto& b) {
        return std::abs(a.eigenvalue) < std::abs(b.eigenvalue);
      });
      for (const control::ClosedLoopModeShape& m : shapes) {
        samples[s].push_back(m.eigenvalue);
        double index = 0.0;
        analysis::ClassifyWhirl(d.fe_model(), d.basis() * m.plant_shape, whirl_options, &index);
        forward[s].push_back(index);
      }
    }
    // The forward index of branch sample l at speed s (the tracker returns the samples as given).
    auto forward_of = [&](int s, std::complex<double> l) {
      const auto at = std::find(samples[s].begin(), samples[s].end(), l);
      return at == samples[s].end() ? std::numeric_limits<double>::quiet_NaN()
                                    : forward[s][static_cast<std::size_t>(at - samples[s].begin())];
    };
    const std::vector<std::vector<std::complex<double>>> branches =
        control::TrackEigenvalueBranches(samples);
    // The branches below the cap somewhere, by their lowest frequency.
    auto hz = [](std::complex<double> l) { return l.imag() / (2 * kPi); };
    std::vector<std::pair<double, std::size_t>> kept;
    for (std::size_t b = 0; b < branches.size(); ++b) {
      double lowest = std::numeric_limits<double>::infinity();
      for (std::complex<double> l : branches[b]) {
        if (!std::isnan(l.real())) lowest = std::min(lowest, hz(l));
      }
      if (lowest <= cap_hz) kept.emplace_back(lowest, b);
    }
    std::sort(kept.begin(), kept.end());
    CsvTable t;
    t.comment =
        "Campbell diagram of the optimised design's nominal closed loop (zero torque and "
        "misalignment), kp = " +
        Format(c.pid.kp_A_m) + " A/m, kd = " + Format(c.pid.kd_A_s_m) +
        " A s/m: damped natural frequency |Im λ|/2π and damping ratio of every mode (Im λ > 0) "
        "that comes below " +
        Format(cap_hz) +
        " Hz, followed between speeds by the nearest eigenvalue; NaN where a branch does not "
        "exist (a pair that is real there); forward index +1 forward .. -1 backward whirl";
    t.columns = {"speed_rad_s"};
    for (std::size_t k = 0; k < kept.size(); ++k) {
      t.columns.push_back("mode" + std::to_string(k + 1) + "_frequency_Hz");
    }
    for (std::size_t k = 0; k < kept.size(); ++k) {
      t.columns.push_back("mode" + std::to_string(k + 1) + "_damping_ratio");
    }
    for (std::size_t k = 0; k < kept.size(); ++k) {
      t.columns.push_back("mode" + std::to_string(k + 1) + "_forward_index");
    }
    for (int k : fp.orders) t.columns.push_back(std::to_string(k) + "x_Hz");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int s = 0; s < kSpeeds; ++s) {
      std::vector<double> row = {speeds[s]};
      for (const auto& [lowest, b] : kept) {
        const std::complex<double> l = branches[b][s];
        row.push_back(std::isnan(l.real()) ? nan : hz(l));
      }
      for (const auto& [lowest, b] : kept) {
        const std::complex<double> l = branches[b][s];
        row.push_back(std::isnan(l.real()) ? nan : -l.real() / std::abs(l));
      }
      for (const auto& [lowest, b] : kept) {
        const std::complex<double> l = branches[b][s];
        row.push_back(std::isnan(l.real()) ? nan : forward_of(s, l));
      }
      for (int k : fp.orders) row.push_back(k * speeds[s] / (2 * kPi));
      t.rows.push_back(row);
    }
    context.output().WriteTable("campbell_optimised.csv", t);
    PlotSpec p;
    p.kind = "campbell";
    p.file = "campbell_optimised.png";
    p.title = "Campbell diagram of the optimum, nominal closed loop (ζ ≥ " +
              Format(kOverdampedRatio) + " left out)";
    p.csv = "campbell_optimised.csv";
    p.x = "speed_rad_s";
    p.x_scale = kRadSToRpm;
    p.xlabel = "shaft speed [RPM]";
    p.ylabel = "damped natural frequency [Hz]";
    for (std::size_t k = 0; k < kept.size(); ++k) {
      p.y.push_back("mode" + std::to_string(k + 1) + "_frequency_Hz");
      p.damping.push_back("mode" + std::to_string(k + 1) + "_damping_ratio");
      p.whirl.push_back("mode" + std::to_string(k + 1) + "_forward_index");
    }
    p.overdamped_ratio = kOverdampedRatio;
    for (int k : fp.orders) {
      p.orders.push_back(
          {{"column", std::to_string(k) + "x_Hz"}, {"label", std::to_string(k) + "×"}});
    }
    const double lo = band ? band_lo : in_.box.speeds_rad_s.front();
    const double hi = band ? band_hi : in_.box.speeds_rad_s.back();
    p.vbands.push_back({{"lo", lo * kRadSToRpm},
                        {"hi", hi * kRadSToRpm},
                        {"label", std::string(band ? "operating band " : "box speeds ") +
                                      Format(std::round(lo * kRadSToRpm)) + "–" +
                                      Format(std::round(hi * kRadSToRpm)) + " RPM"}});
    context.output().AddPlot(p);
  }

  /// The imbalance sweep of a design as a table: per speed, |i| and |F| of every AMB axis.
  void WriteImbalanceTable(RunContext& context, const PidStudyModel& model,
                           const control::AxisControllerOptions& c, const DesignMetrics& m,
                           const std::string& file) const {
    CsvTable t;
    t.columns = {"speed_rpm"};
    const std::vector<robust::AmbSite>& sites = model.imbalance_driveline().spec().ambs;
    for (const char* q : {"current_A", "force_N"}) {
      for (const robust::AmbSite& site : sites) {
        for (const char* axis : {"b2", "b3"}) {
          t.columns.push_back(site.name + "_" + axis + "_" + q);
        }
      }
    }
    const control::SynchronousSweepResult& r = m.sweep;
    for (std::size_t s = 0; s < r.speeds_rad_s.size(); ++s) {
      std::vector<double> row = {r.speeds_rad_s[s] * kRadSToRpm};
      for (Eigen::Index a = 0; a < r.current_amplitude_A.cols(); ++a) {
        row.push_back(r.current_amplitude_A(static_cast<Eigen::Index>(s), a));
      }
      for (Eigen::Index a = 0; a < r.force_amplitude_N.cols(); ++a) {
        row.push_back(r.force_amplitude_N(static_cast<Eigen::Index>(s), a));
      }
      t.rows.push_back(row);
    }
    t.comment =
        "synchronous control-current and force amplitudes of every AMB axis at the "
        "reference imbalance (nominal loop, thesis Eq. 4.5), kp = " +
        Format(c.pid.kp_A_m) + " A/m, kd = " + Format(c.pid.kd_A_s_m) +
        " A s/m; limits: " + Format(r.ambs.front().current_limit_A) + " A, " +
        Format(r.ambs.front().force_limit_N) + " N per axis";
    context.output().WriteTable(file, t);
  }

  /// The full box of a design as the study judges it: the [box] grid with its speeds refined at
  /// the design's own nominal combination speeds (RefineSpeedsAtCombinations) when [box]
  /// refine_speeds. The kinematic cases are speed-independent and taken from the model. The
  /// verification and the full-box map both use this, so a map cell at a verified design is
  /// that design's verification.
  robust::OperatingBoxKinematics DesignBox(const PlacedDriveline& placed,
                                           const control::AmbFeedback& fb) const {
    return robust::DesignBoxKinematics(
        *placed.driveline, fb, placed.kinematics,
        in_.refine_speeds ? in_.box.speeds_rad_s : std::vector<double>{});
  }

  /// The design over its full box (DesignBox); a journalled sweep, one line per operating point
  /// (resumable). S and the worst point as robust::SummarizeRobustStability (Eq. 4.29). Returns
  /// false if the sweep did not complete.
  bool VerifyFullBox(RunContext& context, const PidStudyModel& model, const PlacedDriveline& placed,
                     const control::AxisControllerOptions& c, const std::string& name,
                     FullBox* out) const {
    const robust::NcvAmbDriveline& d = *placed.driveline;
    const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), c);
    const robust::OperatingBoxKinematics kin = DesignBox(placed, fb);
    const robust::OperatingBox& box = kin.box;
    out->box = box;
    SweepSpec spec{name,
                   Grid({{"misalignment_rad", box.misalignments_rad},
                         {"load_torque_N_m", box.torques_N_m},
                         {"speed_rad_s", box.speeds_rad_s}}),
                   {"max_real_exponent_per_s", "unstable", "floquet_steps"}};
    // Grid order (last axis fastest) equals the box order (speed fastest, then torque, then
    // misalignment): the sweep index is the box index.
    spec.relative_cost = [&box](const std::vector<double>&, std::size_t index) {
      return ConfigurationOnePointCost(box.Point(index));
    };
    out->sweep = Sweep<robust::StabilityWorkspace>(
        context, spec, [] { return robust::StabilityWorkspace{}; },
        [&](const std::vector<double>&, std::size_t index, robust::StabilityWorkspace& ws) {
          const robust::DrivelinePeriodicPlant plant =
              d.Plant(box.Point(index), kin.cases[box.CaseOf(index)]);
          const robust::PointStability s =
              robust::EvaluatePointStability(plant, fb, model.floquet(), &ws);
          return std::vector<double>{s.max_real_exponent_per_s,
                                     s.verdict == floquet::Verdict::kStable ? 0.0 : 1.0,
                                     static_cast<double>(s.steps)};
        });
    if (!out->sweep.complete) return false;
    out->exponents.assign(box.size(), 0.0);
    std::vector<bool> stable(box.size(), false);
    for (std::size_t i = 0; i < box.size(); ++i) {
      const std::vector<double>& v = out->sweep.table.rows[i];
      out->exponents[i] = v[3];
      stable[i] = v[4] == 0.0;
    }
    const robust::RobustStabilityResult s =
        robust::SummarizeRobustStability(box, out->exponents, stable);
    out->index = s.index;
    out->worst = s.worst_exponent_per_s;
    out->worst_point = s.worst_point;
    out->unstable = s.unstable_count;
    out->complete = true;
    CsvTable t = out->sweep.table;
    t.comment = "Floquet stability of kp = " + Format(c.pid.kp_A_m) +
                " A/m, kd = " + Format(c.pid.kd_A_s_m) + " A s/m, kI = " + Format(c.pid.ki_A_m_s) +
                " A/(m s) over the full box (speeds refined at its combination speeds)";
    context.output().WriteTable(name + ".csv", t);
    return true;
  }

  /// Whether the nominal metrics of a design meet every constraint of the study.
  static bool MeetsNominalConstraints(const pid_optimization::Criteria& cr,
                                      const DesignMetrics& m) {
    return m.kp_over_levitation >= cr.levitation_factor &&
           m.min_bending_damping_ratio >= cr.min_bending_damping_ratio &&
           m.peak_sensitivity <= cr.max_peak_sensitivity &&
           (cr.max_current_ratio <= 0 || m.max_current_ratio <= cr.max_current_ratio) &&
           (cr.max_force_ratio <= 0 || m.max_force_ratio <= cr.max_force_ratio) &&
           (cr.min_frequency_separation <= 0 ||
            m.min_frequency_separation >= cr.min_frequency_separation);
  }

  /// The nominal columns of a map row (after the stability columns), in spec order.
  static void AppendNominalColumns(const pid_optimization::Criteria& cr, const DesignMetrics& m,
                                   double verdict, std::vector<double>* row) {
    row->push_back(m.peak_sensitivity);
    row->push_back(m.min_bending_damping_ratio);
    row->push_back(verdict);
    if (cr.imbalance) {
      row->push_back(m.max_current_ratio);
      row->push_back(m.max_force_ratio);
    }
    if (cr.placement) row->push_back(m.min_frequency_separation);
  }

  /// The (kp, kd) map over the design space ([map] count log-spaced values per axis, kI of the
  /// optimum), each design judged over the final critical set or over its full box ([map] over);
  /// one journalled sweep point per design. Both designs are marked on the plots.
  StudyStatus RunMap(RunContext& context, const PidStudyModel& model,
                     const std::vector<CriticalPoint>& set, const FullBox& thesis_box,
                     const control::AxisControllerOptions& thesis,
                     const control::AxisControllerOptions& opt,
                     std::optional<PidOptimizationStudyResults::GainMap>* gain_map) const {
    if (in_.map_count < 2) return {StudyStatus::Code::kComplete, ""};
    auto axis = [&](double lo, double hi) {
      std::vector<double> v(in_.map_count);
      for (int i = 0; i < in_.map_count; ++i) {
        v[i] = lo * std::pow(hi / lo, static_cast<double>(i) / (in_.map_count - 1));
      }
      // The ends exactly (a design on a bound is then a map cell, bit for bit).
      v.front() = lo;
      v.back() = hi;
      return v;
    };
    const pid_optimization::Criteria& cr = model.criteria();
    const bool full = in_.map_over == MapDomain::kFullBox;
    const std::string name = full ? "gain_map_full_box" : "gain_map";
    std::vector<std::string> columns;
    if (full) {
      columns = {"robust_stability_index_S",
                 "worst_exponent_per_s",
                 "worst_exponent_clipped_per_s",
                 "robust",
                 "unstable_points",
                 "box_points",
                 "points_evaluated",
                 "unconverged_points"};
    } else {
      columns = {"worst_exponent_per_s", "worst_exponent_clipped_per_s"};
    }
    for (const char* c : {"peak_sensitivity", "min_bending_damping_ratio", "verdict"}) {
      columns.push_back(c);
    }
    // The optional evaluators' columns only when they are on (the default map is unchanged).
    if (cr.imbalance) {
      columns.push_back("max_current_ratio");
      columns.push_back("max_force_ratio");
    }
    if (cr.placement) columns.push_back("min_frequency_separation");
    const std::vector<double> kp =
        in_.map_kp_A_m.empty() ? std::vector<double>{in_.space.kp_lower_A_m, in_.space.kp_upper_A_m}
                               : in_.map_kp_A_m;
    const std::vector<double> kd =
        in_.map_kd_A_s_m.empty()
            ? std::vector<double>{in_.space.kd_lower_A_s_m, in_.space.kd_upper_A_s_m}
            : in_.map_kd_A_s_m;
    const SweepSpec spec{
        name, Grid({{"kp_A_m", axis(kp[0], kp[1])}, {"kd_A_s_m", axis(kd[0], kd[1])}}), columns};
    // Verdict-only designs try the start design's worst point first (the same speed and case in
    // each design's own refined box): the same for every design, so cost and results do not
    // depend on the thread count.
    const CriticalPoint hint_point{
        thesis_box.box.speeds_rad_s[thesis_box.worst_point % thesis_box.box.speeds_rad_s.size()],
        thesis_box.box.CaseOf(thesis_box.worst_point)};
    const robust::NcvAmbDriveline& d = model.driveline();
    // A full-box design journals each of its box points (a part of its sweep point).
    const SweepResult r = SweepInParts<robust::StabilityWorkspace>(
        context, spec, [] { return robust::StabilityWorkspace{}; },
        [&](const std::vector<double>& p, std::size_t, robust::StabilityWorkspace& ws,
            PointParts& parts) {
          const control::AxisControllerOptions c = model.Controller(p[0], p[1], opt.pid.ki_A_m_s);
          if (!full) {
            const DesignMetrics m = model.Evaluate(c, set, &ws);
            const double verdict =
                !(m.worst_exponent_per_s < 0) ? 0.0 : (MeetsNominalConstraints(cr, m) ? 2.0 : 1.0);
            std::vector<double> row = {m.worst_exponent_per_s,
                                       std::clamp(m.worst_exponent_per_s, -0.1, 0.1)};
            AppendNominalColumns(cr, m, verdict, &row);
            return row;
          }
          // Full box: the library's box loop (with its early stop) on the design's own box.
          const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), c);
          const robust::OperatingBoxKinematics kin = DesignBox(model.baseline(), fb);
          robust::RobustStabilityOptions ro;
          ro.floquet = model.floquet();
          ro.decide_verdicts_first = true;  // S and margin as brute force, cheaper
          ro.stop_at_first_unstable = in_.map_verdict_only;
          ro.first_point_hint =
              robust::NearestPointInCase(kin.box, hint_point.case_index, hint_point.speed_rad_s);
          const robust::RobustStabilityResult rr =
              JournalledRobustStability(d, kin, fb, ro, &ws, &parts);
          const DesignMetrics m = model.Evaluate(c, {}, &ws);  // the nominal metrics only
          const double verdict =
              !rr.robustly_stable ? 0.0 : (MeetsNominalConstraints(cr, m) ? 2.0 : 1.0);
          const double nan = std::numeric_limits<double>::quiet_NaN();
          const double worst = rr.complete ? rr.worst_exponent_per_s : nan;
          std::vector<double> row = {rr.complete ? rr.index : nan,
                                     worst,
                                     std::clamp(worst, -0.1, 0.1),
                                     rr.robustly_stable ? 1.0 : 0.0,
                                     rr.complete ? static_cast<double>(rr.unstable_count) : nan,
                                     static_cast<double>(kin.box.size()),
                                     static_cast<double>(rr.evaluated),
                                     static_cast<double>(rr.unconverged)};
          AppendNominalColumns(cr, m, verdict, &row);
          return row;
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    CsvTable t = r.table;
    // Both gains also as log10 columns (the grid is log-spaced); kept for readers of the table,
    // the plots use the gains themselves on log axes.
    t.columns.push_back("log10_kp_A_m");
    t.columns.push_back("log10_kd_A_s_m");
    for (std::vector<double>& row : t.rows) {
      const double lkp = std::log10(row[0]), lkd = std::log10(row[1]);
      row.push_back(lkp);
      row.push_back(lkd);
    }
    const std::string ki = Format(opt.pid.ki_A_m_s);
    const std::string where = full ? "over the FULL BOX" : "over the final critical set";
    if (full) {
      t.comment = "(kp, kd) map at kI = " + ki +
                  " A/(m s), every design over its full box (speeds refined at its own "
                  "combination speeds when [box] refine_speeds, as the study verifies a design): "
                  "S of Eq. 4.29, worst exponent; verdict 0 = not robustly stable, 1 = robust but "
                  "a nominal constraint violated, 2 = robust and feasible" +
                  std::string(in_.map_verdict_only
                                  ? "; verdict only: S and the exponent NaN where not robust"
                                  : "");
    } else {
      t.comment =
          "(kp, kd) map at kI = " + ki +
          " A/(m s) over the FINAL CRITICAL SET (not the full box): verdict 0 = unstable on the "
          "set, 1 = stable but a constraint violated, 2 = stable and feasible; the exponent is "
          "clipped to [-0.1, 0.1] 1/s for the colour scale";
    }
    const std::string csv = name + ".csv";
    context.output().WriteTable(csv, t);
    const auto verdict_col = static_cast<std::size_t>(
        std::find(t.columns.begin(), t.columns.end(), "verdict") - t.columns.begin());
    std::size_t robust_designs = 0, feasible_designs = 0;
    for (const std::vector<double>& row : t.rows) {
      if (row[verdict_col] >= 1.0) ++robust_designs;
      if (row[verdict_col] == 2.0) ++feasible_designs;
    }
    *gain_map = PidOptimizationStudyResults::GainMap{
        full, full && in_.map_verdict_only, t.rows.size(), robust_designs, feasible_designs, csv};
    // At their true positions on log axes (the cell under a marker is the design's own
    // verdict only as far as the map's resolution goes); black edges keep them visible on
    // every category colour.
    const nlohmann::json markers = nlohmann::json::array({{{"x", thesis.pid.kd_A_s_m},
                                                           {"y", thesis.pid.kp_A_m},
                                                           {"marker", "s"},
                                                           {"color", "white"},
                                                           {"edge", "black"},
                                                           {"label", "Table 4.5 design"}},
                                                          {{"x", opt.pid.kd_A_s_m},
                                                           {"y", opt.pid.kp_A_m},
                                                           {"marker", "*"},
                                                           {"color", "gold"},
                                                           {"edge", "black"},
                                                           {"size", 15},
                                                           {"label", "optimised"}}});
    // The levitation limit itself and the constraint kp >= factor x limit.
    const double levitation = model.levitation_limit_kp_A_m();
    const double factor = in_.criteria.levitation_factor;
    nlohmann::json hlines = nlohmann::json::array(
        {{{"value", levitation}, {"label", "levitation limit"}, {"color", "dimgray"}}});
    if (factor != 1.0) {
      hlines.push_back({{"value", factor * levitation},
                        {"label", "constraint kp ≥ " + Format(factor) + " × levitation limit"},
                        {"color", "black"},
                        {"label_at", "left"},
                        {"style", "--"},
                        {"width", 1.2}});
    }
    std::vector<std::string> plotted = {"verdict", "worst_exponent_clipped_per_s"};
    if (full) plotted.push_back("robust_stability_index_S");
    for (const std::string& col : plotted) {
      // Verdict only: the exponent is NaN off the robust region, which says nothing.
      if (full && in_.map_verdict_only && col == "worst_exponent_clipped_per_s") continue;
      const bool verdict = col == "verdict", index = col == "robust_stability_index_S";
      PlotSpec p;
      p.kind = "heatmap";
      p.file = name + "_" + (verdict ? "verdict" : index ? "S" : "margin") + ".png";
      p.title = std::string(verdict ? "Verdict"
                            : index ? "Robust stability index S (Eq. 4.29)"
                                    : "Worst Floquet exponent") +
                " " + where + ", kI = " + ki + " A/(m s)";
      p.csv = csv;
      p.x = "kd_A_s_m";
      p.y = {"kp_A_m", col};
      p.logx = p.logy = true;
      p.xlabel = "kd [A s/m]";
      p.ylabel = "kp [A/m]";
      p.clabel = index ? "S" : "max Re λ [1/s] (clipped)";
      if (verdict) {
        p.categories = nlohmann::json::array(
            {{{"value", 0}, {"label", full ? "not robust" : "unstable"}, {"color", "#d62728"}},
             {{"value", 1}, {"label", "infeasible (a constraint violated)"}, {"color", "#ff7f0e"}},
             {{"value", 2}, {"label", "feasible"}, {"color", "#2ca02c"}}});
      } else if (!index) {
        p.center = 0.0;  // the sign is the verdict: stable below zero
      } else {
        p.vmin = 0.0;
        p.vmax = 1.0;
        if (in_.map_verdict_only) p.nan_label = "not robust (stopped at first unstable point)";
      }
      p.markers = markers;
      p.hlines = hlines;
      context.output().AddPlot(p);
    }
    return {StudyStatus::Code::kComplete, ""};
  }

  /// Index in `box` of the point with the case of `p` and the speed nearest to p's (lowest
  /// index on a tie).
  Inputs in_;
};

// [imbalance] and [frequency_placement]: the nominal checks of the design (reported when the
// table is there or its constraint is set; a constraint without its table uses the defaults).
void ReadNominalChecks(const Table& root, const robust::OperatingBox& box,
                       pid_optimization::Criteria* c) {
  const double top_speed = box.speeds_rad_s.back();
  const auto im = root.OptionalSubtable("imbalance");
  c->imbalance = im.has_value() || c->max_current_ratio > 0 || c->max_force_ratio > 0;
  if (im) {
    ReadReferenceImbalance(*im, top_speed, &c->reference_imbalance, &c->imbalance_sweep,
                           &c->imbalance_static_correction);
  }
  const auto fp = root.OptionalSubtable("frequency_placement");
  c->placement = fp.has_value() || c->min_frequency_separation > 0;
  if (fp) ReadFrequencyPlacement(*fp, &c->placement_options);
}

class PidOptimizationKind final : public StudyKind {
 public:
  std::string name() const override { return "pid_optimization"; }
  std::string summary() const override {
    return "Configuration I: PID gains optimised for the robust Floquet margin over the "
           "operating box (active-set loop with full-box verification), vs Table 4.5";
  }
  std::string needs() const override {
    return "[driveline]? the Configuration I driveline, as for amb_ncv_robust (overrides of the\n"
           "      built-in model, or a full [driveline] with AMBs and [[ncv.joints]])\n"
           "[controller] kp_A_m, kd_A_s_m, ki_A_m_s (the reference design and start 0;\n"
           "      optional if [driveline.controller])\n"
           "[box] speed_rpm, load_torque_Nm, misalignment_deg, temperature_deviation_degF?,\n"
           "      misalignment_plane_deg?, refine_speeds\n"
           "[design_space] kp_A_m = [lo, hi], kd_A_s_m = [lo, hi], ki_free, ki_A_m_s = [lo, hi],\n"
           "      min_joint_clearance_m, min_amb_spacing_m (with free AMB positions)\n"
           "[[design_space.amb_positions]]? amb = \"AMB1\", range_m = [lo, hi] (the actuator\n"
           "      plane moves along its segment; no (kp, kd) map then)\n"
           "[objective]? exponent_scale_per_s, tie_break_weight\n"
           "[constraints]? levitation_factor, min_bending_damping_ratio, max_peak_sensitivity,\n"
           "      sensitivity_speeds_rpm, sensitivity_points, max_current_ratio?,\n"
           "      max_force_ratio?, min_frequency_separation? (the last three: optional)\n"
           "[imbalance]? midspan_eccentricity_m (Eq. 4.5 sine per shaft, default 2e-4) or\n"
           "      grade_mm_s (ISO 21940-11) with service_speed_rpm?, segment_phases_deg?,\n"
           "      uniform_speeds, static_correction\n"
           "[frequency_placement]? operating_speed_rpm, band_percent, band_points, orders,\n"
           "      max_frequency_Hz (0: automatic), max_damping_ratio\n"
           "[driver]? algorithm = cobyla|bobyqa|sbplx|direct_l|isres, starts, max_evaluations,\n"
           "      initial_step, x_tolerance, seed\n"
           "[active_set]? initial_points, points_added, agreement_tolerance_per_s, max_rounds,\n"
           "      track_refined_speeds (points follow each design's combination speeds),\n"
           "      track_fraction\n"
           "[map]? count (per axis, log-spaced over the design space; 0: no map),\n"
           "      over = critical_set|full_box, verdict_only (full_box only),\n"
           "      kp_A_m = [lo, hi]?, kd_A_s_m = [lo, hi]? (default: the design space)\n"
           "[floquet]? multiplier_tolerance, method (automatic | exponential_rk4 | magnus4 | ...)";
  }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    Inputs in;
    in.driveline = ReadNcvAmbDriveline(root, &in.controller);
    if (!(in.controller.pid.kd_A_s_m > 0) || !(in.controller.pid.ki_A_m_s > 0)) {
      root.Fail("controller",
                "the reference design needs kd_A_s_m > 0 and ki_A_m_s > 0 (the "
                "design space is log-scaled)");
    }
    in.box = ReadOperatingBox(root.Subtable("box"), &in.refine_speeds);
    std::string error;

    const Table s = root.Subtable("design_space");
    const std::vector<double> kp =
        s.Quantities("kp_A_m", unit::kAmpPerMetre, Range::Positive(), 2, 2);
    const std::vector<double> kd =
        s.Quantities("kd_A_s_m", unit::kAmpSecondPerMetre, Range::Positive(), 2, 2);
    in.space.kp_lower_A_m = kp[0];
    in.space.kp_upper_A_m = kp[1];
    in.space.kd_lower_A_s_m = kd[0];
    in.space.kd_upper_A_s_m = kd[1];
    if (!(kp[0] < kp[1])) s.Fail("kp_A_m", "lower bound must be below the upper");
    if (!(kd[0] < kd[1])) s.Fail("kd_A_s_m", "lower bound must be below the upper");
    in.space.ki_free = s.Boolean("ki_free", false);
    if (in.space.ki_free) {
      const std::vector<double> ki =
          s.Quantities("ki_A_m_s", unit::kAmpPerMetreSecond, Range::Positive(), 2, 2);
      if (!(ki[0] < ki[1])) s.Fail("ki_A_m_s", "lower bound must be below the upper");
      in.space.ki_lower_A_m_s = ki[0];
      in.space.ki_upper_A_m_s = ki[1];
    }
    // Free AMB positions ([[design_space.amb_positions]]): each range on its AMB's segment,
    // the sensor plane included, and clear of the segment's ends by the joint clearance.
    in.space.placement.min_joint_clearance_m =
        s.Quantity("min_joint_clearance_m", unit::kMetre, Range::Closed(0, 100),
                   in.space.placement.min_joint_clearance_m);
    in.space.placement.min_amb_spacing_m =
        s.Quantity("min_amb_spacing_m", unit::kMetre, Range::Closed(0, 100),
                   in.space.placement.min_amb_spacing_m);
    const std::vector<robust::AmbSite>& sites = in.driveline.ambs;
    const std::vector<Table> free = s.TableArray("amb_positions", 0, sites.size());
    std::vector<std::string> amb_names;
    for (const robust::AmbSite& a : sites) amb_names.push_back(a.name);
    for (const Table& t : free) {
      const std::string name = t.Choice("amb", amb_names);
      std::size_t k = 0;
      while (sites[k].name != name) ++k;
      for (const pid_optimization::AmbPositionRange& r : in.space.amb_positions) {
        if (r.amb == k) t.Fail("amb", "AMB \"" + name + "\" is freed twice");
      }
      const model::SegmentSpec& seg = in.driveline.rotor.segments[sites[k].at.segment];
      const double c = in.space.placement.min_joint_clearance_m;
      const double lo = seg.start_m + c, hi = seg.start_m + seg.length_m - c;
      const double offset = sites[k].amb.sensor_offset_m;
      const double hi_plane = std::min(hi, hi - offset), lo_plane = std::max(lo, lo - offset);
      const std::vector<double> range =
          t.Quantities("range_m", unit::kMetre, Range::Closed(lo_plane, hi_plane), 2, 2);
      if (!(range[0] < range[1])) t.Fail("range_m", "lower bound must be below the upper");
      const double x0 = sites[k].at.x_m;
      if (!(x0 >= range[0] && x0 <= range[1])) {
        t.Fail("range_m", "the reference position of " + name + " (" + Format(x0) +
                              " m) must lie inside the range (it is start 0)");
      }
      in.space.amb_positions.push_back({k, range[0], range[1]});
    }
    auto inside = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
    if (!inside(in.controller.pid.kp_A_m, kp[0], kp[1]) ||
        !inside(in.controller.pid.kd_A_s_m, kd[0], kd[1]) ||
        (in.space.ki_free &&
         !inside(in.controller.pid.ki_A_m_s, in.space.ki_lower_A_m_s, in.space.ki_upper_A_m_s))) {
      s.Fail("kp_A_m",
             "the reference design ([controller]) must lie inside [design_space] (it is "
             "start 0)");
    }

    if (const auto o = root.OptionalSubtable("objective")) {
      in.criteria.exponent_scale_per_s =
          o->Number("exponent_scale_per_s", Range::Positive(), in.criteria.exponent_scale_per_s);
      in.criteria.tie_break_weight =
          o->Number("tie_break_weight", Range::Closed(0, 1e3), in.criteria.tie_break_weight);
    }
    if (const auto k = root.OptionalSubtable("constraints")) {
      in.criteria.levitation_factor =
          k->Number("levitation_factor", Range::Closed(0, 100), in.criteria.levitation_factor);
      in.criteria.min_bending_damping_ratio = k->Number(
          "min_bending_damping_ratio", Range::Closed(0, 1), in.criteria.min_bending_damping_ratio);
      in.criteria.max_peak_sensitivity = k->Number("max_peak_sensitivity", Range::Closed(1, 100),
                                                   in.criteria.max_peak_sensitivity);
      if (k->Has("sensitivity_speeds_rpm")) {
        in.criteria.sensitivity_speeds_rad_s =
            k->Quantities("sensitivity_speeds_rpm", unit::kRpm, Range::Closed(0, 60000));
      }
      in.criteria.sensitivity_points = static_cast<int>(
          k->Integer("sensitivity_points", 10, 100000, in.criteria.sensitivity_points));
      // Optional constraints of the nominal checks below (absent: reported only, if at all).
      in.criteria.max_current_ratio =
          k->Number("max_current_ratio", Range::Closed(0, 100), in.criteria.max_current_ratio);
      in.criteria.max_force_ratio =
          k->Number("max_force_ratio", Range::Closed(0, 100), in.criteria.max_force_ratio);
      in.criteria.min_frequency_separation = k->Number(
          "min_frequency_separation", Range::Closed(0, 10), in.criteria.min_frequency_separation);
    }
    ReadNominalChecks(root, in.box, &in.criteria);
    if (const auto dr = root.OptionalSubtable("driver")) {
      const std::string a =
          dr->Choice("algorithm", {"cobyla", "bobyqa", "sbplx", "direct_l", "isres"}, "cobyla");
      using optimize::NloptAlgorithm;
      in.algorithm = a == "cobyla"     ? NloptAlgorithm::kCobyla
                     : a == "bobyqa"   ? NloptAlgorithm::kBobyqa
                     : a == "sbplx"    ? NloptAlgorithm::kSbplx
                     : a == "direct_l" ? NloptAlgorithm::kDirectL
                                       : NloptAlgorithm::kIsres;
      in.starts = static_cast<int>(dr->Integer("starts", 1, 1000, in.starts));
      in.max_evaluations =
          static_cast<int>(dr->Integer("max_evaluations", 1, 100000, in.max_evaluations));
      in.initial_step = dr->Number("initial_step", Range::Closed(1e-6, 1), in.initial_step);
      in.x_tolerance = dr->Number("x_tolerance", Range::Closed(0, 1), in.x_tolerance);
      in.seed = static_cast<std::uint64_t>(dr->Integer("seed", 0, 1LL << 62, 1));
    }
    if (const auto a = root.OptionalSubtable("active_set")) {
      in.initial_points =
          static_cast<int>(a->Integer("initial_points", 1, 10000, in.initial_points));
      in.points_added = static_cast<int>(a->Integer("points_added", 1, 10000, in.points_added));
      in.agreement_tolerance_per_s = a->Number("agreement_tolerance_per_s", Range::Closed(0, 10),
                                               in.agreement_tolerance_per_s);
      in.max_rounds = static_cast<int>(a->Integer("max_rounds", 1, 100, in.max_rounds));
      // Critical points that follow each design's own combination speeds (the zones move with
      // the gains and the AMB positions; see Criteria::tracked_base_speeds_rad_s).
      if (a->Boolean("track_refined_speeds", false)) {
        if (!in.refine_speeds) {
          a->Fail("track_refined_speeds",
                  "needs [box] refine_speeds = true (the points follow the refined speeds)");
        }
        in.criteria.tracked_base_speeds_rad_s = in.box.speeds_rad_s;
        in.criteria.track_fraction =
            a->Number("track_fraction", Range::Closed(1e-6, 0.5), in.criteria.track_fraction);
      }
    }
    if (const auto m = root.OptionalSubtable("map")) {
      in.map_count = static_cast<int>(m->Integer("count", 0, 100, in.map_count));
      // critical_set: seconds, but not S; full_box: each design as the study verifies one.
      in.map_over = m->Choice("over", {"critical_set", "full_box"}, "critical_set") == "full_box"
                        ? MapDomain::kFullBox
                        : MapDomain::kCriticalSet;
      in.map_verdict_only = m->Boolean("verdict_only", false);
      // A window of the design space (e.g. around both designs, leaving out the rows below the
      // levitation limit, whose full boxes are the most expensive ones and all unstable).
      if (m->Has("kp_A_m")) {
        in.map_kp_A_m = m->Quantities("kp_A_m", unit::kAmpPerMetre, Range::Positive(), 2, 2);
        if (!(in.map_kp_A_m[0] < in.map_kp_A_m[1]))
          m->Fail("kp_A_m", "lower end must be below the upper");
      }
      if (m->Has("kd_A_s_m")) {
        in.map_kd_A_s_m =
            m->Quantities("kd_A_s_m", unit::kAmpSecondPerMetre, Range::Positive(), 2, 2);
        if (!(in.map_kd_A_s_m[0] < in.map_kd_A_s_m[1]))
          m->Fail("kd_A_s_m", "lower end must be below the upper");
      }
      if (in.map_verdict_only && in.map_over != MapDomain::kFullBox) {
        m->Fail("verdict_only",
                "applies to over = \"full_box\" only (the critical-set map "
                "evaluates every point anyway)");
      }
    }
    if (!in.space.amb_positions.empty() && in.map_count > 0) {
      // The (kp, kd) map holds the AMBs where the baseline has them, which is not where the
      // optimised design has them: it would mark that design on a map it is not part of.
      const auto m = root.OptionalSubtable("map");
      if (m && m->Has("count")) {
        m->Fail("count",
                "the (kp, kd) map is drawn at one AMB placement; with free AMB positions "
                "([[design_space.amb_positions]]) set count = 0 (or leave [map] out)");
      }
      in.map_count = 0;
    }
    if (const auto f = root.OptionalSubtable("floquet")) ReadFloquetOptions(*f, &in.floquet);
    if (!in.driveline.IsValid(&error)) root.Fail("driveline", error);
    return std::make_unique<PidOptimizationStudy>(std::move(in));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakePidOptimizationStudyKind() {
  return std::make_unique<PidOptimizationKind>();
}

}  // namespace design::study
