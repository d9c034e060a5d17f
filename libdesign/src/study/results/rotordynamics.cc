#include "design/study/results/rotordynamics.h"

#include "design/analysis/modes.h"
#include "design/core/units.h"

namespace design::study {

namespace {
constexpr double kRadPerSToHz = 1.0 / (2 * units::kPi);
constexpr double kRadPerSToRpm = 60.0 / (2 * units::kPi);

nlohmann::json ToJson(const RotordynamicsStudyResults::Modes& m) {
  nlohmann::json j;
  j["undamped_message"] = m.undamped_message;
  if (!m.undamped_success) return j;
  std::vector<double> f;
  for (double w : m.undamped_frequencies_rad_s) f.push_back(w * kRadPerSToHz);
  j["undamped_frequencies_Hz"] = f;
  j["damped_speed_rpm"] = m.damped_speed_rad_s * kRadPerSToRpm;
  j["damped_message"] = m.damped_message;
  return j;
}

nlohmann::json ToJson(const RotordynamicsStudyResults::Campbell& c) {
  nlohmann::json j;
  j["message"] = c.message;
  if (!c.success) return j;
  nlohmann::json crit = nlohmann::json::array();
  for (const RotordynamicsStudyResults::CriticalSpeed& cs : c.critical_speeds) {
    const analysis::CriticalSpeed& s = cs.speed;
    crit.push_back({{"branch", s.branch + 1},
                    {"order", s.order},
                    {"speed_rpm", s.speed_rad_s * kRadPerSToRpm},
                    {"frequency_Hz", s.frequency_rad_s * kRadPerSToHz},
                    {"whirl", analysis::ToString(s.whirl)},
                    {"damping_ratio", s.damping_ratio},
                    {"separation_margin_percent", cs.separation_margin_percent}});
  }
  j["critical_speeds"] = crit;
  j["crossings_of_overdamped_branches_omitted"] = c.crossings_of_overdamped_branches_omitted;
  return j;
}

nlohmann::json ToJson(const RotordynamicsStudyResults::Unbalance& u) {
  nlohmann::json j;
  j["message"] = u.message;
  if (!u.success) return j;
  nlohmann::json peaks = nlohmann::json::object();
  for (const auto& [name, list] : u.peaks) {
    nlohmann::json l = nlohmann::json::array();
    for (const RotordynamicsStudyResults::Peak& p : list) {
      nlohmann::json e{{"speed_rpm", p.peak.speed_rad_s * kRadPerSToRpm},
                       {"amplitude_m", p.peak.amplitude},
                       {"amplification_factor", p.peak.amplification_factor},
                       {"half_power_points_complete", p.peak.complete}};
      if (p.has_margin) {
        e["separation_margin_percent"] = p.separation_margin_percent;
        e["api_617_required_margin_percent"] = p.api_617_required_margin_percent;
        e["meets_api_617"] = p.separation_margin_percent >= p.api_617_required_margin_percent;
      }
      l.push_back(e);
    }
    peaks[name] = l;
  }
  j["peaks"] = peaks;
  return j;
}

nlohmann::json ToJson(const RotordynamicsStudyResults::Static& s) {
  nlohmann::json j;
  j["speed_rpm"] = s.speed_rad_s * kRadPerSToRpm;
  nlohmann::json cases = nlohmann::json::array();
  for (const RotordynamicsStudyResults::LoadCase& c : s.load_cases) {
    nlohmann::json e{{"name", c.name}, {"message", c.message}};
    if (c.success) {
      e["max_abs_v_m"] = c.max_abs_v_m;
      e["max_abs_w_m"] = c.max_abs_w_m;
      e["relative_residual"] = c.relative_residual;
    }
    cases.push_back(e);
  }
  j["load_cases"] = cases;
  if (s.influence_coefficients) {
    const RotordynamicsStudyResults::Influence& f = *s.influence_coefficients;
    if (!f.error.empty()) {
      j["influence_coefficients"] = {{"error", f.error}};
    } else {
      const analysis::MisalignmentInfluence& c = f.coefficients;
      j["influence_coefficients"] = {{"joints", c.joints},
                                     {"c_v", c.c_v},
                                     {"c_w", c.c_w},
                                     {"source", c.source},
                                     {"computed", f.computed}};
    }
  }
  return j;
}
}  // namespace

nlohmann::json ToJson(const RotordynamicsStudyResults& r) {
  nlohmann::json j;
  j["model"] = {{"dofs", r.model.dofs}, {"nodes", r.model.nodes}, {"segments", r.model.segments}};
  if (!r.model.ambs.empty()) j["model"]["ambs"] = r.model.ambs;
  if (r.modes) j["modes"] = ToJson(*r.modes);
  if (r.campbell) j["campbell"] = ToJson(*r.campbell);
  if (r.unbalance) j["unbalance"] = ToJson(*r.unbalance);
  if (r.statics) j["static"] = ToJson(*r.statics);
  return j;
}

}  // namespace design::study
