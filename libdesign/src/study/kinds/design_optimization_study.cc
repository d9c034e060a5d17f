// The `design_optimization` study: a parametric driveline, named design variables, an objective
// and constraints named by evaluator (design/parametric/), solved by the NLopt drivers with a
// parallel multistart. The study reads the file, calls parametric::SolveDesignProblem and writes
// what it found: the optimum against the baseline, every evaluator at both, the history with a
// convergence plot, and a map of the objective over two variables around the optimum.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "../replicated.h"
#include "design/core/error.h"
#include "design/core/units.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/model_parameters.h"
#include "design/parametric/pareto.h"
#include "design/parametric/robust_design_problem.h"
#include "design/parametric/sensitivity.h"
#include "design/study/amb_input.h"
#include "design/study/kinds.h"
#include "design/study/results/design_optimization.h"
#include "design/study/sweep.h"
#include "ncv_amb_input.h"

namespace design::study {
namespace {

// Every controller chain of a driveline: the shared one and the per-AMB ones.
std::vector<control::AxisControllerOptions*> ControllersOf(parametric::Driveline* d) {
  std::vector<control::AxisControllerOptions*> out{&d->controller};
  for (control::AxisControllerOptions& c : d->amb_controllers) out.push_back(&c);
  return out;
}

using parametric::VariableKind;

std::string Format(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// The study-file unit of each kind's bounds: `lower_<suffix>`, `upper_<suffix>`,
// `initial_<suffix>`.
const Unit& FileUnit(VariableKind k) {
  switch (k) {
    case VariableKind::kPlyAngle:
      return unit::kDegree;
    case VariableKind::kPlyThickness:
    case VariableKind::kWallThickness:
    case VariableKind::kSensorOffset:
      return unit::kMillimetre;
    case VariableKind::kOuterDiameter:
    case VariableKind::kAmbPosition:
    case VariableKind::kSegmentLength:
      return unit::kMetre;
    case VariableKind::kProportionalGain:
      return unit::kAmpPerMetre;
    case VariableKind::kDerivativeGain:
      return unit::kAmpSecondPerMetre;
    case VariableKind::kIntegralGain:
      return unit::kAmpPerMetreSecond;
    case VariableKind::kDerivativeRolloff:
      return unit::kHertz;
    case VariableKind::kAvcEffortWeight:
      return unit::kSquareMicrometrePerSquareAmpere;  // the thesis's Ch. 4 unit
    default:
      return unit::kDimensionless;
  }
}

std::string Key(const char* stem, VariableKind k) {
  const Unit& u = FileUnit(k);
  return std::string(stem) + (u.suffix[0] != '\0' ? std::string("_") + u.suffix : "");
}

double ReadBound(const Table& t, const char* stem, VariableKind k) {
  const Unit& u = FileUnit(k);
  return u.suffix[0] != '\0' ? t.Quantity(Key(stem, k), u, Range::Any())
                             : t.Number(Key(stem, k), Range::Any());
}

// A design point given in a table as <variable name>_<file unit> per variable, each inside its
// variable's bounds ([pareto.reference], [sensitivity.at]); SI, in variable order.
std::vector<double> ReadDesignPoint(const Table& t,
                                    const std::vector<parametric::DesignVariable>& variables) {
  std::vector<double> x;
  for (const parametric::DesignVariable& v : variables) {
    const double value = ReadBound(t, v.name.c_str(), v.kind);
    if (!(value >= v.lower && value <= v.upper)) {
      const Unit& u = FileUnit(v.kind);
      t.Fail(Key(v.name.c_str(), v.kind),
             "outside the variable's bounds [" + Format(v.lower / u.scale) + ", " +
                 Format(v.upper / u.scale) + "]" +
                 (u.suffix[0] != '\0' ? std::string(" ") + u.suffix : ""));
    }
    x.push_back(value);
  }
  return x;
}

// The harmonic truncation of the AVC evaluators ([settings.avc], [pareto.verify.avc]).
void ReadAvcTruncation(const Table& a, robust::HarmonicResponseOptions* h) {
  h->max_balance_harmonics = static_cast<int>(
      a.Integer("max_balance_harmonics", h->num_harmonics, 200, h->max_balance_harmonics));
  h->relative_tolerance =
      a.Number("truncation_tolerance", Range::Closed(1e-14, 0.1), h->relative_tolerance);
}

// The run-up envelope of savc_min_temperature_margin_degF ([settings], [pareto.verify]), a list
// or from/to/count, if the table gives one.
void ReadSavcSpeeds(const Table& t, std::vector<double>* speeds_rad_s) {
  if (!t.Has("savc_speeds_rpm")) return;
  *speeds_rad_s =
      ReadAxis(t, "savc_speeds_rpm", unit::kRpm, Range::Closed(1, 60000), "savc_speeds_rad_s")
          .values;
}

parametric::DesignVariable ReadVariable(const Table& t) {
  parametric::DesignVariable v;
  v.name = t.String("name");
  const std::string kind = t.Choice("kind", parametric::VariableKindNames());
  parametric::VariableKindFromName(kind, &v.kind);
  const bool ply = v.kind == VariableKind::kPlyAngle || v.kind == VariableKind::kPlyThickness ||
                   v.kind == VariableKind::kPlyCount;
  const bool chain =
      v.kind == VariableKind::kProportionalGain || v.kind == VariableKind::kDerivativeGain ||
      v.kind == VariableKind::kIntegralGain || v.kind == VariableKind::kDerivativeRolloff;
  // The AVC and H-infinity weights belong to the design as a whole: no target.
  const bool shared =
      v.kind == VariableKind::kAvcEffortWeight || v.kind == VariableKind::kAvcPerformanceWeight ||
      v.kind == VariableKind::kHinfControlWeight || v.kind == VariableKind::kHinfNoiseWeight;
  // A chain parameter is shared by every AMB unless a target names one AMB.
  if (chain) {
    v.target = t.String("target", "");
  } else if (!shared) {
    v.target = t.String("target");
  }
  if (ply) {
    for (double p : t.Numbers("plies", Range::Closed(0, 1000), 1, 1000)) {
      if (p != std::floor(p)) t.Fail("plies", "ply indices are whole numbers (inner ply = 0)");
      v.plies.push_back(static_cast<int>(p));
    }
  }
  v.lower = ReadBound(t, "lower", v.kind);
  v.upper = ReadBound(t, "upper", v.kind);
  if (t.Has(Key("initial", v.kind))) v.initial = ReadBound(t, "initial", v.kind);
  v.scaling = t.Choice("scale", {"linear", "log"}, "linear") == "log" ? optimize::Scaling::kLog
                                                                      : optimize::Scaling::kLinear;
  return v;
}

struct Inputs {
  parametric::DesignProblem problem;
  optimize::Driver driver{optimize::Driver::kNlopt};
  optimize::NloptAlgorithm algorithm{optimize::NloptAlgorithm::kCobyla};
  int max_evaluations{200};
  double ipopt_tolerance{1e-8};
  double difference_step{1e-6};  // finite differences of the gradient-based drivers [scaled]
  int starts{1};
  std::uint64_t seed{1};
  double initial_step{0.1};
  double x_tolerance{1e-6};
  double f_tolerance{1e-8};
  // [driver] scheme = "critical_set": the robust driver over the objective's grid form.
  bool critical_set{false};
  parametric::ActiveSetOptions active_set{};
  // Map of the objective over two variables, the others at the optimum.
  bool map{false};
  std::size_t map_x{0}, map_y{0};
  int map_count{9};
  // [pareto]: the objective's front against a second criterion, one ε level per solve.
  bool pareto{false};
  parametric::ParetoOptions pareto_options{};
  bool pareto_logx{false}, pareto_logy{false};  // pareto.png's axes
  // [sensitivity]: every evaluator with each model parameter perturbed, at the optimum or, with
  // [sensitivity.at], at a given design (then nothing is optimised).
  bool sensitivity{false};
  std::vector<std::string> sensitivity_parameters{};
  parametric::SensitivityOptions sensitivity_options{};
  std::optional<std::vector<double>> sensitivity_at{};
};

class DesignOptimizationStudy final : public PreparedStudy {
 public:
  explicit DesignOptimizationStudy(Inputs in)
      : in_(std::move(in)), registry_(parametric::BuiltinEvaluators()) {}

  StudyStatus Run(RunContext& context) const override {
    DesignOptimizationStudyResults r;
    const StudyStatus status = Solve(context, &r);
    context.results() = ToJson(r);
    return status;
  }

  // The study's work: what Run reports is collected in `r`.
  StudyStatus Solve(RunContext& context, DesignOptimizationStudyResults* r) const {
    if (in_.sensitivity_at) {
      const parametric::DesignProblem& p = in_.problem;
      const parametric::Design d =
          parametric::ApplyDesign(p.baseline, p.variables, *in_.sensitivity_at);
      std::vector<std::pair<std::string, double>>& at = r->sensitivity_design.emplace();
      for (std::size_t k = 0; k < p.variables.size(); ++k) {
        at.emplace_back(p.variables[k].name, (*in_.sensitivity_at)[k]);
      }
      return RunSensitivity(context, d, "the given design ([sensitivity.at])", r);
    }
    if (in_.critical_set) return RunCriticalSet(context, r);
    if (in_.pareto) return RunPareto(context, r);
    const parametric::DesignProblem& p = in_.problem;
    const optimize::OptimizeOptions o = Options(context, "history.jsonl");
    context.progress().Note("optimising " + std::to_string(p.variables.size()) + " variables, " +
                            std::to_string(in_.starts) + " start(s), up to " +
                            std::to_string(in_.max_evaluations) + " evaluations each");
    StartProgress(context, "evaluations (at most)");
    const parametric::DesignSolution s = parametric::SolveDesignProblem(p, registry_, o);
    context.progress().Finish();
    if (s.result.status == optimize::Status::kCancelled || context.cancelled()) {
      return {StudyStatus::Code::kPartial, "interrupted; evaluations so far are in " +
                                               o.history.path +
                                               "; run again with --resume to finish"};
    }
    r->optimisation = WriteResults(context, s);
    WriteHistory(context, {"history.jsonl"});
    if (in_.map && !s.best_values.empty()) {
      const StudyStatus m = WriteMap(context, s);
      if (m.code != StudyStatus::Code::kComplete) return m;
    }
    if (in_.sensitivity) {
      const StudyStatus m = RunSensitivity(context, s.best, "the optimum", r);
      if (m.code != StudyStatus::Code::kComplete) return m;
    }
    return {StudyStatus::Code::kComplete, s.result.BriefReport()};
  }

  // [sensitivity]: the problem's evaluators at `design` with each model parameter perturbed
  // (parametric::EvaluateSensitivity): sensitivity.csv, sensitivity.png (the objective's
  // elasticity per parameter), results.json "sensitivity".
  StudyStatus RunSensitivity(RunContext& context, const parametric::Design& design,
                             const std::string& where,
                             DesignOptimizationStudyResults* report) const {
    const parametric::DesignProblem& p = in_.problem;
    std::vector<parametric::ModelParameter> ps;
    for (const std::string& n : in_.sensitivity_parameters) {
      ps.push_back(parametric::FindModelParameter(design, n));
    }
    parametric::SensitivityOptions so = in_.sensitivity_options;
    so.parallelism = context.options().parallelism;
    context.progress().Note("sensitivity of " + where + " to " + std::to_string(ps.size()) +
                            " model parameters (" + std::to_string(1 + 4 * ps.size()) +
                            " designs)");
    const parametric::SensitivityResult r =
        parametric::EvaluateSensitivity(design, p, ps, registry_, so, context.cancel());
    if (!r.complete || context.cancelled()) {
      return {StudyStatus::Code::kPartial,
              "interrupted in the sensitivity (it is not journalled: "
              "run again to redo it)"};
    }
    const std::vector<std::string> names = parametric::EvaluatorNames(p);
    CsvTable t;
    t.comment = "Sensitivity of " + where +
                " to model parameters: per parameter (index into results.json "
                "sensitivity.parameters) and evaluator (index into sensitivity.evaluators) the "
                "value at p, p -/+ h and p -/+ h/2, the central differences of steps h and h/2 "
                "and their relative difference, the elasticity (p/f df/dp), and for constraints "
                "whether they are met at p, p - h, p + h (SI)";
    t.columns = {"parameter_index",
                 "evaluator_index",
                 "parameter_nominal",
                 "step",
                 "nominal",
                 "minus",
                 "plus",
                 "minus_half",
                 "plus_half",
                 "derivative",
                 "derivative_half",
                 "step_agreement",
                 "elasticity",
                 "constrained",
                 "met_nominal",
                 "met_minus",
                 "met_plus"};
    CsvTable e;  // the objective's elasticity per parameter, for the plot
    e.comment = "Elasticity p/f df/dp of the objective (" + p.objective.evaluator +
                ") per model parameter (index into results.json sensitivity.parameters)";
    e.columns = {"parameter_index", "elasticity"};
    std::size_t violated = 0;
    for (std::size_t i = 0; i < r.parameters.size(); ++i) {
      const parametric::ParameterSensitivity& q = r.parameters[i];
      for (const parametric::SensitivityValue& v : q.values) {
        const auto k = static_cast<std::size_t>(std::find(names.begin(), names.end(), v.evaluator) -
                                                names.begin());
        t.rows.push_back({static_cast<double>(i), static_cast<double>(k), q.parameter.nominal,
                          q.step, v.nominal, v.minus, v.plus, v.minus_half, v.plus_half,
                          v.derivative, v.derivative_half, v.step_agreement, v.elasticity,
                          v.constrained ? 1.0 : 0.0, v.met_nominal ? 1.0 : 0.0,
                          v.met_minus ? 1.0 : 0.0, v.met_plus ? 1.0 : 0.0});
        if (v.constrained) violated += !(v.met_minus && v.met_plus);
        if (v.evaluator == p.objective.evaluator) {
          e.rows.push_back({static_cast<double>(i), v.elasticity});
        }
      }
    }
    context.output().WriteTable("sensitivity.csv", t);
    context.output().WriteTable("sensitivity_objective.csv", e);
    report->sensitivity = {where, names, r, so.relative_step, so.absolute_step};
    if (violated > 0) {
      context.Warn("sensitivity_constraints",
                   std::to_string(violated) +
                       " (parameter, constraint) pairs are violated at a perturbed value "
                       "(results.json sensitivity.parameters[].values[].met)");
    }
    PlotSpec plot;
    plot.kind = "scatter";
    plot.file = "sensitivity.png";
    plot.csv = "sensitivity_objective.csv";
    plot.title = "Elasticity of " + p.objective.evaluator + " per model parameter";
    plot.x = "parameter_index";
    std::string xl;
    for (std::size_t i = 0; i < r.parameters.size(); ++i) {
      xl += (i ? ", " : "") + std::to_string(i) + " " + r.parameters[i].parameter.name;
    }
    plot.xlabel = xl;
    plot.y = {"elasticity"};
    plot.ylabel = "p/f df/dp";
    plot.labels = {"central difference, step h/2"};
    plot.hlines = nlohmann::json::array({{{"value", 0.0}, {"label", ""}}});
    context.output().AddPlot(plot);
    return {StudyStatus::Code::kComplete,
            std::to_string(r.parameters.size()) + " model parameters, " +
                std::to_string(r.evaluations) + " designs; " + std::to_string(violated) +
                " constraints violated at a perturbed value"};
  }

 private:
  static std::string RoundHistory(int round) {
    return "history_round" + std::to_string(round) + ".jsonl";
  }
  static std::string LevelHistory(std::size_t level) {
    return "history_level" + std::to_string(level) + ".jsonl";
  }
  static std::string VerificationFile(const std::string& tag) {
    return "verification_" + tag + ".json";
  }

  // The optimiser's options: driver, starts, journal `history` in the output folder, cancel,
  // progress per evaluation.
  optimize::OptimizeOptions Options(RunContext& context, const std::string& history) const {
    optimize::OptimizeOptions o;
    o.driver.driver = in_.driver;
    o.driver.ipopt.tolerance = in_.ipopt_tolerance;
    o.driver.ipopt.max_iterations = in_.max_evaluations;
    o.driver.differences.step = in_.difference_step;
    o.driver.nlopt.algorithm = in_.algorithm;
    o.driver.nlopt.initial_step = in_.initial_step;
    o.driver.max_evaluations = in_.max_evaluations;
    o.driver.x_tolerance = in_.x_tolerance;
    o.driver.f_tolerance = in_.f_tolerance;
    o.driver.nan_policy = optimize::NanPolicy::kPenalty;
    o.multistart.num_starts = in_.starts;
    o.multistart.seed = in_.seed;
    o.parallelism = context.options().parallelism;
    o.processes = context.options().processes;  // starts shared out under MPI
    o.history.path = context.output().File(history);
    o.history.resume = context.options().resume;
    DESIGN_THROW_UNLESS(
        context.options().resume || !std::filesystem::exists(o.history.path),
        o.history.path + " exists: run with --resume to continue it, or choose another --out");
    o.cancel = context.cancel();
    o.on_evaluation = [&context](std::size_t n) { context.progress().Update(n); };
    return o;
  }

  // Progress: evaluations against the budget (an upper bound: starts may converge early).
  // Gradient drivers also evaluate 2 points per continuous variable per gradient.
  void StartProgress(RunContext& context, const std::string& what) const {
    const parametric::DesignProblem& p = in_.problem;
    const optimize::DesignSpace space = parametric::MakeDesignSpace(p.baseline, p.variables);
    const bool gradients =
        in_.driver == optimize::Driver::kIpopt || in_.algorithm == optimize::NloptAlgorithm::kSlsqp;
    const std::size_t per_request =
        gradients ? 1 + 2 * static_cast<std::size_t>(space.num_continuous()) : 1;
    context.progress().Start(what,
                             space.NumDiscreteCombinations() *
                                 static_cast<std::size_t>(in_.starts) *
                                 static_cast<std::size_t>(in_.max_evaluations) * per_request,
                             0);
  }

  // [pareto]: the ε-constraint front (parametric::SolveParetoFront), each level journalled in
  // history_level<i>.jsonl (--resume replays them), then pareto.csv, pareto.png and the levels
  // in results.json.
  StudyStatus RunPareto(RunContext& context, DesignOptimizationStudyResults* report) const {
    const parametric::DesignProblem& p = in_.problem;
    parametric::ParetoOptions po = in_.pareto_options;
    const std::size_t n = po.levels.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::string path = context.output().File(LevelHistory(i));
      DESIGN_THROW_UNLESS(
          context.options().resume || !std::filesystem::exists(path),
          path + " exists: run with --resume to continue it, or choose another --out");
    }
    po.history_path = [&](std::size_t i) { return context.output().File(LevelHistory(i)); };
    po.on_level = [&](std::size_t i, const parametric::DesignSolution& s) {
      context.progress().Finish();
      context.progress().Note("level " + std::to_string(i + 1) + "/" + std::to_string(n) + " (" +
                              po.second.evaluator + (PositiveSecond() ? " >= " : " <= ") +
                              Format(po.levels[i]) + "): " + s.result.BriefReport());
      if (i + 1 < n) {
        StartProgress(context, "level " + std::to_string(i + 2) + " evaluations (at most)");
      } else if (po.verify || !po.references.empty()) {
        context.progress().Note(
            "evaluating " + std::to_string(po.references.size()) + " reference design(s)" +
            (po.verify ? " and verifying " + std::to_string(n) + " front points" : std::string()));
      }
    };
    context.progress().Note("tracing the front of " + p.objective.evaluator + " against " +
                            po.second.evaluator + " over " + std::to_string(n) + " levels");
    const optimize::OptimizeOptions o = Options(context, LevelHistory(0));
    StartProgress(context, "level 1 evaluations (at most)");
    const parametric::ParetoFront f = parametric::SolveParetoFront(p, registry_, po, o);
    context.progress().Finish();
    if (!f.complete || context.cancelled()) {
      return {StudyStatus::Code::kPartial,
              "interrupted at level " + std::to_string(f.points.size() + 1) + " of " +
                  std::to_string(n) + "; run again with --resume to finish"};
    }
    CsvTable t;
    t.comment = "Pareto front by epsilon constraint: per level the best design's objective (" +
                p.objective.evaluator + ") and second criterion (" + po.second.evaluator +
                "), feasible, dominated (by another feasible level's design), and the variables "
                "(SI)";
    t.columns = {"level", "objective", "second", "feasible", "dominated", "evaluations"};
    for (const auto& v : p.variables) t.columns.push_back(v.name);
    // With [pareto.verify]: whether every verification value is met, then each value.
    if (po.verify) {
      t.comment +=
          "; verified (every [pareto.verify] evaluator, under its own settings, meets "
          "the level's bounds on it) and the verification values (SI)";
      t.columns.push_back("verified");
      for (const std::string& e : po.verify->evaluators) t.columns.push_back("verify_" + e);
    }
    std::size_t dominated = 0, infeasible = 0, unverified = 0;
    for (const parametric::ParetoPoint& q : f.points) {
      std::vector<double> row = {q.level,
                                 q.objective,
                                 q.second,
                                 q.feasible ? 1.0 : 0.0,
                                 q.dominated ? 1.0 : 0.0,
                                 static_cast<double>(q.solution.result.evaluations)};
      for (std::size_t k = 0; k < p.variables.size(); ++k) {
        const double x = k < q.solution.best_values.size()
                             ? q.solution.best_values[k]
                             : std::numeric_limits<double>::quiet_NaN();
        row.push_back(x);
      }
      if (po.verify) {
        row.push_back(q.verified ? 1.0 : 0.0);
        for (const parametric::VerifiedValue& v : q.verification) {
          row.push_back(v.value.value.ok ? v.value.value.value
                                         : std::numeric_limits<double>::quiet_NaN());
        }
      }
      t.rows.push_back(row);
      dominated += q.dominated;
      infeasible += !q.feasible;
      unverified += po.verify && !q.verified;
    }
    context.output().WriteTable("pareto.csv", t);
    // Where the baseline sits against the front, and variables every level pushes to a bound.
    const std::vector<parametric::NamedValue>& base = f.points.front().solution.at_baseline;
    auto value_at_baseline = [&](const std::string& name) {
      for (const parametric::NamedValue& v : base) {
        if (v.name == name && v.value.ok) return v.value.value;
      }
      return std::numeric_limits<double>::quiet_NaN();
    };
    const double base_objective = value_at_baseline(p.objective.evaluator);
    const double base_second = value_at_baseline(po.second.evaluator);
    for (std::size_t k = 0; k < p.variables.size(); ++k) {
      const parametric::DesignVariable& v = p.variables[k];
      const double span = v.upper - v.lower;
      bool lower = true, upper = true;
      for (const parametric::ParetoPoint& q : f.points) {
        if (k >= q.solution.best_values.size()) continue;
        lower = lower && std::abs(q.solution.best_values[k] - v.lower) < 1e-6 * span;
        upper = upper && std::abs(q.solution.best_values[k] - v.upper) < 1e-6 * span;
      }
      if (lower || upper) {
        context.Warn("variable_at_bound",
                     "every level's design has " + v.name + " on its " +
                         (lower ? "lower" : "upper") +
                         " bound: the front is bounded by the design space there, not by the "
                         "criteria");
      }
    }
    DesignOptimizationStudyResults::Pareto& pareto = report->pareto.emplace();
    pareto.objective = p.objective.evaluator;
    pareto.second = po.second.evaluator;
    pareto.second_maximized = PositiveSecond();
    pareto.front = f;
    for (const parametric::DesignVariable& v : p.variables) pareto.variables.push_back(v.name);
    if (po.verify) pareto.verify_evaluators = po.verify->evaluators;
    pareto.unverified_levels = unverified;
    pareto.baseline = base;
    nlohmann::json markers = nlohmann::json::array();
    for (const parametric::ParetoReferencePoint& r : f.references) {
      if (std::isfinite(r.objective) && std::isfinite(r.second)) {
        markers.push_back({{"x", r.second}, {"y", r.objective}, {"label", r.reference.label}});
      }
    }
    if (unverified > 0) {
      context.Warn(
          "unverified_levels",
          std::to_string(unverified) +
              " levels' designs fail their verification ([pareto.verify]): a bound the "
              "front's evaluation meets is not met under the verification's settings, "
              "or a verification evaluator failed (results.json pareto.levels[].verification)");
    }
    if (dominated > 0) {
      context.Warn("dominated_levels",
                   std::to_string(dominated) +
                       " levels' designs are dominated by another level's: their solves ended "
                       "in local optima (raise [driver] starts)");
    }
    if (infeasible > 0) {
      context.Warn("infeasible_levels", std::to_string(infeasible) +
                                            " levels found no feasible design (the level may "
                                            "lie beyond what the variables reach)");
    }
    PlotSpec plot;
    plot.file = "pareto.png";
    plot.csv = "pareto.csv";
    plot.title = "Pareto front: " + p.objective.evaluator + " vs " + po.second.evaluator;
    plot.x = "second";
    plot.xlabel = po.second.evaluator;
    plot.y = {"objective"};
    plot.ylabel = p.objective.evaluator;
    plot.styles = {"o-"};
    plot.labels = {"best design per level (epsilon constraint)"};
    // The baseline's marker unless references are given (they are the comparison, and a
    // baseline may sit where a criterion means nothing, e.g. AVC levels of a loop with σ > 1).
    if (f.references.empty() && std::isfinite(base_objective) && std::isfinite(base_second)) {
      markers.insert(
          markers.begin(),
          nlohmann::json{{"x", base_second}, {"y", base_objective}, {"label", "baseline"}});
    }
    plot.markers = markers;
    plot.logx = in_.pareto_logx;
    plot.logy = in_.pareto_logy;
    context.output().AddPlot(plot);
    return {StudyStatus::Code::kComplete, std::to_string(f.points.size()) + " levels, " +
                                              std::to_string(f.evaluations) + " evaluations; " +
                                              std::to_string(dominated) + " dominated, " +
                                              std::to_string(infeasible) + " infeasible"};
  }

  bool PositiveSecond() const {
    return in_.pareto_options.second.sense == optimize::Sense::kMaximize;
  }

  // [driver] scheme = "critical_set": the active-set loop of the robust driver over the
  // objective's grid form (parametric::SolveRobustDesignProblem). Each round's evaluations are
  // journalled (history_round<r>.jsonl), each full-grid verification is a journalled sweep of
  // its grid points (journal-verification_<tag>.jsonl) and is stored when complete
  // (verification_<tag>.json): --resume replays them, so an interrupt loses at most the
  // evaluations and grid points in flight.
  StudyStatus RunCriticalSet(RunContext& context, DesignOptimizationStudyResults* report) const {
    const auto t0 = std::chrono::steady_clock::now();
    const parametric::DesignProblem& p = in_.problem;
    parametric::RobustSolveOptions ro;
    ro.robust.active_set = in_.active_set;
    ro.robust.optimize = [&](int round) {
      const optimize::OptimizeOptions o = Options(context, RoundHistory(round));
      StartProgress(context, "round " + std::to_string(round) + " evaluations (at most)");
      return o;
    };
    ro.robust.optimised = [&](int round, const optimize::OptimizeResult&) {
      context.progress().Finish();
      context.progress().Note("round " + std::to_string(round) +
                              ": verifying the optimum over the full grid");
    };
    ro.robust.note = [&](const std::string& m) { context.progress().Note(m); };
    ro.robust.cancelled = [&] { return context.cancelled(); };
    ro.verification_parallelism = context.options().parallelism;
    // Each verification is a journalled sweep over the design's grid points: it resumes point by
    // point, and under MPI its points are shared out over the ranks.
    ro.evaluate_points =
        [&](const std::string& tag, const std::vector<parametric::GridPoint>& points,
            const std::function<double(const parametric::GridPoint&, parametric::GridWorkspace*)>&
                at) {
          std::vector<double> index(points.size());
          for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<double>(i);
          SweepSpec spec{"verification_" + tag, Grid({{"grid_point", index}}), {"value"}};
          spec.whole_in_every_shard = true;  // the next round starts from it
          const SweepResult r = Sweep<parametric::GridWorkspace>(
              context, spec, [] { return parametric::GridWorkspace{}; },
              [&](const std::vector<double>&, std::size_t i, parametric::GridWorkspace& ws) {
                return std::vector<double>{at(points[i], &ws)};
              });
          std::vector<double> values;
          if (!r.complete) return values;
          for (const std::vector<double>& row : r.table.rows) values.push_back(row[1]);
          return values;
        };
    ro.load_verification = [&](const std::string& tag, parametric::GridVerification* v) {
      // Rank 0's stored verification reaches every rank of an MPI job (the others' output
      // folders are scratch), so that every rank goes on alike.
      const std::string text =
          internal::OnRootForAll(context.options().processes, [&]() -> std::string {
            const std::string path = context.output().File(VerificationFile(tag));
            if (!context.options().resume || !std::filesystem::exists(path)) return {};
            std::ifstream in(path);
            return std::string(std::istreambuf_iterator<char>(in), {});
          });
      if (text.empty()) return false;
      const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
      if (j.is_discarded() || !j.value("complete", false)) return false;
      v->complete = true;
      v->worst = j["worst"].is_number() ? j["worst"].get<double>()
                                        : std::numeric_limits<double>::quiet_NaN();
      for (const auto& q : j["points"]) {
        v->points.push_back({q[0].get<double>(), q[1].get<std::size_t>(), q[2].get<std::size_t>()});
        v->values.push_back(q[3].is_number() ? q[3].get<double>()
                                             : std::numeric_limits<double>::quiet_NaN());
      }
      context.progress().Note("verification " + tag + " replayed from " + VerificationFile(tag));
      return true;
    };
    ro.save_verification = [&](const std::string& tag, const parametric::GridVerification& v) {
      nlohmann::json j = {{"complete", v.complete}, {"worst", v.worst}};
      nlohmann::json pts = nlohmann::json::array();
      for (std::size_t i = 0; i < v.points.size(); ++i) {
        const parametric::GridPoint& q = v.points[i];
        pts.push_back({q.speed_rad_s, q.case_index, q.model_index, v.values[i]});
      }
      j["points"] = pts;
      const std::string path = context.output().File(VerificationFile(tag));
      const std::string tmp = path + ".tmp";
      {
        std::ofstream out(tmp);
        out << j.dump() << "\n";
      }
      std::filesystem::rename(tmp, path);  // whole or absent, also when killed
      context.progress().Note("verification " + tag + ": worst " + Format(v.worst) + " over " +
                              std::to_string(v.points.size()) + " grid points");
    };
    for (int round = 1; round <= in_.active_set.max_rounds; ++round) {
      const std::string path = context.output().File(RoundHistory(round));
      DESIGN_THROW_UNLESS(
          context.options().resume || !std::filesystem::exists(path),
          path + " exists: run with --resume to continue it, or choose another --out");
    }
    context.progress().Note("optimising " + std::to_string(p.variables.size()) +
                            " variables over a critical set of the grid, verified over the full "
                            "grid (up to " +
                            std::to_string(in_.active_set.max_rounds) + " rounds)");
    const parametric::RobustDesignSolution rs =
        parametric::SolveRobustDesignProblem(p, registry_, ro);
    using Status = parametric::RobustDesignResult::Status;
    const parametric::RobustDesignResult& r = rs.robust;
    if (r.status == Status::kCancelled || context.cancelled()) {
      return {StudyStatus::Code::kPartial,
              "interrupted in round " + std::to_string(r.interrupted_round) +
                  "; run again with --resume to finish (journalled rounds and stored "
                  "verifications are replayed)"};
    }
    if (r.status == Status::kIncomplete) {
      return {StudyStatus::Code::kPartial, r.message + "; run again with --resume to finish"};
    }
    if (r.status == Status::kFailed) throw std::runtime_error("design_optimization " + r.message);

    parametric::DesignSolution s;
    s.result = r.best()->result;
    s.best_values = rs.best_values;
    s.best = rs.best;
    s.at_baseline = rs.at_baseline;
    s.at_best = rs.at_best;
    DesignOptimizationStudyResults::Optimisation& o =
        report->optimisation.emplace(WriteResults(context, s));
    o.evaluations = r.evaluations;
    o.replayed = r.replayed;
    // The whole loop: every round's optimisation and every verification.
    o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<std::string> histories;
    for (const parametric::RobustRound& rr : r.rounds) histories.push_back(RoundHistory(rr.round));
    const bool agreed = r.status == Status::kAgreed;
    DesignOptimizationStudyResults::CriticalSet& c = report->critical_set.emplace();
    c.result = r;
    c.round_histories = histories;
    c.agreement_tolerance = in_.active_set.agreement_tolerance;
    if (p.settings.robust.track_critical_points) {
      c.track_fraction = p.settings.robust.track_fraction;
    }
    if (!agreed) {
      context.Warn("not_agreed",
                   "the last round's optimum is worse over the full grid than over its critical "
                   "set by more than the agreement tolerance (" +
                       r.message +
                       "): the reported optimum is the best verified design, not "
                       "a proven min-max optimum");
    }
    WriteHistory(context, histories);
    if (in_.map && !s.best_values.empty()) {
      const StudyStatus m = WriteMap(context, s);
      if (m.code != StudyStatus::Code::kComplete) return m;
    }
    return {StudyStatus::Code::kComplete, r.message};
  }
  // The optimisation's report (the caller replaces the totals of a multi-round run).
  DesignOptimizationStudyResults::Optimisation WriteResults(
      RunContext& context, const parametric::DesignSolution& s) const {
    const parametric::DesignProblem& p = in_.problem;
    DesignOptimizationStudyResults::Optimisation out;
    out.driver = in_.driver;
    out.algorithm = in_.algorithm;
    out.difference_step = in_.difference_step;
    out.result = s.result;
    out.evaluations = s.result.evaluations;
    out.replayed = s.result.replayed;
    for (std::size_t k = 0; k < p.variables.size(); ++k) {
      const parametric::DesignVariable& v = p.variables[k];
      DesignOptimizationStudyResults::Variable vj{v, parametric::BaselineValue(p.baseline, v)};
      if (!s.best_values.empty()) {
        vj.optimum = s.best_values[k];
        const double span = v.upper - v.lower;
        vj.at_bound = std::abs(s.best_values[k] - v.lower) < 1e-6 * span   ? "lower"
                      : std::abs(s.best_values[k] - v.upper) < 1e-6 * span ? "upper"
                                                                           : "";
        if (vj.at_bound != "") {
          context.Warn("variable_at_bound",
                       "the optimum's " + v.name + " sits on its " + vj.at_bound +
                           " bound: the bound, not the design problem, decides it");
        }
      }
      out.variables.push_back(vj);
    }
    if (!s.result.feasible) {
      context.Warn("infeasible", "no feasible design was found: " + s.result.message);
    }
    if (s.result.status == optimize::Status::kMaxEvaluations) {
      context.Warn("budget", "the driver stopped on its evaluation budget, not on a tolerance");
    }
    for (const parametric::NamedValue& v : s.at_best) {
      if (v.value.message.find("end of the frequency grid") != std::string::npos) {
        context.Warn("peak_at_grid_end", v.name + " at the optimum: " + v.value.message);
      }
    }
    // A worst Floquet exponent at the nominal torsion modes' decay rate measures that mode's
    // damping (which AMB variables do not move), not the design: report the floor beside it.
    for (const parametric::NamedValue& v : s.at_best) {
      if (v.name != "worst_floquet_exponent_per_s" || !v.value.ok || !s.best.driveline.ncv) {
        continue;
      }
      const robust::NcvAmbDriveline model(parametric::NcvSpecAt(s.best.driveline));
      const double floor = robust::TorsionDecayFloor(robust::NominalModalSummary(
          model, parametric::DrivelineFeedback(s.best.driveline, model.ambs())));
      out.torsion_floor_per_s = floor;
      if (std::isfinite(floor) && std::abs(v.value.value - floor) <= 0.05 * std::abs(floor)) {
        context.Warn("objective_at_floor",
                     "the optimum's worst Floquet exponent " + std::to_string(v.value.value) +
                         " 1/s is within 5 % of the decay rate of the nominal torsion mode (" +
                         std::to_string(floor) +
                         " 1/s), which the AMB variables do not move: the design is decided by "
                         "where the optimiser stopped on that floor");
      }
    }
    // A minimum bending damping ratio that the variables do not move (the least-damped bending
    // mode barely moves the AMB planes): reported with the range the gains move it over.
    for (const parametric::NamedValue& v : s.at_best) {
      if (v.name != "ncv_min_bending_damping_ratio" || !v.value.ok || !s.best.driveline.ncv) {
        continue;
      }
      const robust::NcvAmbDriveline model(parametric::NcvSpecAt(s.best.driveline));
      auto summary = [&](double scale) {
        parametric::Driveline d = s.best.driveline;
        for (control::AxisControllerOptions* c : ControllersOf(&d)) {
          c->pid.kp_A_m *= scale;
          c->pid.kd_A_s_m *= scale;
          c->pid.ki_A_m_s *= scale;
        }
        return robust::NominalModalSummary(model, parametric::DrivelineFeedback(d, model.ambs()));
      };
      const robust::BendingDampingFloor f = robust::FindBendingDampingFloor(summary(1.0), summary);
      if (!f.found) continue;
      out.bending_damping_floor = f;
      if (f.AtFloor()) {
        context.Warn("constraint_at_floor",
                     "ncv_min_bending_damping_ratio " + std::to_string(f.damping_ratio) +
                         " at the optimum is the damping of the " + std::to_string(f.frequency_hz) +
                         " Hz bending mode, which the AMB gains do not move (" +
                         std::to_string(f.scaled_min_ratio) + " to " +
                         std::to_string(f.scaled_max_ratio) +
                         " with every gain halved or doubled): it judges the structure's "
                         "material damping, not the design");
      }
    }
    out.baseline = s.at_baseline;
    out.optimum = s.at_best;
    out.wall_seconds = s.result.wall_seconds;

    // The optimum against the baseline, one row per evaluator.
    CsvTable t;
    t.comment = "Objective and constraint evaluators at the baseline and at the optimum (SI)";
    t.columns = {"evaluator_index", "baseline", "optimum"};
    for (std::size_t k = 0; k < s.at_baseline.size(); ++k) {
      t.rows.push_back(
          {static_cast<double>(k), s.at_baseline[k].value.value, s.at_best[k].value.value});
    }
    context.output().WriteTable("evaluators.csv", t);
    return out;
  }

  // history.csv from the optimiser's journals, one per round (one line per evaluation, in the
  // order they were made: with several starts on several threads that order is the completion
  // order). In the critical-set scheme the objective is the worst over the round's set.
  void WriteHistory(RunContext& context, const std::vector<std::string>& journals) const {
    const optimize::Problem problem = parametric::MakeProblem(in_.problem, registry_);
    CsvTable t;
    t.comment = "Every evaluation: variables (SI), objective, constraints, scalar F, violation";
    t.columns = {"evaluation", "round"};
    for (const auto& v : in_.problem.variables) t.columns.push_back(v.name);
    for (const auto& o : problem.objectives) t.columns.push_back(o.name);
    for (const auto& c : problem.constraints) t.columns.push_back(c.name);
    t.columns.insert(t.columns.end(), {"F", "max_violation", "best_feasible_objective"});
    std::string line;
    double best = std::numeric_limits<double>::quiet_NaN();
    int n = 0;
    auto num = [](const nlohmann::json& x) {
      return x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN();
    };
    for (std::size_t round = 0; round < journals.size(); ++round) {
      std::ifstream in(context.output().File(journals[round]));
      while (std::getline(in, line)) {
        const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.contains("x")) continue;
        optimize::DesignPoint point;
        point.continuous.resize(static_cast<Eigen::Index>(j["x"].size()));
        for (std::size_t k = 0; k < j["x"].size(); ++k) {
          point.continuous(static_cast<Eigen::Index>(k)) = num(j["x"][k]);
        }
        for (const auto& d : j["discrete"]) point.discrete.push_back(num(d));
        optimize::Evaluation e;
        for (const auto& v : j["objectives"]) e.objectives.push_back(num(v));
        for (const auto& v : j["constraints"]) e.constraints.push_back(num(v));
        std::vector<double> row = {static_cast<double>(++n), static_cast<double>(round + 1)};
        for (double v : parametric::VariableValues(in_.problem.variables, point)) row.push_back(v);
        row.insert(row.end(), e.objectives.begin(), e.objectives.end());
        row.insert(row.end(), e.constraints.begin(), e.constraints.end());
        const double violation = problem.MaxViolation(e);
        if (std::isfinite(e.objectives[0]) && violation <= 1e-7 &&
            (std::isnan(best) || (in_.problem.objective.sense == optimize::Sense::kMinimize
                                      ? e.objectives[0] < best
                                      : e.objectives[0] > best))) {
          best = e.objectives[0];
        }
        row.insert(row.end(), {problem.ScalarObjective(e), violation, best});
        t.rows.push_back(row);
      }
    }
    context.output().WriteTable("history.csv", t);
    PlotSpec plot;
    plot.file = "convergence.png";
    plot.title = "Convergence: objective of every evaluation and best feasible so far";
    plot.csv = "history.csv";
    plot.x = "evaluation";
    plot.xlabel = "evaluation";
    plot.y = {problem.objectives[0].name, "best_feasible_objective"};
    plot.labels = {"evaluated", "best feasible so far"};
    plot.styles = {"o", "k-"};
    plot.ylabel = problem.objectives[0].name + " [" + problem.objectives[0].unit + "]";
    context.output().AddPlot(plot);
  }

