#include "design/study/result_json.h"

#include <cmath>

#include "design/core/units.h"

namespace design::study {

namespace {
constexpr double kRadSToRpm = 60.0 / (2 * units::kPi);
constexpr double kRadToDeg = 180.0 / units::kPi;
}  // namespace

nlohmann::json ToJson(const optimize::ConstraintReport& c) {
  return {{"name", c.name},
          {"value", c.value},
          {"normalised", c.normalised},
          {"active", c.active},
          {"violated", c.violated}};
}

nlohmann::json ToJson(const std::vector<optimize::ConstraintReport>& constraints) {
  nlohmann::json j = nlohmann::json::array();
  for (const optimize::ConstraintReport& c : constraints) j.push_back(ToJson(c));
  return j;
}

nlohmann::json ToJson(const optimize::StartResult& s) {
  nlohmann::json active = nlohmann::json::array(), violated = nlohmann::json::array();
  for (const optimize::ConstraintReport& c : s.constraints) {
    if (c.active) active.push_back(c.name);
    if (c.violated) violated.push_back(c.name);
  }
  return {{"start", s.start},
          {"combination", s.combination},
          {"status", optimize::ToString(s.status)},
          {"message", s.message},
          {"objective_F", s.best_objective},
          {"feasible", s.feasible},
          {"evaluations", s.evaluations},
          {"requests", s.requests},
          {"wall_seconds", s.wall_seconds},
          {"active_constraints", active},
          {"violated_constraints", violated}};
}

nlohmann::json StartsJson(const optimize::OptimizeResult& r) {
  nlohmann::json j = nlohmann::json::array();
  for (const optimize::StartResult& s : r.starts) j.push_back(ToJson(s));
  return j;
}

nlohmann::json ToJson(const std::vector<parametric::NamedValue>& values) {
  nlohmann::json j = nlohmann::json::object();
  for (const parametric::NamedValue& v : values) {
    j[v.name] = {{"value", v.value.ok ? nlohmann::json(v.value.value) : nlohmann::json(nullptr)},
                 {"unit", v.unit},
                 {"ok", v.value.ok},
                 {"where", v.value.message}};
  }
  return j;
}

nlohmann::json ToJson(const std::vector<parametric::VerifiedValue>& values) {
  nlohmann::json j = nlohmann::json::object();
  auto number = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  for (const parametric::VerifiedValue& v : values) {
    const parametric::EvaluatorValue& e = v.value.value;
    j[v.value.name] = {{"value", e.ok ? number(e.value) : nlohmann::json(nullptr)},
                       {"unit", v.value.unit},
                       {"ok", e.ok},
                       {"where", e.message},
                       {"front_value", number(v.front)},
                       {"bound", v.bounded ? number(v.bound) : nlohmann::json(nullptr)},
                       {"met", v.met}};
  }
  return j;
}

nlohmann::json ToJson(const robust::DrivelineOperatingPoint& p) {
  return {{"speed_rpm", p.speed_rad_s * kRadSToRpm},
          {"load_torque_N_m", p.load_torque_N_m},
          {"misalignment_deg", std::hypot(p.misalignment_v_rad, p.misalignment_w_rad) * kRadToDeg},
          {"temperature_deviation_degF", p.temperature_deviation_K * 9.0 / 5.0}};
}

nlohmann::json ToJson(const parametric::GridPoint& p) {
  return {{"speed_rpm", p.speed_rad_s * kRadSToRpm},
          {"case", p.case_index},
          {"model_index", p.model_index}};
}

}  // namespace design::study
