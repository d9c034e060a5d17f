#include "design/study/results/amb_frequency_response.h"

#include "design/core/units.h"

namespace design::study {

namespace {
constexpr double kTwoPi = 2 * units::kPi;

std::string ZoneLetter(control::IsoZone zone) {
  return std::string(1, control::IsoZoneLetter(zone));
}
}  // namespace

nlohmann::json ToJson(const AmbFrequencyResponseStudyResults& r) {
  nlohmann::json j;
  const AmbFrequencyResponseStudyResults::Model& m = r.model;
  j["model"] = {{"dofs", m.dofs},
                {"closed_loop_states", m.closed_loop_states},
                {"description", m.description},
                {"speed_rpm", m.speed_rad_s * 60 / kTwoPi}};
  if (m.modal) {
    j["model"]["highest_retained_frequency_Hz"] = m.highest_retained_frequency_Hz;
    j["model"]["first_truncated_frequency_Hz"] = m.first_truncated_frequency_Hz;
  }
  j["stability"] = {{"spectral_abscissa_1_s", r.spectral_abscissa_1_s},
                    {"stable", r.spectral_abscissa_1_s < 0}};
  nlohmann::json modes = nlohmann::json::array();
  for (const control::ClosedLoopMode& mode : r.closed_loop_modes) {
    modes.push_back({{"frequency_Hz", mode.frequency_hz}, {"damping_ratio", mode.damping_ratio}});
  }
  j["closed_loop_modes"] = modes;

  const AmbFrequencyResponseStudyResults::Sensitivity& s = r.sensitivity;
  nlohmann::json axes = nlohmann::json::array();
  for (const AmbFrequencyResponseStudyResults::AxisPeak& p : s.axes) {
    axes.push_back({{"axis", p.axis},
                    {"peak_magnitude", p.peak_magnitude},
                    {"peak_frequency_Hz", p.peak_frequency_rad_s / kTwoPi},
                    {"coarse_grid_peak_magnitude", p.coarse_grid_peak_magnitude},
                    {"iso_14839_zone", ZoneLetter(p.zone)}});
  }
  nlohmann::json& sj = j["sensitivity"];
  sj["axes"] = axes;
  if (s.worst_axis < s.axes.size()) {
    const AmbFrequencyResponseStudyResults::AxisPeak& w = s.axes[s.worst_axis];
    sj["worst_axis"] = w.axis;
    sj["worst_peak_magnitude"] = w.peak_magnitude;
    sj["worst_zone"] = ZoneLetter(w.zone);
  }
  sj["note"] = s.note;

  if (r.modal_convergence) {
    nlohmann::json rows = nlohmann::json::array();
    for (const AmbFrequencyResponseStudyResults::ConvergenceRow& row : r.modal_convergence->rows) {
      rows.push_back({{"num_modes", row.num_modes},
                      {"highest_retained_frequency_Hz", row.highest_retained_frequency_Hz},
                      {"stable", row.stable},
                      {"worst_relative_eigenvalue_error", row.worst_relative_eigenvalue_error}});
    }
    j["modal_convergence"] = {
        {"rows", rows},
        {"tracked_fe_modes", r.modal_convergence->tracked_fe_modes},
        {"note",
         "worst_relative_eigenvalue_error: max over the tracked FE closed-loop modes of "
         "|lambda_reduced - lambda_FE| / |lambda_FE|"}};
  }
  return j;
}

}  // namespace design::study