  // The objective and the feasibility over two variables, the others at the optimum; resumable
  // (a sweep journal), the baseline and the optimum marked.
  StudyStatus WriteMap(RunContext& context, const parametric::DesignSolution& s) const {
    const parametric::DesignProblem& p = in_.problem;
    const auto& vx = p.variables[in_.map_x];
    const auto& vy = p.variables[in_.map_y];
    auto axis = [&](const parametric::DesignVariable& v) {
      GridAxis a;
      a.name = v.name;
      for (int k = 0; k < in_.map_count; ++k) {
        const double u = static_cast<double>(k) / (in_.map_count - 1);
        a.values.push_back(v.scaling == optimize::Scaling::kLog
                               ? v.lower * std::pow(v.upper / v.lower, u)
                               : v.lower + u * (v.upper - v.lower));
      }
      return a;
    };
    std::vector<std::string> outputs = {p.objective.evaluator, "max_violation"};
    SweepSpec spec{"design_map", Grid({axis(vx), axis(vy)}), outputs};
    const optimize::Problem problem = parametric::MakeProblem(p, registry_);
    struct Workspace {
      std::unique_ptr<optimize::Evaluator> evaluator;
    };
    const std::vector<double> best = s.best_values;
    const SweepResult r = Sweep<Workspace>(
        context, spec, [&problem] { return Workspace{problem.make_evaluator()}; },
        [&](const std::vector<double>& xy, std::size_t, Workspace& w) {
          std::vector<double> values = best;
          values[in_.map_x] = xy[0];
          values[in_.map_y] = xy[1];
          optimize::Evaluation e;
          w.evaluator->Evaluate(parametric::MakeDesignPoint(p.variables, values), &e);
          return std::vector<double>{e.objectives[0], problem.MaxViolation(e)};
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    CsvTable t = r.table;
    t.comment =
        "Objective and normalised constraint violation over two variables, others at the optimum";
    context.output().WriteTable("design_map.csv", t);
    // Display in the study file's units (degrees, millimetres), SI in the CSV.
    auto display = [](const parametric::DesignVariable& v) {
      const Unit& u = FileUnit(v.kind);
      return std::pair<double, std::string>(
          1.0 / u.scale, v.name + " [" + (u.suffix[0] != '\0' ? u.suffix : "-") + "]");
    };
    const auto [sx, xlabel] = display(vx);
    const auto [sy, ylabel] = display(vy);
    for (const auto& [col, label] : std::vector<std::pair<std::string, std::string>>{
             {p.objective.evaluator, p.objective.evaluator},
             {"max_violation", "normalised constraint violation (0: feasible)"}}) {
      PlotSpec m;
      m.kind = "heatmap";
      m.file = "map_" + col + ".png";
      m.title = label + " over " + vx.name + " and " + vy.name + " (others at the optimum)";
      m.csv = "design_map.csv";
      m.x = vx.name;
      m.y = {vy.name, col};
      m.x_scale = sx;
      m.y_scales = {sy, 1.0};
      m.xlabel = xlabel;
      m.ylabel = ylabel;
      m.clabel = label;
      m.logx = vx.scaling == optimize::Scaling::kLog;
      m.markers = nlohmann::json::array(
          {{{"x", parametric::BaselineValue(p.baseline, vx) * sx},
            {"y", parametric::BaselineValue(p.baseline, vy) * sy},
            {"label", "baseline"},
            {"marker", "o"},
            {"face", "white"},
            {"edge", "black"}},
           {{"x", s.best_values[in_.map_x] * sx},
            {"y", s.best_values[in_.map_y] * sy},
            {"label",
             s.result.feasible ? "optimum" : "least infeasible (no feasible design found)"},
            {"marker", "*"},
            {"color", "red"},
            {"edge", "black"}}});
      context.output().AddPlot(m);
    }
    return {StudyStatus::Code::kComplete, "map written"};
  }

  Inputs in_;
  parametric::EvaluatorRegistry registry_;
};

class DesignOptimizationKind final : public StudyKind {
 public:
  std::string name() const override { return "design_optimization"; }
  std::string summary() const override {
    return "layup, tube, AMB placement and controller variables of a driveline optimised for a "
           "named objective under named constraints";
  }
  std::string needs() const override {
    return "[driveline] (materials or laminates, segments, ambs, controller; usually included)\n"
           "[[variables]] name, kind (ply_angle | ply_thickness | ply_count | outer_diameter |\n"
           "      wall_thickness | amb_position | sensor_offset | kp | kd | ki |\n"
           "      derivative_rolloff | avc_effort_weight | avc_performance_weight |\n"
           "      segment_length | hinf_control_weight | hinf_noise_weight), target (a\n"
           "      laminate, segment or AMB; none for the AVC and H-infinity weights; for kp,\n"
           "      kd, ki and derivative_rolloff an AMB name frees that AMB's own gain, none the\n"
           "      shared one),\n"
           "      plies (ply kinds), lower_<unit>, upper_<unit>, initial_<unit>?, scale?\n"
           "      (units: deg for angles, mm for ply/wall thickness and sensor offset, m for\n"
           "      diameters, positions and lengths, A_m / A_s_m / A_m_s for gains, Hz for\n"
           "      roll-off, um2_A2 for the AVC effort weight)\n"
           "[objective] evaluator, sense? (minimize), scale?\n"
           "[[objective.terms]]? evaluator, weight, scale?, sense? (added to F: a tie-break)\n"
           "[[constraints]]? evaluator, min or max, scale?\n"
           "[settings]? design_torque_Nm, temperature_deviation_degF (axis), speed_rpm,\n"
           "      static_misalignment_deg, static_misalignment_offset_mm (misalignment_*),\n"
           "      damping_max_frequency_Hz, min_joint_clearance_m, min_amb_spacing_m,\n"
           "      sensitivity_speeds_rpm?, sensitivity_low_Hz, sensitivity_high_Hz,\n"
           "      sensitivity_points (peak_sensitivity), savc_speeds_rpm (axis:\n"
           "      savc_min_temperature_margin_degF)\n"
           "[settings.imbalance]? speed_rpm (axis), midspan_eccentricity_m or grade_mm_s,\n"
           "      segment_phases_deg?, uniform_speeds (max_amb_current/force_ratio)\n"
           "[settings.avc]? num_harmonics, max_balance_harmonics, truncation_tolerance,\n"
           "      estimate (standstill_plant | nominal_at_speed), refine_speeds (default\n"
           "      false: the box's speeds refined at each design's forced resonances) (avc_*\n"
           "      evaluators; the imbalance from [settings.imbalance], whose speed_rpm they do\n"
           "      not need)\n"
           "[settings.frequency_placement]? operating_speed_rpm, band_percent, band_points,\n"
           "      orders, max_frequency_Hz, max_damping_ratio (min_frequency_separation)\n"
           "[ncv]? U-joint chain: [[ncv.joints]] name, input_end/output_end {segment, x_m},\n"
           "      phase_deg, influence_v, influence_w; modes, torsion_damping_ratio,\n"
           "      load_inertia_kg_m2, load_torque_speed_exponent (robust_stability_index,\n"
           "      worst_floquet_exponent_per_s)\n"
           "[uncertainty]? speed_rpm, load_torque_Nm, misalignment_deg (axes),\n"
           "      misalignment_plane_deg, temperature_deviation_degF, refine_speeds;\n"
           "      [[uncertainty.perturbations]] parameter (a relative model parameter:\n"
           "      amb_force_constant, amb_bias_current, amb_gap, amb_rotor_mass, load_inertia,\n"
           "      torsion_damping_ratio, material_damping:<material>, ...), relative_percent\n"
           "      (axis: every model of the grid at each value)\n"
           "[floquet]? multiplier_tolerance, method\n"
           "[driver]? algorithm (cobyla | bobyqa | sbplx: derivative-free; slsqp | ipopt:\n"
           "      gradients by central differences, for smooth evaluators), max_evaluations,\n"
           "      starts, seed, initial_step, x_tolerance, f_tolerance, difference_step\n"
           "      (slsqp/ipopt, scaled units), tolerance (ipopt), scheme (direct |\n"
           "      critical_set: optimise over the grid's worst points, verify over the full\n"
           "      grid, repeat; for worst_floquet_exponent_per_s)\n"
           "[driver.critical_set]? initial_points, points_added, agreement_tolerance (in the\n"
           "      objective's unit), max_rounds, track_refined_speeds (points follow each\n"
           "      design's combination speeds), track_fraction\n"
           "[map]? x, y (variable names), count\n"
           "[pareto]? evaluator (the second criterion), sense (minimize | maximize), scale,\n"
           "      levels (in the evaluator's unit: one solve per level with the criterion at or\n"
           "      beyond it), warm_start (default true; direct scheme only), log_x, log_y\n"
           "      (pareto.png's axes)\n"
           "[pareto.verify]? evaluators (each front point's design evaluated again; a bound\n"
           "      of the level's problem on one must hold there too), savc_speeds_rpm (a finer\n"
           "      run-up envelope, as [settings]), [pareto.verify.uncertainty]\n"
           "      (a finer box, keys as [uncertainty]), [pareto.verify.floquet] (method,\n"
           "      multiplier_tolerance), [pareto.verify.avc] (max_balance_harmonics,\n"
           "      truncation_tolerance, refine_speeds), [pareto.verify.avc_time_domain] (the\n"
           "      avc_* values simulated in the time domain at the box's worst points:\n"
           "      worst_points, sample_rate_Hz, start_s, update_period_s, updates,\n"
           "      convergence_tolerance, saturation, contact; not avc_robust_convergence)\n"
           "[pareto.reference]? label, <variable name>_<unit> per variable (a design placed\n"
           "      against the front, e.g. the sequential one; verified as the points)\n"
           "[sensitivity]? parameters (torsion_damping_ratio, material_damping:<material>,\n"
           "      material_density:<material>, amb_rotor_mass, amb_rotor_polar_inertia,\n"
           "      amb_rotor_transverse_inertia, amb_sensor_offset, joint_phase:<joint>),\n"
           "      relative_step (0.1), phase_step_deg (5): every evaluator at the optimum with\n"
           "      each parameter at p -/+ h and p -/+ h/2\n"
           "[sensitivity.at]? <variable name>_<unit> per variable: the design to take it at\n"
           "      (nothing is optimised)";
  }

  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    Inputs in;
    parametric::DesignProblem& p = in.problem;
    const Table dt = root.Subtable("driveline");
    const AmbDrivelineInput d = ReadAmbDriveline(dt, AmbChains::kPerAmb);
    p.baseline.driveline = d.driveline.baseline;
    const parametric::EvaluatorRegistry registry = parametric::BuiltinEvaluators();

    // The U-joint chain and the uncertainty box of the Floquet evaluators.
    if (const auto ncv = root.OptionalSubtable("ncv")) {
      ReadNcvCouplings(*ncv, d.driveline, &p.baseline.driveline);
    }
    if (const auto u = root.OptionalSubtable("uncertainty")) {
      auto& rs = p.settings.robust;
      rs.box = ReadOperatingBox(*u, &rs.refine_speeds);
      if (u->Has("temperature_deviation_degF")) {
        const auto s = root.OptionalSubtable("settings");
        if (s && s->Has("temperature_deviation_degF")) {
          u->Fail("temperature_deviation_degF",
                  "the temperature axis is given in [settings] already: give it once");
        }
        p.settings.temperature_deviations_K = rs.box.temperature_deviations_K;
        rs.box.temperature_deviations_K = {0.0};
      }
      // Relative parameter perturbations: further model axes of the grid.
      for (const Table& t : u->TableArray("perturbations")) {
        parametric::ParameterAxis a;
        a.parameter = t.String("parameter");
        bool relative = true;
        try {
          relative = parametric::FindModelParameter(p.baseline, a.parameter).relative;
        } catch (const InputError& e) {
          t.Fail("parameter", e.what());
        }
        if (!relative) {
          t.Fail("parameter",
                 "is perturbed absolutely; a grid axis is relative (relative_percent)");
        }
        for (const parametric::ParameterAxis& b : p.settings.perturbations) {
          if (b.parameter == a.parameter) t.Fail("parameter", "this parameter is perturbed twice");
        }
        a.relative =
            t.Quantities("relative_percent", unit::kPercent, Range{-100.0, 1e6, true, false});
        for (std::size_t i = 1; i < a.relative.size(); ++i) {
          if (!(a.relative[i] > a.relative[i - 1])) {
            t.Fail("relative_percent", "the values must be ascending");
          }
        }
        p.settings.perturbations.push_back(a);
      }
    }
    if (const auto f = root.OptionalSubtable("floquet")) {
      ReadFloquetOptions(*f, &p.settings.robust.floquet);
    }

    if (const auto s = root.OptionalSubtable("settings")) {
      auto& st = p.settings;
      st.design_torque_N_m = s->Quantity("design_torque_Nm", unit::kNewtonMetre,
                                         Range::Closed(1e-3, 1e7), st.design_torque_N_m);
      if (s->Has("temperature_deviation_degF")) {
        st.temperature_deviations_K =
            ReadAxis(*s, "temperature_deviation_degF", unit::kDegFDeviation,
                     Range::Closed(-300, 300), "temperature_deviation_K")
                .values;
      }
      st.speed_rad_s = s->Quantity("speed_rpm", unit::kRpm, Range::Closed(0, 60000), 0.0);
      st.static_misalignment_angle_rad =
          s->Quantity("static_misalignment_deg", unit::kDegree, Range::Closed(-10, 10), 0.0);
      st.static_misalignment_offset_m = s->Quantity(
          "static_misalignment_offset_mm", unit::kMillimetre, Range::Closed(-100, 100), 0.0);
      st.damping_max_frequency_Hz =
          s->Quantity("damping_max_frequency_Hz", unit::kHertz, Range::Closed(1e-3, 1e6),
                      st.damping_max_frequency_Hz);
      st.placement.min_joint_clearance_m =
          s->Quantity("min_joint_clearance_m", unit::kMetre, Range::Closed(0, 100),
                      st.placement.min_joint_clearance_m);
      st.placement.min_amb_spacing_m = s->Quantity(
          "min_amb_spacing_m", unit::kMetre, Range::Closed(0, 100), st.placement.min_amb_spacing_m);
      ReadSavcSpeeds(*s, &st.savc_speeds_rad_s);
      // peak_sensitivity
      if (s->Has("sensitivity_speeds_rpm")) {
        st.sensitivity_speeds_rad_s =
            s->Quantities("sensitivity_speeds_rpm", unit::kRpm, Range::Closed(0, 60000));
      }
      st.sensitivity_low_Hz = s->Quantity("sensitivity_low_Hz", unit::kHertz,
                                          Range::Closed(1e-3, 1e6), st.sensitivity_low_Hz);
      st.sensitivity_high_Hz = s->Quantity("sensitivity_high_Hz", unit::kHertz,
                                           Range::Closed(1e-3, 1e6), st.sensitivity_high_Hz);
      if (!(st.sensitivity_high_Hz > st.sensitivity_low_Hz)) {
        s->Fail("sensitivity_high_Hz", "must be above sensitivity_low_Hz");
      }
      st.sensitivity_points =
          static_cast<int>(s->Integer("sensitivity_points", 10, 100000, st.sensitivity_points));
      // max_amb_current_ratio, max_amb_force_ratio: the sweep speeds and the imbalance.
      // The AVC evaluators use the imbalance at the box's speeds only: then speed_rpm (the
      // sweep of the two imbalance evaluators) may be left out, and a grade is referred to the
      // top box speed.
      if (const auto im = s->OptionalSubtable("imbalance")) {
        double top = 0.0;
        if (im->Has("speed_rpm")) {
          st.imbalance_sweep.speeds_rad_s =
              ReadAxis(*im, "speed_rpm", unit::kRpm, Range::Closed(0, 60000), "speed_rad_s").values;
          top = st.imbalance_sweep.speeds_rad_s.back();
        } else if (!st.robust.box.speeds_rad_s.empty()) {
          top = st.robust.box.speeds_rad_s.back();
        }
        ReadReferenceImbalance(*im, top, &st.imbalance, &st.imbalance_sweep, nullptr);
      }
      if (const auto a = s->OptionalSubtable("avc")) {
        auto& h = st.avc.harmonic;
        h.num_harmonics = static_cast<int>(a->Integer("num_harmonics", 1, 16, h.num_harmonics));
        ReadAvcTruncation(*a, &h);
        st.avc.estimate = a->Choice("estimate", {"standstill_plant", "nominal_at_speed"},
                                    "standstill_plant") == "nominal_at_speed"
                              ? robust::AvcEstimate::kNominalAtSpeed
                              : robust::AvcEstimate::kStandstillPlant;
        // The box's speeds refined at each design's forced resonances kΩ = ω_i.
        st.avc_refine_speeds = a->Boolean("refine_speeds", false);
      }
      // min_frequency_separation
      if (const auto fp = s->OptionalSubtable("frequency_placement")) {
        ReadFrequencyPlacement(*fp, &st.frequency_placement);
      }
    }

    const std::vector<Table> vars = root.TableArray("variables", 1);
    for (const Table& v : vars) {
      p.variables.push_back(ReadVariable(v));
      try {
        parametric::CheckVariables(p.baseline, p.variables, p.settings.placement);
      } catch (const InputError& e) {
        v.Fail("name", e.what());
      }
    }

    const Table obj = root.Subtable("objective");
    p.objective.evaluator = obj.Choice("evaluator", registry.Names());
    // The imbalance evaluators have no default sweep, the Floquet ones no default box or
    // chain: say where they go.
    auto needs_sweep = [&](const Table& t, const std::string& name) {
      const bool avc = name.rfind("avc_", 0) == 0;
      if (avc && p.settings.robust.box.speeds_rad_s.size() &&
          !(p.settings.robust.box.speeds_rad_s.front() > 0)) {
        t.Fail("evaluator", name +
                                " needs [uncertainty] speeds > 0 (harmonics of a standing "
                                "shaft do not exist)");
      }
      if (avc || name == "robust_stability_index" || name == "worst_floquet_exponent_per_s") {
        if (!p.baseline.driveline.ncv) {
          t.Fail("evaluator", name + " needs the driveline's U-joint chain: [ncv] with " +
                                  "[[ncv.joints]] (see studies/design/config1_floquet_pid.toml)");
        }
        if (p.settings.robust.box.speeds_rad_s.empty()) {
          t.Fail("evaluator", name + " needs the uncertainty box: [uncertainty] speed_rpm, " +
                                  "load_torque_Nm, misalignment_deg");
        }
      }
      if (name.rfind("ncv_", 0) == 0 && !p.baseline.driveline.ncv) {
        t.Fail("evaluator", name + " judges the reduced model of the driveline's U-joint " +
                                "chain: [ncv] with [[ncv.joints]]");
      }
      if ((name == "max_amb_current_ratio" || name == "max_amb_force_ratio") &&
          p.settings.imbalance_sweep.speeds_rad_s.empty()) {
        t.Fail("evaluator", name +
                                " needs [settings.imbalance] with speed_rpm (the sweep) and "
                                "the reference imbalance");
      }
    };
    needs_sweep(obj, p.objective.evaluator);
    p.objective.sense = obj.Choice("sense", {"minimize", "maximize"}, "minimize") == "maximize"
                            ? optimize::Sense::kMaximize
                            : optimize::Sense::kMinimize;
    p.objective.scale = obj.Number("scale", Range::Positive(), 1.0);
    // Further terms of the scalar objective (e.g. a small tie-break on a plateau).
    for (const Table& t : obj.TableArray("terms")) {
      parametric::DesignObjectiveTerm term;
      term.evaluator = t.Choice("evaluator", registry.Names());
      needs_sweep(t, term.evaluator);
      term.sense = t.Choice("sense", {"minimize", "maximize"}, "minimize") == "maximize"
                       ? optimize::Sense::kMaximize
                       : optimize::Sense::kMinimize;
      term.scale = t.Number("scale", Range::Positive(), 1.0);
      term.weight = t.Number("weight", Range::Closed(0, 1e6));
      p.objective_terms.push_back(term);
    }
    for (const Table& c : root.TableArray("constraints")) {
      parametric::DesignConstraint dc;
      dc.evaluator = c.Choice("evaluator", registry.Names());
      needs_sweep(c, dc.evaluator);
      const bool has_min = c.Has("min"), has_max = c.Has("max");
      if (has_min == has_max) c.Fail("min", "give exactly one of min or max");
      dc.type = has_min ? optimize::Bound::kGreaterEqual : optimize::Bound::kLessEqual;
      dc.bound = c.Number(has_min ? "min" : "max", Range::Any());
      dc.scale = c.Number("scale", Range::Positive(), 1.0);
      p.constraints.push_back(dc);
    }

    if (const auto dr = root.OptionalSubtable("driver")) {
      const std::string a =
          dr->Choice("algorithm", {"cobyla", "bobyqa", "sbplx", "slsqp", "ipopt"}, "cobyla");
      in.algorithm = a == "bobyqa"  ? optimize::NloptAlgorithm::kBobyqa
                     : a == "sbplx" ? optimize::NloptAlgorithm::kSbplx
                     : a == "slsqp" ? optimize::NloptAlgorithm::kSlsqp
                                    : optimize::NloptAlgorithm::kCobyla;
      // Ipopt (interior point, limited-memory Hessian) for smooth problems; its starts run one
      // after another (Ipopt 3.11 is not thread-safe), the finite differences in parallel.
      if (a == "ipopt") in.driver = optimize::Driver::kIpopt;
      const bool gradients = a == "slsqp" || a == "ipopt";
      if (!gradients && dr->Has("difference_step")) {
        dr->Fail("difference_step", "applies to the gradient-based drivers (slsqp, ipopt) only");
      }
      in.difference_step = dr->Number("difference_step", Range::Closed(1e-10, 0.1), 1e-6);
      if (a != "ipopt" && dr->Has("tolerance")) {
        dr->Fail("tolerance",
                 "applies to algorithm = \"ipopt\" only (the others stop on "
                 "x_tolerance and f_tolerance)");
      }
      in.ipopt_tolerance = dr->Number("tolerance", Range::Closed(1e-14, 1), 1e-8);
      in.max_evaluations = static_cast<int>(dr->Integer("max_evaluations", 1, 1000000, 200));
      in.starts = static_cast<int>(dr->Integer("starts", 1, 10000, 1));
      in.seed = static_cast<std::uint64_t>(dr->Integer("seed", 0, 1LL << 62, 1));
      in.initial_step = dr->Number("initial_step", Range::Closed(1e-6, 1), 0.1);
      in.x_tolerance = dr->Number("x_tolerance", Range::Closed(0, 1), 1e-6);
      in.f_tolerance = dr->Number("f_tolerance", Range::Closed(0, 1), 1e-8);
      // The robust (min-max) scheme for objectives that are a worst over the grid.
      in.critical_set =
          dr->Choice("scheme", {"direct", "critical_set"}, "direct") == "critical_set";
      if (const auto cs = dr->OptionalSubtable("critical_set")) {
        if (!in.critical_set) cs->Fail("initial_points", "applies to scheme = \"critical_set\"");
        parametric::ActiveSetOptions& as = in.active_set;
        as.initial_points = static_cast<int>(cs->Integer("initial_points", 1, 10000, 8));
        as.points_added = static_cast<int>(cs->Integer("points_added", 1, 10000, 4));
        as.agreement_tolerance = cs->Number("agreement_tolerance", Range::Closed(0, 1e6), 1e-3);
        as.max_rounds = static_cast<int>(cs->Integer("max_rounds", 1, 100, 4));
        // Critical points that follow each design's own combination speeds (the zones move with
        // the gains and the AMB positions; RobustStabilitySettings::track_critical_points).
        parametric::RobustStabilitySettings& rs = p.settings.robust;
        if (cs->Boolean("track_refined_speeds", false)) {
          if (!rs.refine_speeds || rs.box.speeds_rad_s.empty()) {
            cs->Fail("track_refined_speeds",
                     "needs [uncertainty] with refine_speeds = true (the points follow the "
                     "refined speeds)");
          }
          rs.track_critical_points = true;
          rs.track_fraction =
              cs->Number("track_fraction", Range::Closed(1e-6, 0.5), rs.track_fraction);
        } else if (cs->Has("track_fraction")) {
          cs->Fail("track_fraction", "applies with track_refined_speeds = true");
        }
      }
      if (in.critical_set) {
        try {
          parametric::CheckRobustDesignProblem(p, registry);
        } catch (const InputError& e) {
          dr->Fail("scheme", e.what());
        }
      }
    }
    if (const auto m = root.OptionalSubtable("map")) {
      std::vector<std::string> names;
      for (const auto& v : p.variables) names.push_back(v.name);
      const std::string x = m->Choice("x", names), y = m->Choice("y", names);
      if (x == y) m->Fail("y", "the map needs two different variables");
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (names[k] == x) in.map_x = k;
        if (names[k] == y) in.map_y = k;
      }
      for (std::size_t k : {in.map_x, in.map_y}) {
        if (p.variables[k].kind == VariableKind::kPlyCount) {
          m->Fail(k == in.map_x ? "x" : "y", "a ply count is not a map axis (it is discrete)");
        }
      }
      in.map_count = static_cast<int>(m->Integer("count", 2, 200, 9));
      in.map = true;
    }
    if (const auto pt = root.OptionalSubtable("pareto")) {
      parametric::ParetoOptions& po = in.pareto_options;
      po.second.evaluator = pt->String("evaluator");
      if (registry.Find(po.second.evaluator) == nullptr) {
        try {
          registry.Get(po.second.evaluator);
        } catch (const InputError& e) {
          pt->Fail("evaluator", e.what());
        }
      }
      if (po.second.evaluator == p.objective.evaluator) {
        pt->Fail("evaluator", "the second criterion must differ from the objective's evaluator");
      }
      if (in.critical_set) {
        pt->Fail("evaluator",
                 "a Pareto front runs the direct scheme: drop [driver] scheme = \"critical_set\"");
      }
      po.second.sense = pt->Choice("sense", {"minimize", "maximize"}, "minimize") == "maximize"
                            ? optimize::Sense::kMaximize
                            : optimize::Sense::kMinimize;
      po.second.scale = pt->Number("scale", Range::Positive(), 1.0);
      po.levels = pt->Numbers("levels", Range::Closed(-1e300, 1e300), 1, 1000);
      po.warm_start = pt->Boolean("warm_start", true);
      in.pareto_logx = pt->Boolean("log_x", false);
      in.pareto_logy = pt->Boolean("log_y", false);
      // [pareto.verify]: evaluators again at every point's design under their own settings (the
      // problem's, with a finer box, another Floquet integrator, a tighter truncation).
      if (const auto vt = pt->OptionalSubtable("verify")) {
        parametric::ParetoVerification v;
        v.evaluators = vt->Strings("evaluators", registry.Names(), 1, 100);
        v.settings = p.settings;
        if (const auto u = vt->OptionalSubtable("uncertainty")) {
          if (p.settings.robust.box.speeds_rad_s.empty()) {
            u->Fail("speed_rpm", "the problem has no [uncertainty] box to verify on a finer one");
          }
          if (u->Has("temperature_deviation_degF")) {
            u->Fail("temperature_deviation_degF",
                    "the verification keeps the problem's temperature axis");
          }
          v.settings.robust.box = ReadOperatingBox(*u, &v.settings.robust.refine_speeds);
        }
        if (const auto f = vt->OptionalSubtable("floquet")) {
          ReadFloquetOptions(*f, &v.settings.robust.floquet);
        }
        if (const auto a = vt->OptionalSubtable("avc")) {
          ReadAvcTruncation(*a, &v.settings.avc.harmonic);
          v.settings.avc_refine_speeds = a->Boolean("refine_speeds", v.settings.avc_refine_speeds);
        }
        ReadSavcSpeeds(*vt, &v.settings.savc_speeds_rad_s);  // a finer or wider envelope
        // The avc_* evaluators in the time domain at the box's worst points (the sampled MHAVC
        // simulated from the PID orbit; parametric::AvcTimeDomainSettings).
        if (const auto a = vt->OptionalSubtable("avc_time_domain")) {
          parametric::AvcTimeDomainSettings& td = v.settings.avc_time_domain;
          td.enabled = true;
          td.worst_points = static_cast<int>(a->Integer("worst_points", 1, 1000, td.worst_points));
          td.sample_rate_Hz = a->Quantity("sample_rate_Hz", unit::kHertz,
                                          Range{0, 1e6, true, false}, td.sample_rate_Hz);
          td.start_s = a->Quantity("start_s", unit::kSecond, Range::Closed(0, 1e4), td.start_s);
          td.update_period_s = a->Quantity("update_period_s", unit::kSecond,
                                           Range{0, 1e4, true, false}, td.update_period_s);
          td.updates = static_cast<int>(a->Integer("updates", 2, 100000, td.updates));
          td.convergence_tolerance = a->Number("convergence_tolerance", Range{0, 1, true, false},
                                               td.convergence_tolerance);
          td.saturation = a->Boolean("saturation", td.saturation);
          td.contact = a->Boolean("contact", td.contact);
          if (td.update_period_s * td.sample_rate_Hz < 2) {
            a->Fail("update_period_s", "an update period must hold at least 2 samples");
          }
          for (const std::string& name : v.evaluators) {
            if (name == "avc_robust_convergence") {
              vt->Fail("evaluators",
                       "avc_robust_convergence is not simulated under [pareto.verify."
                       "avc_time_domain] (sigma is a property of the update map): verify it "
                       "in another study, or drop it here");
            }
          }
        }
        for (const std::string& name : v.evaluators) {
          if ((name.rfind("avc_", 0) == 0 || name == "robust_stability_index" ||
               name == "worst_floquet_exponent_per_s") &&
              v.settings.robust.box.speeds_rad_s.empty()) {
            vt->Fail("evaluators", name + " needs the uncertainty box: [uncertainty] speed_rpm, " +
                                       "load_torque_Nm, misalignment_deg");
          }
        }
        po.verify = v;
      }
      // [pareto.reference]: a design placed against the front (e.g. the sequential design),
      // every variable's value in its file unit (<name>_<unit>, as the variable's bounds).
      if (const auto rt = pt->OptionalSubtable("reference")) {
        parametric::ParetoReference r;
        r.label = rt->String("label", "reference");
        r.values = ReadDesignPoint(*rt, p.variables);
        po.references.push_back(r);
      }
      in.pareto = true;
    }
    if (const auto st = root.OptionalSubtable("sensitivity")) {
      in.sensitivity = true;
      in.sensitivity_parameters = st->Strings("parameters", {}, 1, 100);
      auto& so = in.sensitivity_options;
      so.relative_step = st->Number("relative_step", Range::Closed(1e-6, 0.9), so.relative_step);
      so.absolute_step =
          st->Quantity("phase_step_deg", unit::kDegree, Range::Closed(1e-6, 90), 5.0);
      if (const auto at = st->OptionalSubtable("at")) {
        if (in.pareto || in.critical_set || in.map) {
          at->Fail("name",
                   "[sensitivity.at] evaluates one given design: drop [pareto], [map] and "
                   "scheme = \"critical_set\"");
        }
        in.sensitivity_at = ReadDesignPoint(*at, p.variables);
      } else if (in.pareto || in.critical_set) {
        st->Fail("parameters",
                 "the sensitivity is taken at the direct scheme's optimum or at [sensitivity.at]");
      }
      // Every parameter must exist on the baseline (the variables do not add or remove any).
      for (const std::string& n : in.sensitivity_parameters) {
        try {
          parametric::FindModelParameter(p.baseline, n);
        } catch (const InputError& e) {
          st->Fail("parameters", e.what());
        }
      }
    }
    try {
      p.Check(registry);
    } catch (const InputError& e) {
      root.Fail("objective", e.what());
    }
    return std::make_unique<DesignOptimizationStudy>(std::move(in));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeDesignOptimizationStudyKind() {
  return std::make_unique<DesignOptimizationKind>();
}

}  // namespace design::study
