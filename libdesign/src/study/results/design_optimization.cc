#include "design/study/results/design_optimization.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "design/parametric/design_variables.h"
#include "design/study/result_json.h"

namespace design::study {

namespace {
std::string Format(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

nlohmann::json ToJson(const DesignOptimizationStudyResults::Optimisation& o) {
  nlohmann::json j;
  j["driver"] = o.driver == optimize::Driver::kIpopt
                    ? std::string("Ipopt (central differences, step ") +
                          std::to_string(o.difference_step) + " scaled)"
                    : std::string("NLopt ") + optimize::ToString(o.algorithm);
  j["status"] = optimize::ToString(o.result.status);
  j["message"] = o.result.message;
  j["feasible"] = o.result.feasible;
  j["evaluations"] = o.evaluations;
  j["replayed"] = o.replayed;
  nlohmann::json vars = nlohmann::json::array();
  for (const DesignOptimizationStudyResults::Variable& var : o.variables) {
    const parametric::DesignVariable& v = var.variable;
    nlohmann::json vj = {{"name", v.name},
                         {"kind", parametric::ToString(v.kind)},
                         {"unit", parametric::Unit(v.kind)},
                         {"lower", v.lower},
                         {"upper", v.upper},
                         {"baseline", var.baseline}};
    if (var.optimum) {
      vj["optimum"] = *var.optimum;
      vj["at_bound"] = var.at_bound;
    }
    vars.push_back(vj);
  }
  j["variables"] = vars;
  if (o.torsion_floor_per_s) j["torsion_floor_per_s"] = *o.torsion_floor_per_s;
  if (o.bending_damping_floor) {
    const robust::BendingDampingFloor& f = *o.bending_damping_floor;
    j["bending_damping_floor"] = {
        {"frequency_Hz", f.frequency_hz},
        {"damping_ratio", f.damping_ratio},
        {"gain_scale", f.gain_scale},
        {"scaled_gains_damping_ratio_range", {f.scaled_min_ratio, f.scaled_max_ratio}},
        {"at_floor", f.AtFloor()}};
  }
  j["baseline"] = study::ToJson(o.baseline);
  j["optimum"] = study::ToJson(o.optimum);
  j["constraints"] = study::ToJson(o.result.constraints);
  j["starts"] = StartsJson(o.result);
  j["wall_seconds"] = o.wall_seconds;
  return j;
}

nlohmann::json ToJson(const DesignOptimizationStudyResults::CriticalSet& c) {
  const parametric::RobustDesignResult& r = c.result;
  nlohmann::json rounds = nlohmann::json::array();
  for (std::size_t i = 0; i < r.rounds.size(); ++i) {
    const parametric::RobustRound& rr = r.rounds[i];
    rounds.push_back(
        {{"round", rr.round},
         {"critical_points", rr.critical_points},
         {"status", optimize::ToString(rr.result.status)},
         {"feasible", rr.result.feasible},
         {"x", rr.x},
         {"critical_set_worst", rr.set_worst},
         {"full_grid_worst", rr.verification.worst},
         {"full_grid_points", rr.verification.points.size()},
         {"evaluations", rr.result.evaluations},
         {"replayed", rr.result.replayed},
         {"optimise_seconds", rr.result.wall_seconds},
         {"starts", StartsJson(rr.result)},
         {"history", i < c.round_histories.size() ? c.round_histories[i] : std::string()}});
  }
  nlohmann::json set = nlohmann::json::array();
  for (const parametric::GridPoint& q : r.final_set) set.push_back(study::ToJson(q));
  nlohmann::json j = {
      {"status", parametric::ToString(r.status)},
      {"message", r.message},
      {"agreed", r.status == parametric::RobustDesignResult::Status::kAgreed},
      {"agreement_tolerance", c.agreement_tolerance},
      {"verifications", r.verifications},
      {"start_full_grid_worst", r.start.worst},
      {"best_round", r.best() ? nlohmann::json(r.best()->round) : nlohmann::json(nullptr)},
      {"rounds", rounds},
      {"final_set", set}};
  if (c.track_fraction) {
    j["tracked_critical_points"] =
        "each evaluation moves the critical points off the base speeds to the design's own "
        "nearest combination speed within " +
        Format(*c.track_fraction) + " (relative)";
  }
  return j;
}

nlohmann::json ToJson(const DesignOptimizationStudyResults::Pareto& p) {
  const parametric::ParetoFront& f = p.front;
  nlohmann::json levels = nlohmann::json::array();
  for (const parametric::ParetoPoint& q : f.points) {
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t k = 0; k < p.variables.size(); ++k) {
      values[p.variables[k]] = k < q.solution.best_values.size()
                                   ? q.solution.best_values[k]
                                   : std::numeric_limits<double>::quiet_NaN();
    }
    nlohmann::json level = {{"level", q.level},
                            {"objective", q.objective},
                            {"second", q.second},
                            {"feasible", q.feasible},
                            {"dominated", q.dominated},
                            {"status", optimize::ToString(q.solution.result.status)},
                            {"evaluations", q.solution.result.evaluations},
                            {"replayed", q.solution.result.replayed},
                            {"variables", values}};
    if (p.verify_evaluators) {
      level["verified"] = q.verified;
      level["verification"] = study::ToJson(q.verification);
    }
    levels.push_back(level);
  }
  nlohmann::json j = {{"objective", p.objective},
                      {"second", p.second},
                      {"second_sense", p.second_maximized ? "maximize" : "minimize"},
                      {"levels", levels},
                      {"evaluations", f.evaluations},
                      {"replayed", f.replayed}};
  if (p.verify_evaluators) {
    j["verify"] = {{"evaluators", *p.verify_evaluators},
                   {"unverified_levels", p.unverified_levels}};
  }
  if (!f.references.empty()) {
    nlohmann::json refs = nlohmann::json::array();
    for (const parametric::ParetoReferencePoint& r : f.references) {
      nlohmann::json values = nlohmann::json::object();
      for (std::size_t k = 0; k < p.variables.size(); ++k) {
        values[p.variables[k]] = r.reference.values[k];
      }
      nlohmann::json e = {{"label", r.reference.label},
                          {"variables", values},
                          {"objective", r.objective},
                          {"second", r.second},
                          {"values", study::ToJson(r.values)}};
      if (p.verify_evaluators) {
        e["verified"] = r.verified;
        e["verification"] = study::ToJson(r.verification);
      }
      refs.push_back(e);
    }
    j["references"] = refs;
  }
  return j;
}

nlohmann::json ToJson(const DesignOptimizationStudyResults::Sensitivity& s) {
  auto num = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  nlohmann::json params = nlohmann::json::array();
  for (const parametric::ParameterSensitivity& q : s.result.parameters) {
    nlohmann::json values = nlohmann::json::object();
    for (const parametric::SensitivityValue& v : q.values) {
      values[v.evaluator] = {{"nominal", num(v.nominal)},
                             {"minus", num(v.minus)},
                             {"plus", num(v.plus)},
                             {"derivative", num(v.derivative)},
                             {"derivative_half_step", num(v.derivative_half)},
                             {"step_agreement", num(v.step_agreement)},
                             {"elasticity", num(v.elasticity)}};
      if (v.constrained) {
        values[v.evaluator]["met"] = {
            {"nominal", v.met_nominal}, {"minus", v.met_minus}, {"plus", v.met_plus}};
      }
    }
    params.push_back({{"name", q.parameter.name},
                      {"unit", q.parameter.unit},
                      {"nominal", q.parameter.nominal},
                      {"step", q.step},
                      {"relative", q.parameter.relative},
                      {"values", values}});
  }
  return {{"at", s.at},
          {"evaluators", s.evaluators},
          {"nominal", study::ToJson(s.result.nominal)},
          {"parameters", params},
          {"relative_step", s.relative_step},
          {"absolute_step", s.absolute_step},
          {"designs_evaluated", s.result.evaluations}};
}
}  // namespace

nlohmann::json ToJson(const DesignOptimizationStudyResults& r) {
  nlohmann::json j = nlohmann::json::object();
  if (r.sensitivity_design) {
    nlohmann::json at = nlohmann::json::object();
    for (const auto& [name, value] : *r.sensitivity_design) at[name] = value;
    j["sensitivity_design"] = at;
  }
  if (r.optimisation) j.update(ToJson(*r.optimisation));
  if (r.critical_set) j["critical_set"] = ToJson(*r.critical_set);
  if (r.pareto) {
    j["baseline"] = study::ToJson(r.pareto->baseline);
    j["pareto"] = ToJson(*r.pareto);
  }
  if (r.sensitivity) j["sensitivity"] = ToJson(*r.sensitivity);
  return j;
}

}  // namespace design::study
