#pragma once
// The results.json form of the library's result types that several study kinds report, written
// once here so that every kind reports them alike: an optimiser's constraints and starts, the
// named evaluator values of a design, and operating or grid points (in the study files' units:
// RPM, degrees, °F).

#include <nlohmann/json.hpp>
#include <vector>

#include "design/optimize/optimize.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/pareto.h"
#include "design/robust/ncv_amb_driveline.h"

namespace design::study {

/// {name, value, normalised, active, violated}.
nlohmann::json ToJson(const optimize::ConstraintReport& c);
/// One object per constraint, in order.
nlohmann::json ToJson(const std::vector<optimize::ConstraintReport>& constraints);
/// One start: {start, combination, status, message, objective_F, feasible, evaluations,
/// requests, wall_seconds, active_constraints, violated_constraints} (the constraints at the
/// start's own best point, by name).
nlohmann::json ToJson(const optimize::StartResult& s);
/// Every start of a run, in order.
nlohmann::json StartsJson(const optimize::OptimizeResult& r);
/// Named evaluator values by name: {value (null when it failed), unit, ok, where}.
nlohmann::json ToJson(const std::vector<parametric::NamedValue>& values);
/// A front point's verification by evaluator name: {value (null when it failed), unit, ok,
/// where, front_value, bound (null when unbounded), met}.
nlohmann::json ToJson(const std::vector<parametric::VerifiedValue>& values);
/// {speed_rpm, load_torque_N_m, misalignment_deg, temperature_deviation_degF}.
nlohmann::json ToJson(const robust::DrivelineOperatingPoint& p);
/// {speed_rpm, case, model_index}: a point of a design's uncertainty grid.
nlohmann::json ToJson(const parametric::GridPoint& p);

}  // namespace design::study
