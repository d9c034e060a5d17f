#include "design/study/results/pid_optimization.h"

#include <cmath>
#include <sstream>

#include "design/core/units.h"
#include "design/study/result_json.h"

namespace design::study {

namespace {
constexpr double kRadSToRpm = 60.0 / (2 * units::kPi);

std::string Format(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

nlohmann::json PositionsJson(const std::vector<std::pair<std::string, double>>& positions) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, x_m] : positions) j[name] = x_m;
  return j;
}

nlohmann::json ToJson(const PidOptimizationStudyResults::Method& m) {
  nlohmann::json j = {
      {"driver", std::string("NLopt ") + optimize::ToString(m.algorithm)},
      {"why",
       "the worst exponent over operating points is a max (kinked where the worst point "
       "changes) and the sensitivity peak and mode set change discretely: a derivative-free "
       "driver with native inequality constraints (COBYLA), from several Latin-hypercube "
       "starts for globality, takes the true max"},
      {"objective", "F = worst_exponent / " + std::to_string(m.exponent_scale_per_s) + " 1/s + " +
                        std::to_string(m.tie_break_weight) +
                        " * peak_sensitivity (the tie-break on the torsion plateau)"},
      {"scheme",
       "active set: optimise over the critical set, verify over the full box, add the "
       "full box's worst points, until they agree within the agreement tolerance"},
      {"starts", m.starts},
      {"max_evaluations_per_start", m.max_evaluations_per_start},
      {"agreement_tolerance_per_s", m.agreement_tolerance_per_s}};
  if (m.track_fraction) {
    j["tracked_critical_points"] =
        "each evaluation moves the critical points to the design's own nearest combination "
        "speed within " +
        Format(*m.track_fraction) + " (relative)";
  }
  return j;
}

nlohmann::json ToJson(const PidOptimizationStudyResults::Round& r) {
  const parametric::RobustRound& rr = r.round;
  nlohmann::json j = {{"round", rr.round},
                      {"critical_points", rr.critical_points},
                      {"status", optimize::ToString(rr.result.status)},
                      {"message", rr.result.message},
                      {"kp_A_m", rr.x[0]},
                      {"kd_A_s_m", rr.x[1]},
                      {"objective_F", rr.result.best_objective},
                      {"feasible", rr.result.feasible},
                      {"critical_set_worst_exponent_per_s", rr.set_worst},
                      {"full_box_worst_exponent_per_s", r.full_box_worst_exponent_per_s},
                      {"full_box_S", r.full_box_S},
                      {"evaluations", rr.result.evaluations},
                      {"replayed", rr.result.replayed},
                      {"optimise_seconds", rr.result.wall_seconds},
                      {"starts", StartsJson(rr.result)},
                      {"history", r.history}};
  if (r.ki_free) j["ki_A_m_s"] = rr.x[2];
  if (!r.amb_positions_m.empty()) j["amb_positions_m"] = PositionsJson(r.amb_positions_m);
  return j;
}

