#include "design/study/results/ncv_stability.h"

#include <cstdio>

namespace design::study {

std::string ShortestG(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

namespace {

nlohmann::json LineJson(const NcvMapLine& l) {
  nlohmann::json zones = nlohmann::json::array();
  for (const NcvUnstableInterval& z : l.unstable_intervals) {
    zones.push_back({{"first_unstable", z.first_unstable},
                     {"last_unstable", z.last_unstable},
                     {"lower_edge", z.lower_edge},
                     {"upper_edge", z.upper_edge},
                     {"points", z.points}});
  }
  nlohmann::json j = {{"unstable_intervals", zones}};
  if (l.misalignment_deg) j["misalignment_deg"] = *l.misalignment_deg;
  if (l.torque_fraction) j["torque_fraction"] = *l.torque_fraction;
  return j;
}

nlohmann::json MapJson(const NcvMapResults& m) {
  nlohmann::json cj = nlohmann::json::array();
  for (const robust::CombinationSpeed& c : m.combination_speeds) {
    cj.push_back(
        {{"speed", c.speed}, {"harmonic", c.harmonic}, {"sum", c.sum}, {"label", c.label}});
  }
  nlohmann::json slices = nlohmann::json::array();
  for (const NcvMapSlice& s : m.slices) {
    nlohmann::json lines = nlohmann::json::array();
    for (const NcvMapLine& l : s.lines) lines.push_back(LineJson(l));
    nlohmann::json sj = {{"csv", s.csv}, {"damper_cd", s.damper_cd}, {"lines", lines}};
    if (s.torque_fraction) sj["torque_fraction"] = *s.torque_fraction;
    if (s.misalignment_deg) sj["misalignment_deg"] = *s.misalignment_deg;
    slices.push_back(sj);
  }
  return {{"title", m.title},
          {"speed_points", m.speed_points},
          {"combination_speeds", cj},
          {"slices", slices}};
}

}  // namespace

nlohmann::json ToJson(const NcvStabilityStudyResults& r) {
  nlohmann::json out;
  const robust::TwoSegmentModalModel& m = r.model;
  nlohmann::json& j = out["model"];
  j["bending_frequency_1"] = m.bending_frequency_1;
  j["bending_frequency_2"] = m.bending_frequency_2;
  j["torsion_frequency"] = m.torsion_frequency;
  j["torsion_stiffness"] = m.torsion_stiffness;
  j["max_torque"] = m.max_torque;
  j["static_windup_at_max_torque_rad"] = r.static_windup_at_max_torque_rad;
  j["num_modes"] = m.num_modes;
  j["coordinates"] = m.coordinate_names;
  j["note"] =
      "Non-dimensional (Eq. 3.22-3.25): speeds and frequencies in units of the first "
      "pinned-pinned bending frequency Omega_ND, exponents per unit non-dimensional time. "
      "c_d = 2 C_d/(m_s L Omega_ND), so that the first-mode whirl speed is f1(1 + c_d/(2 zeta)) "
      "(Eq. 3.27).";
  if (!r.whirl.empty()) {
    nlohmann::json& w = out["whirl"];
    for (const NcvWhirlOnset& o : r.whirl) {
      w["cd_" + ShortestG(o.damper_cd)] = {{"whirl_speed_mode1", o.whirl_speed_mode1},
                                           {"closed_form_mode1", o.closed_form_mode1},
                                           {"thesis_eq3_27", o.thesis_eq3_27}};
    }
  }
  for (const auto& [name, map] : r.maps) out["maps"][name] = MapJson(map);
  return out;
}

}  // namespace design::study
