#include "design/study/results/config2_hinf.h"

#include <cmath>

#include "design/study/input.h"
#include "design/study/output.h"
#include "design/study/results/hinf.h"

namespace design::study {
namespace {

nlohmann::json Num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json MarginsJson(const parametric::Config2Margins& g) {
  return {{"speed_rpm", g.speed_rad_s / unit::kRpm.scale},
          {"nominal_spectral_abscissa_per_s", g.nominal_spectral_abscissa},
          {"gqp_norm_per_degF", Num(g.gqp_norm)},
          {"gqp_norm_hamiltonian_bisection_per_degF", Num(g.gqp_norm_check)},
          {"dT_stab_degF", Num(g.stability_bound_degF)},
          {"dT_stab_structural_factorisation_degF", Num(g.structural_factorisation_bound_degF)},
          {"exact_margin_lft_hot_degF", Num(g.lft.upper_margin)},
          {"exact_margin_lft_cold_degF", Num(g.lft.lower_margin)},
          {"exact_margin_direct_hot_degF", Num(g.direct_upper_margin_degF)},
          {"exact_margin_direct_cold_degF", Num(g.direct_lower_margin_degF)},
          {"checks",
           {{"lft_hot_inside", Num(g.lft.upper_inside_abscissa)},
            {"lft_hot_outside", Num(g.lft.upper_outside_abscissa)},
            {"lft_cold_inside", Num(g.lft.lower_inside_abscissa)},
            {"lft_cold_outside", Num(g.lft.lower_outside_abscissa)},
            {"direct_hot_inside", Num(g.direct_upper_inside_abscissa)},
            {"direct_hot_outside", Num(g.direct_upper_outside_abscissa)},
            {"direct_cold_inside", Num(g.direct_lower_inside_abscissa)},
            {"direct_cold_outside", Num(g.direct_lower_outside_abscissa)},
            {"bound_inside_lft_hot", Num(g.bound_inside_lft_abscissa_hot)},
            {"bound_inside_lft_cold", Num(g.bound_inside_lft_abscissa_cold)},
            {"bound_inside_direct_hot", Num(g.bound_inside_abscissa_hot)},
            {"bound_inside_direct_cold", Num(g.bound_inside_abscissa_cold)}}},
          {"confirmed", g.confirmed},
          {"message", g.message}};
}

nlohmann::json SavcJson(const Config2SavcStudyResults& s) {
  const auto& weights = s.options.effort_weights_m2_A2;
  nlohmann::json cj = nlohmann::json::array();
  for (const parametric::TransmissionZeroSpeed& c : s.critical_speeds) {
    cj.push_back({{"speed_rpm", c.speed_rad_s / unit::kRpm.scale},
                  {"zero_real_per_s", c.zero.real()},
                  {"zero_imag_rad_s", c.zero.imag()},
                  {"damping_ratio", c.damping_ratio}});
  }
  nlohmann::json per_speed = nlohmann::json::array();
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const parametric::Config2SavcPoint& pt = s.points[i];
    const double rpm = s.speeds_rad_s[i] / unit::kRpm.scale;
    if (!pt.nominal_stable) {
      per_speed.push_back({{"speed_rpm", rpm}, {"nominal_stable", false}});
      continue;
    }
    nlohmann::json mj = nlohmann::json::array();
    for (std::size_t w = 0; w < weights.size(); ++w) {
      const parametric::SavcConvergenceMargin& g = pt.margins[w];
      mj.push_back({{"effort_weight_m2_A2", weights[w]},
                    {"dT_conv_hot_degF", Num(g.hot_degF)},
                    {"dT_conv_cold_degF", Num(g.cold_degF)},
                    {"dT_max_degF", Num(g.max_degF)},
                    {"direct_hot_degF", Num(g.direct_hot_degF)},
                    {"direct_cold_degF", Num(g.direct_cold_degF)},
                    {"checks",
                     {{"lft_hot_inside_rho", Num(g.hot_inside_rho)},
                      {"lft_hot_outside_rho", Num(g.hot_outside_rho)},
                      {"lft_cold_inside_rho", Num(g.cold_inside_rho)},
                      {"lft_cold_outside_rho", Num(g.cold_outside_rho)},
                      {"direct_hot_inside_rho", Num(g.direct_hot_inside_rho)},
                      {"direct_hot_outside_rho", Num(g.direct_hot_outside_rho)},
                      {"direct_cold_inside_rho", Num(g.direct_cold_inside_rho)},
                      {"direct_cold_outside_rho", Num(g.direct_cold_outside_rho)},
                      {"direct_hot_outside_abscissa_per_s", Num(g.direct_hot_abscissa)},
                      {"direct_cold_outside_abscissa_per_s", Num(g.direct_cold_abscissa)}}},
                    {"rms_vibration_um", pt.savc_rms_vibration_m[w] * 1e6},
                    {"rms_current_A", pt.savc_rms_current_A[w]},
                    {"worst_fbavc_um", Num(pt.worst_fbavc_rms_vibration_m[w] * 1e6)},
                    {"confirmed", g.confirmed}});
    }
    per_speed.push_back({{"speed_rpm", rpm},
                         {"nominal_stable", true},
                         {"dT_stab_degF", pt.stability_bound_degF},
                         {"estimate_conditioning", pt.estimate_conditioning},
                         {"fb_rms_vibration_um", pt.fb_rms_vibration_m * 1e6},
                         {"fb_rms_current_A", pt.fb_rms_current_A},
                         {"worst_fb_um", Num(pt.worst_fb_rms_vibration_m * 1e6)},
                         {"weights", mj},
                         {"confirmed", pt.confirmed}});
  }
  nlohmann::json summary = nlohmann::json::array();
  for (const Config2SavcWeightSummary& w : s.per_weight) {
    summary.push_back({{"effort_weight_m2_A2", w.effort_weight_m2_A2},
                       {"min_dT_max_degF", Num(w.min_dT_max_degF)},
                       {"meets_required_margin", w.meets_required_margin}});
  }
  const nlohmann::json smallest = s.smallest_listed_weight_m2_A2
                                      ? nlohmann::json(*s.smallest_listed_weight_m2_A2)
                                      : nlohmann::json(nullptr);
  nlohmann::json threshold = nullptr;
  if (!s.threshold_error.empty()) {
    threshold = {{"message", s.threshold_error}};
  } else if (s.threshold && s.threshold->found && s.smallest_listed_weight_m2_A2) {
    const parametric::EffortWeightThreshold& t = *s.threshold;
    threshold = {{"effort_weight_m2_A2", t.weight},
                 {"bracket_m2_A2", {t.bracket_lower, *s.smallest_listed_weight_m2_A2}},
                 {"relative_tolerance", s.threshold_relative_tolerance},
                 {"method",
                  "bisection in log w_eff; convergence on the LFT at every grid speed, "
                  "|dT| <= required margin in steps of scan_step_degF, both sides"}};
  }
  const parametric::Config2Imbalance& imbalance = s.options.imbalance;
  return {{"speeds_rpm_evaluated", s.speeds_rad_s.size()},
          {"imbalance",
           {{"segment", imbalance.at.segment},
            {"x_m", imbalance.at.x_m},
            {"magnitude_g_mm", imbalance.magnitude_kg_m / unit::kGramMillimetre.scale},
            {"phase_deg", imbalance.phase_rad / unit::kDegree.scale}}},
          {"temperature_band_degF", s.options.performance_bound_degF},
          {"temperature_band_sides", "both: sup over -band <= dT <= +band (Eq. 5.25)"},
          {"dT_conv_sides", "both: dT_conv = min(hot, cold); each side reported"},
          {"required_margin_degF", s.required_margin_degF},
          {"per_weight", summary},
          {"smallest_listed_weight_meeting_required_margin_m2_A2", smallest},
          {"smallest_weight_meeting_required_margin", threshold},
          {"transmission_zero_critical_speeds", cj},
          {"nearest_critical_speed_distance_from_design_speed_rpm",
           Num(s.nearest_critical_speed_distance_rad_s / unit::kRpm.scale)},
          {"vs_speed", per_speed},
          {"all_confirmed", s.all_confirmed},
          {"thesis",
           {{"fig_5_6",
             "dT_max of about 100 degF over most speeds at w_eff = 0, dips at the two "
             "transmission-zero speeds wc1, wc2 (withheld); w_eff* withheld"},
            {"fig_5_4_weights_m2_A2", {1e-9, 5e-7}},
            {"fig_5_7_5_8_weights_m2_A2", {6e-8, 2.6e-7}}}}};
}

}  // namespace