nlohmann::json ToJson(const PidOptimizationStudyResults::Design& d) {
  const robust::BendingDampingFloor& f = d.bending_damping_floor;
  nlohmann::json bending = nullptr;
  if (f.found) {
    bending = {{"frequency_Hz", f.frequency_hz},
               {"damping_ratio", f.damping_ratio},
               {"gain_scale", f.gain_scale},
               {"scaled_gains_damping_ratio_range", {f.scaled_min_ratio, f.scaled_max_ratio}},
               {"at_floor", f.AtFloor()}};
  }
  nlohmann::json refined = nullptr;
  if (d.peak_sensitivity_refined) {
    const control::RefinedSensitivityPeak& p = d.peak_sensitivity_refined->peak;
    refined = {{"value", p.magnitude},
               {"frequency_Hz", p.omega_rad_s / (2 * units::kPi)},
               {"speed_rad_s", d.peak_sensitivity_refined->speed_rad_s},
               {"axis", p.axis},
               {"iso_14839_zone",
                std::string(1, control::IsoZoneLetter(control::IsoSensitivityZone(p.magnitude)))},
               {"at_grid_end", p.at_grid_end}};
  }
  const PidOptimizationStudyResults::FullBox& fb = d.full_box;
  nlohmann::json j = {
      {"kp_A_m", d.kp_A_m},
      {"kd_A_s_m", d.kd_A_s_m},
      {"ki_A_m_s", d.ki_A_m_s},
      {"torsion_floor_per_s", d.torsion_floor_per_s},
      {"bending_damping_floor", bending},
      {"full_box",
       {{"points", fb.points},
        {"unstable_points", fb.unstable_points},
        {"robust_stability_index_S", fb.robust_stability_index_S},
        {"worst_exponent_per_s", fb.worst_exponent_per_s},
        {"worst_point", study::ToJson(fb.worst_point)}}},
      {"critical_set",
       {{"worst_exponent_per_s", d.critical_set_worst_exponent_per_s},
        {"objective_F", d.objective_F}}},
      {"peak_sensitivity", d.peak_sensitivity},
      {"peak_sensitivity_refined", refined},
      {"iso_14839_zone",
       std::string(1, control::IsoZoneLetter(control::IsoSensitivityZone(d.peak_sensitivity)))},
      {"min_bending_damping_ratio", d.min_bending_damping_ratio},
      {"kp_over_levitation_limit", d.kp_over_levitation_limit}};
  if (d.placement) {
    j["amb_positions_m"] = PositionsJson(d.placement->amb_positions_m);
    j["levitation_limit_kp_A_m"] = d.placement->levitation_limit_kp_A_m;
  }
  if (d.imbalance) {
    nlohmann::json ambs = nlohmann::json::array();
    for (const PidOptimizationStudyResults::ImbalanceAmb& a : d.imbalance->ambs) {
      const control::AmbPeak& p = a.peak;
      ambs.push_back({{"name", a.name},
                      {"peak_current_A", p.peak_current_A},
                      {"peak_current_speed_rpm", p.current_speed_rad_s * kRadSToRpm},
                      {"current_limit_A", p.current_limit_A},
                      {"current_ratio", p.current_ratio},
                      {"peak_force_N", p.peak_force_N},
                      {"peak_force_speed_rpm", p.force_speed_rad_s * kRadSToRpm},
                      {"force_limit_N", p.force_limit_N},
                      {"force_ratio", p.force_ratio}});
    }
    j["imbalance"] = {{"nominal_loop_stable", d.imbalance->nominal_loop_stable},
                      {"max_current_ratio", d.imbalance->max_current_ratio},
                      {"max_force_ratio", d.imbalance->max_force_ratio},
                      {"speeds", d.imbalance->speeds},
                      {"ambs", ambs}};
  }
  if (d.frequency_placement) {
    const control::FrequencyPlacementResult& p = d.frequency_placement->result;
    nlohmann::json& fp = j["frequency_placement"];
    fp = {{"min_separation", d.frequency_placement->min_separation},
          {"modes_considered", p.modes_considered},
          {"max_frequency_Hz", p.max_frequency_hz},
          {"message", p.message}};
    if (!std::isinf(p.min_separation)) {
      fp["mode_frequency_Hz"] = p.worst.mode_frequency_hz;
      fp["mode_damping_ratio"] = p.worst.damping_ratio;
      fp["order"] = p.worst.order;
      fp["speed_rpm"] = p.worst.speed_rad_s * kRadSToRpm;
      fp["crossing_in_band"] = p.worst.crossing;
    }
  }
  if (d.optimum) {
    j["constraints"] = study::ToJson(d.optimum->constraints);
    j["status"] = optimize::ToString(d.optimum->status);
  }
  return j;
}
}  // namespace

nlohmann::json ToJson(const PidOptimizationStudyResults& r) {
  nlohmann::json j;
  j["model"] = {{"modes", r.modes}, {"closed_loop_states", r.closed_loop_states}};
  j["levitation_limit_kp_A_m"] = r.levitation_limit_kp_A_m;
  j["method"] = ToJson(r.method);
  j["optimised_round"] = r.optimised_round;
  nlohmann::json rounds = nlohmann::json::array();
  for (const PidOptimizationStudyResults::Round& round : r.rounds) rounds.push_back(ToJson(round));
  j["rounds"] = rounds;
  j["full_box_verifications"] = r.full_box_verifications;
  j["verification_agreed"] = r.verification_agreed;
  j["evaluations"] = r.evaluations;
  j["replayed"] = r.replayed;
  nlohmann::json set = nlohmann::json::array();
  for (const PidOptimizationStudyResults::CriticalSetPoint& p : r.critical_set) {
    nlohmann::json pj = ToJson(p.point);
    pj["speed_rad_s"] = p.speed_rad_s;
    pj["case"] = p.case_index;
    set.push_back(pj);
  }
  j["critical_set"] = set;
  j["thesis_design"] = ToJson(r.thesis_design);
  j["optimised_design"] = ToJson(r.optimised_design);
  if (r.optimised_gains_at_baseline_positions) {
    j["optimised_gains_at_baseline_positions"] = ToJson(*r.optimised_gains_at_baseline_positions);
  }
  if (r.gain_map) {
    const PidOptimizationStudyResults::GainMap& m = *r.gain_map;
    j["gain_map"] = {{"over", m.full_box ? "full_box" : "critical_set"},
                     {"verdict_only", m.verdict_only},
                     {"designs", m.designs},
                     {"stable_designs", m.stable_designs},
                     {"stable_feasible_designs", m.stable_feasible_designs},
                     {"table", m.table}};
  }
  j["wall_seconds"] = r.wall_seconds;
  return j;
}

}  // namespace design::study
