#include "design/study/results/amb_ncv_robust.h"

#include "design/core/units.h"
#include "design/study/result_json.h"

namespace design::study {

nlohmann::json ToJson(const AmbNcvRobustStudyResults& r) {
  using units::kPi;
  nlohmann::json j;
  j["model"] = {{"fe_dofs", r.fe_dofs},
                {"modes", r.modes},
                {"highest_retained_frequency_Hz", r.highest_retained_frequency_rad_s / (2 * kPi)},
                {"first_truncated_frequency_Hz", r.first_truncated_frequency_rad_s / (2 * kPi)},
                {"closed_loop_states", r.closed_loop_states}};
  nlohmann::json modes = nlohmann::json::array();
  for (const robust::NominalMode& m : r.table_4_6) {
    modes.push_back(
        {{"kind", m.kind}, {"frequency_Hz", m.frequency_hz}, {"damping_ratio", m.damping_ratio}});
  }
  j["table_4_6"] = modes;
  j["levitation_limit_kp_A_m"] = r.levitation_limit_kp_A_m;
  j["design_point"] = {{"kp_A_m", r.design_pid.kp_A_m},
                       {"kd_A_s_m", r.design_pid.kd_A_s_m},
                       {"ki_A_m_s", r.design_pid.ki_A_m_s},
                       {"points", r.design_points},
                       {"unstable_points", r.design_stability.unstable_count},
                       {"robust_stability_index_S", r.design_stability.index},
                       {"worst_exponent_per_s", r.design_stability.worst_exponent_per_s},
                       {"worst_point", ToJson(r.design_worst_point)}};
  if (r.variants) {
    nlohmann::json list = nlohmann::json::array();
    for (const AmbNcvVariantResult& v : *r.variants) {
      list.push_back({{"variant", v.label},
                      {"modes", v.modes},
                      {"sensor_offset_mm", v.sensor_offset_m * 1e3},
                      {"highest_retained_frequency_Hz", v.highest_retained_frequency_Hz},
                      {"levitation_limit_kp_A_m", v.levitation_limit_kp_A_m},
                      {"robust_stability_index_S", v.stability.index},
                      {"unstable_points", v.stability.unstable_count},
                      {"worst_exponent_per_s", v.stability.worst_exponent_per_s},
                      {"worst_point", ToJson(v.worst_point)}});
    }
    j["variants"] = list;
  }
  if (r.gain_map) {
    const AmbNcvGainMapRegion& g = *r.gain_map;
    nlohmann::json region = {{"designs", g.designs}, {"robust_designs", g.robust_designs}};
    if (g.robust_designs > 0) {
      region["kp_A_m"] = {g.kp_A_m.first, g.kp_A_m.second};
      region["kd_A_s_m"] = {g.kd_A_s_m.first, g.kd_A_s_m.second};
    }
    j["gain_map"] = region;
  }
  if (r.robust_region) {
    nlohmann::json rows = nlohmann::json::array();
    for (const AmbNcvRobustRow& row : *r.robust_region) {
      nlohmann::json iv = nlohmann::json::array();
      for (const auto& [lo, hi] : row.kd_intervals_A_s_m) iv.push_back({lo, hi});
      rows.push_back({{"kp_A_m", row.kp_A_m}, {"kd_intervals_A_s_m", iv}});
    }
    j["robust_region"] = rows;
  }
  return j;
}

}  // namespace design::study