nlohmann::json ToJson(const Config2HinfStudyResults& r) {
  nlohmann::json j;
  nlohmann::json f = nlohmann::json::array();
  for (Eigen::Index k = 0; k < r.modal_frequencies_rad_s.size(); ++k) {
    f.push_back(r.modal_frequencies_rad_s(k) / (2 * M_PI));
  }
  j["model"] = {{"lateral_modes", r.lateral_modes},
                {"states", 2 * r.lateral_modes},
                {"modal_frequencies_Hz", f},
                {"temperature_law_range_degF", {r.law_lower_degF, r.law_upper_degF}},
                {"factorisation", "SVD-balanced: B_p = U_r S_r^(1/2), C_q = S_r^(1/2) V_r^T"}};
  const parametric::Config2HinfDesign& d = r.design;
  const hinf::HinfSynthesisResult& s = d.synthesis;
  j["design_speed_rpm"] = r.design_speed_rad_s / unit::kRpm.scale;
  j["synthesis"] = {{"status", hinf::StatusName(s.status)},
                    {"message", s.message},
                    {"gamma_per_degF", Num(s.gamma)},
                    {"gamma_lower_per_degF", s.gamma_lower},
                    {"gamma_at_tenth_weights_per_degF", Num(s.gamma_at_tenth_weights)},
                    {"control_weight_used", s.control_weight_used},
                    {"measurement_noise_weight_used", s.measurement_noise_weight_used},
                    {"measurement_unit_m", r.measurement_unit_m},
                    {"temperature_channels", d.plant.B_p.cols()},
                    {"sb10fd_calls", s.iterations}};
  j["thesis"] = {{"gamma", "withheld (Ch. 5.4)"},
                 {"dT_stab_degF",
                  "withheld (Ch. 5.4: 'well above the expected shaft temperature "
                  "deviations'); Fig. 5.6 shows dT_max = min(dT_stab, dT_conv) of about "
                  "100 degF over most speeds with w_eff = 0, which bounds dT_conv, not "
                  "dT_stab"},
                 {"damping_law",
                  "Eq. 5.4 scales C and K_rd by (1 + dc dT); this model by "
                  "(1 + dc dT)(1 + dk dT), since C = xi(T) K(T): A_T carries dc + dk there"}};
  if (!HasController(s)) return j;
  j["design"] = MarginsJson(d.margins);
  const hinf::StateSpace& k = d.controller_si;
  j["controller_si"] = {{"units", "u [A] from y [m] (AMB sensor displacements)"},
                        {"A", MatrixRows(k.A)},
                        {"B", MatrixRows(k.B)},
                        {"C", MatrixRows(k.C)},
                        {"D", MatrixRows(k.D)}};
  nlohmann::json per_speed = nlohmann::json::array();
  for (const parametric::Config2Margins& g : r.vs_speed) per_speed.push_back(MarginsJson(g));
  j["vs_speed"] = per_speed;
  j["all_confirmed"] = r.all_confirmed;
  if (r.savc) j["savc"] = SavcJson(*r.savc);
  return j;
}

}  // namespace design::study
