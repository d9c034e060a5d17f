// The results.json form of a `config2_hinf` study (ToJson(Config2HinfStudyResults)) is a
// faithful image of the typed value: every field under its key, speeds in RPM and vibration in
// µm (held in rad/s and m), non-finite numbers as null, and the parts a failed synthesis or an
// absent [savc] table do not have left out.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "design/study/results/config2_hinf.h"
#include "result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Strings = std::set<std::string>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadSPerRpm = 2 * M_PI / 60;

// Margins with every number distinct (from `first` on), the hot LFT margin infinite.
parametric::Config2Margins Margins(double speed_rpm, double first) {
  double next = first;
  auto v = [&next] { return next += 1.0; };
  parametric::Config2Margins g;
  g.speed_rad_s = speed_rpm * kRadSPerRpm;
  g.nominal_spectral_abscissa = -v();
  g.gqp_norm = v();
  g.gqp_norm_check = v();
  g.stability_bound_degF = v();
  g.structural_factorisation_bound_degF = v();
  g.lft.upper_margin = kInf;
  g.lft.lower_margin = v();
  g.direct_upper_margin_degF = v();
  g.direct_lower_margin_degF = v();
  g.lft.upper_inside_abscissa = -v();
  g.lft.upper_outside_abscissa = kNaN;
  g.lft.lower_inside_abscissa = -v();
  g.lft.lower_outside_abscissa = v();
  g.direct_upper_inside_abscissa = -v();
  g.direct_upper_outside_abscissa = v();
  g.direct_lower_inside_abscissa = -v();
  g.direct_lower_outside_abscissa = v();
  g.bound_inside_lft_abscissa_hot = -v();
  g.bound_inside_lft_abscissa_cold = -v();
  g.bound_inside_abscissa_hot = -v();
  g.bound_inside_abscissa_cold = -v();
  g.confirmed = true;
  g.message = "confirmed";
  return g;
}

void ExpectMargins(const nlohmann::json& j, const parametric::Config2Margins& g) {
  EXPECT_EQ(Keys(j), (Strings{"speed_rpm", "nominal_spectral_abscissa_per_s", "gqp_norm_per_degF",
                              "gqp_norm_hamiltonian_bisection_per_degF", "dT_stab_degF",
                              "dT_stab_structural_factorisation_degF", "exact_margin_lft_hot_degF",
                              "exact_margin_lft_cold_degF", "exact_margin_direct_hot_degF",
                              "exact_margin_direct_cold_degF", "checks", "confirmed", "message"}));
  EXPECT_NEAR(j["speed_rpm"].get<double>(), g.speed_rad_s / kRadSPerRpm, 1e-9);
  EXPECT_EQ(j["nominal_spectral_abscissa_per_s"], g.nominal_spectral_abscissa);
  EXPECT_EQ(j["gqp_norm_per_degF"], g.gqp_norm);
  EXPECT_EQ(j["gqp_norm_hamiltonian_bisection_per_degF"], g.gqp_norm_check);
  EXPECT_EQ(j["dT_stab_degF"], g.stability_bound_degF);
  EXPECT_EQ(j["dT_stab_structural_factorisation_degF"], g.structural_factorisation_bound_degF);
  EXPECT_TRUE(j["exact_margin_lft_hot_degF"].is_null());  // infinite
  EXPECT_EQ(j["exact_margin_lft_cold_degF"], g.lft.lower_margin);
  EXPECT_EQ(j["exact_margin_direct_hot_degF"], g.direct_upper_margin_degF);
  EXPECT_EQ(j["exact_margin_direct_cold_degF"], g.direct_lower_margin_degF);
  const nlohmann::json& c = j["checks"];
  EXPECT_EQ(Keys(c),
            (Strings{"lft_hot_inside", "lft_hot_outside", "lft_cold_inside", "lft_cold_outside",
                     "direct_hot_inside", "direct_hot_outside", "direct_cold_inside",
                     "direct_cold_outside", "bound_inside_lft_hot", "bound_inside_lft_cold",
                     "bound_inside_direct_hot", "bound_inside_direct_cold"}));
  EXPECT_EQ(c["lft_hot_inside"], g.lft.upper_inside_abscissa);
  EXPECT_TRUE(c["lft_hot_outside"].is_null());  // NaN
  EXPECT_EQ(c["lft_cold_inside"], g.lft.lower_inside_abscissa);
  EXPECT_EQ(c["lft_cold_outside"], g.lft.lower_outside_abscissa);
  EXPECT_EQ(c["direct_hot_inside"], g.direct_upper_inside_abscissa);
  EXPECT_EQ(c["direct_hot_outside"], g.direct_upper_outside_abscissa);
  EXPECT_EQ(c["direct_cold_inside"], g.direct_lower_inside_abscissa);
  EXPECT_EQ(c["direct_cold_outside"], g.direct_lower_outside_abscissa);
  EXPECT_EQ(c["bound_inside_lft_hot"], g.bound_inside_lft_abscissa_hot);
  EXPECT_EQ(c["bound_inside_lft_cold"], g.bound_inside_lft_abscissa_cold);
  EXPECT_EQ(c["bound_inside_direct_hot"], g.bound_inside_abscissa_hot);
  EXPECT_EQ(c["bound_inside_direct_cold"], g.bound_inside_abscissa_cold);
  EXPECT_EQ(j["confirmed"], g.confirmed);
  EXPECT_EQ(j["message"], g.message);
}

Config2HinfStudyResults Designed() {
  Config2HinfStudyResults r;
  r.lateral_modes = 2;
  r.modal_frequencies_rad_s = Eigen::Vector2d(2 * M_PI * 10, 2 * M_PI * 20);
  r.law_lower_degF = -150;
  r.law_upper_degF = 250;
  r.design_speed_rad_s = 3000 * kRadSPerRpm;
  r.measurement_unit_m = 1e-6;
  hinf::HinfSynthesisResult& s = r.design.synthesis;
  s.status = hinf::SynthesisStatus::kOk;
  s.message = "bracketed";
  s.gamma = 0.0125;
  s.gamma_lower = 0.0120;
  s.gamma_at_tenth_weights = kNaN;
  s.control_weight_used = 1e-3;
  s.measurement_noise_weight_used = 2e-3;
  s.iterations = 11;
  r.design.plant.B_p = Eigen::MatrixXd::Zero(4, 3);
  r.design.margins = Margins(3000, 100);
  r.design.controller_si.A = Eigen::MatrixXd::Constant(1, 1, -5.0);
  r.design.controller_si.B = Eigen::MatrixXd::Constant(1, 2, 6.0);
  r.design.controller_si.C = Eigen::MatrixXd::Constant(2, 1, 7.0);
  r.design.controller_si.D = Eigen::MatrixXd::Constant(2, 2, 8.0);
  r.vs_speed = {Margins(1000, 200), Margins(2000, 300)};
  r.all_confirmed = true;
  return r;
}

TEST(Config2HinfResults, TheModelTheSynthesisAndTheMarginsUnderTheirKeys) {
  const Config2HinfStudyResults r = Designed();
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"model", "design_speed_rpm", "synthesis", "thesis", "design",
                              "controller_si", "vs_speed", "all_confirmed"}));
  const nlohmann::json& m = j["model"];
  EXPECT_EQ(Keys(m), (Strings{"lateral_modes", "states", "modal_frequencies_Hz",
                              "temperature_law_range_degF", "factorisation"}));
  EXPECT_EQ(m["lateral_modes"], 2);
  EXPECT_EQ(m["states"], 4);
  ASSERT_EQ(m["modal_frequencies_Hz"].size(), 2u);
  EXPECT_NEAR(m["modal_frequencies_Hz"][0].get<double>(), 10, 1e-12);
  EXPECT_NEAR(m["modal_frequencies_Hz"][1].get<double>(), 20, 1e-12);
  EXPECT_EQ(m["temperature_law_range_degF"], (std::vector<double>{-150, 250}));
  EXPECT_NEAR(j["design_speed_rpm"].get<double>(), 3000, 1e-9);
  const nlohmann::json& s = j["synthesis"];
  EXPECT_EQ(s, (nlohmann::json{{"status", hinf::StatusName(hinf::SynthesisStatus::kOk)},
                               {"message", "bracketed"},
                               {"gamma_per_degF", 0.0125},
                               {"gamma_lower_per_degF", 0.0120},
                               {"gamma_at_tenth_weights_per_degF", nullptr},
                               {"control_weight_used", 1e-3},
                               {"measurement_noise_weight_used", 2e-3},
                               {"measurement_unit_m", 1e-6},
                               {"temperature_channels", 3},
                               {"sb10fd_calls", 11}}));
  EXPECT_EQ(Keys(j["thesis"]), (Strings{"gamma", "dT_stab_degF", "damping_law"}));
  ExpectMargins(j["design"], r.design.margins);
  EXPECT_EQ(j["controller_si"]["units"], "u [A] from y [m] (AMB sensor displacements)");
  EXPECT_EQ(j["controller_si"]["A"], nlohmann::json::parse("[[-5.0]]"));
  EXPECT_EQ(j["controller_si"]["B"], nlohmann::json::parse("[[6.0, 6.0]]"));
  EXPECT_EQ(j["controller_si"]["C"], nlohmann::json::parse("[[7.0], [7.0]]"));
  EXPECT_EQ(j["controller_si"]["D"], nlohmann::json::parse("[[8.0, 8.0], [8.0, 8.0]]"));
  ASSERT_EQ(j["vs_speed"].size(), 2u);
  ExpectMargins(j["vs_speed"][0], r.vs_speed[0]);
  ExpectMargins(j["vs_speed"][1], r.vs_speed[1]);
  EXPECT_EQ(j["all_confirmed"], true);
}

TEST(Config2HinfResults, AFailedSynthesisStopsAfterTheThesisNotes) {
  Config2HinfStudyResults r = Designed();
  r.design.synthesis.status = hinf::SynthesisStatus::kInfeasible;
  r.design.synthesis.gamma = kInf;
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"model", "design_speed_rpm", "synthesis", "thesis"}));
  EXPECT_TRUE(j["synthesis"]["gamma_per_degF"].is_null());
}

Config2SavcStudyResults Savc() {
  Config2SavcStudyResults s;
  s.options.effort_weights_m2_A2 = {0.0, 1e-7};
  s.options.imbalance.at = {0, 2.0};
  s.options.imbalance.magnitude_kg_m = 5.93e-4;  // 593 g mm
  s.options.imbalance.phase_rad = M_PI / 2;      // 90 deg
  s.options.performance_bound_degF = 80;
  s.required_margin_degF = 100;
  s.speeds_rad_s = {1000 * kRadSPerRpm, 2000 * kRadSPerRpm};
  parametric::Config2SavcPoint unstable;  // nominal_stable false: speed only
  parametric::Config2SavcPoint p;
  p.nominal_stable = true;
  p.stability_bound_degF = 150;
  p.estimate_conditioning = 0.25;
  p.fb_rms_vibration_m = 20e-6;
  p.fb_rms_current_A = 0.5;
  p.worst_fb_rms_vibration_m = kInf;  // null
  for (int w = 0; w < 2; ++w) {
    parametric::SavcConvergenceMargin g;
    g.effort_weight_m2_A2 = s.options.effort_weights_m2_A2[w];
    g.hot_degF = 10.0 + w;
    g.cold_degF = kInf;
    g.max_degF = 10.0 + w;
    g.direct_hot_degF = 11.0 + w;
    g.direct_cold_degF = kNaN;
    g.hot_inside_rho = 0.5;
    g.hot_outside_rho = 1.5;
    g.cold_inside_rho = 0.25;
    g.cold_outside_rho = 1.25;
    g.direct_hot_inside_rho = 0.75;
    g.direct_hot_outside_rho = 1.75;
    g.direct_cold_inside_rho = 0.125;
    g.direct_cold_outside_rho = 1.125;
    g.direct_hot_abscissa = 0.0625;
    g.direct_cold_abscissa = -0.0625;
    g.confirmed = w == 1;
    p.margins.push_back(g);
    p.savc_rms_vibration_m.push_back((3.0 + w) * 1e-6);
    p.savc_rms_current_A.push_back(0.25 + w);
    p.worst_fbavc_rms_vibration_m.push_back(w == 0 ? kInf : 5e-6);
  }
  p.confirmed = false;
  s.points = {unstable, p};
  s.per_weight = {{0.0, 10.0, false}, {1e-7, kInf, true}};
  s.smallest_listed_weight_m2_A2 = 1e-7;
  parametric::EffortWeightThreshold& t = s.threshold.emplace();
  t.found = true;
  t.weight = 4e-8;
  t.bracket_lower = 1e-8;
  s.threshold_relative_tolerance = 1e-2;
  parametric::TransmissionZeroSpeed z;
  z.speed_rad_s = 1500 * kRadSPerRpm;
  z.zero = {-0.5, 157.0};
  z.damping_ratio = 0.003;
  s.critical_speeds = {z};
  s.nearest_critical_speed_distance_rad_s = 1500 * kRadSPerRpm;
  s.all_confirmed = false;
  return s;
}

TEST(Config2HinfResults, TheSavcPartUnderItsKeys) {
  Config2HinfStudyResults r = Designed();
  r.savc = Savc();
  const nlohmann::json all = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(all), (Strings{"model", "design_speed_rpm", "synthesis", "thesis", "design",
                                "controller_si", "vs_speed", "all_confirmed", "savc"}));
  const nlohmann::json& j = all["savc"];
  EXPECT_EQ(Keys(j),
            (Strings{"speeds_rpm_evaluated", "imbalance", "temperature_band_degF",
                     "temperature_band_sides", "dT_conv_sides", "required_margin_degF",
                     "per_weight", "smallest_listed_weight_meeting_required_margin_m2_A2",
                     "smallest_weight_meeting_required_margin", "transmission_zero_critical_speeds",
                     "nearest_critical_speed_distance_from_design_speed_rpm", "vs_speed",
                     "all_confirmed", "thesis"}));
  EXPECT_EQ(j["speeds_rpm_evaluated"], 2);
  EXPECT_EQ(Keys(j["imbalance"]), (Strings{"segment", "x_m", "magnitude_g_mm", "phase_deg"}));
  EXPECT_EQ(j["imbalance"]["segment"], 0);
  EXPECT_EQ(j["imbalance"]["x_m"], 2.0);
  EXPECT_NEAR(j["imbalance"]["magnitude_g_mm"].get<double>(), 593, 1e-9);
  EXPECT_NEAR(j["imbalance"]["phase_deg"].get<double>(), 90, 1e-12);
  EXPECT_EQ(j["temperature_band_degF"], 80.0);
  EXPECT_EQ(j["required_margin_degF"], 100.0);
  EXPECT_EQ(j["per_weight"], nlohmann::json::parse(R"([
      {"effort_weight_m2_A2": 0.0, "min_dT_max_degF": 10.0, "meets_required_margin": false},
      {"effort_weight_m2_A2": 1e-7, "min_dT_max_degF": null, "meets_required_margin": true}])"));
  EXPECT_EQ(j["smallest_listed_weight_meeting_required_margin_m2_A2"], 1e-7);
  const nlohmann::json& t = j["smallest_weight_meeting_required_margin"];
  EXPECT_EQ(Keys(t),
            (Strings{"effort_weight_m2_A2", "bracket_m2_A2", "relative_tolerance", "method"}));
  EXPECT_EQ(t["effort_weight_m2_A2"], 4e-8);
  EXPECT_EQ(t["bracket_m2_A2"], (std::vector<double>{1e-8, 1e-7}));
  EXPECT_EQ(t["relative_tolerance"], 1e-2);
  ASSERT_EQ(j["transmission_zero_critical_speeds"].size(), 1u);
  const nlohmann::json& z = j["transmission_zero_critical_speeds"][0];
  EXPECT_EQ(Keys(z), (Strings{"speed_rpm", "zero_real_per_s", "zero_imag_rad_s", "damping_ratio"}));
  EXPECT_NEAR(z["speed_rpm"].get<double>(), 1500, 1e-9);
  EXPECT_EQ(z["zero_real_per_s"], -0.5);
  EXPECT_EQ(z["zero_imag_rad_s"], 157.0);
  EXPECT_EQ(z["damping_ratio"], 0.003);
  EXPECT_NEAR(j["nearest_critical_speed_distance_from_design_speed_rpm"].get<double>(), 1500, 1e-9);
  EXPECT_EQ(j["all_confirmed"], false);
  ASSERT_EQ(j["vs_speed"].size(), 2u);
  EXPECT_EQ(Keys(j["vs_speed"][0]), (Strings{"speed_rpm", "nominal_stable"}));
  EXPECT_NEAR(j["vs_speed"][0]["speed_rpm"].get<double>(), 1000, 1e-9);
  EXPECT_EQ(j["vs_speed"][0]["nominal_stable"], false);
  const nlohmann::json& p = j["vs_speed"][1];
  EXPECT_EQ(Keys(p), (Strings{"speed_rpm", "nominal_stable", "dT_stab_degF",
                              "estimate_conditioning", "fb_rms_vibration_um", "fb_rms_current_A",
                              "worst_fb_um", "weights", "confirmed"}));
  EXPECT_NEAR(p["speed_rpm"].get<double>(), 2000, 1e-9);
  EXPECT_EQ(p["dT_stab_degF"], 150.0);
  EXPECT_EQ(p["estimate_conditioning"], 0.25);
  EXPECT_NEAR(p["fb_rms_vibration_um"].get<double>(), 20, 1e-12);
  EXPECT_EQ(p["fb_rms_current_A"], 0.5);
  EXPECT_TRUE(p["worst_fb_um"].is_null());
  EXPECT_EQ(p["confirmed"], false);
  ASSERT_EQ(p["weights"].size(), 2u);
  for (int w = 0; w < 2; ++w) {
    const nlohmann::json& g = p["weights"][w];
    EXPECT_EQ(Keys(g),
              (Strings{"effort_weight_m2_A2", "dT_conv_hot_degF", "dT_conv_cold_degF",
                       "dT_max_degF", "direct_hot_degF", "direct_cold_degF", "checks",
                       "rms_vibration_um", "rms_current_A", "worst_fbavc_um", "confirmed"}));
    EXPECT_EQ(g["effort_weight_m2_A2"], w == 0 ? 0.0 : 1e-7);
    EXPECT_EQ(g["dT_conv_hot_degF"], 10.0 + w);
    EXPECT_TRUE(g["dT_conv_cold_degF"].is_null());
    EXPECT_EQ(g["dT_max_degF"], 10.0 + w);
    EXPECT_EQ(g["direct_hot_degF"], 11.0 + w);
    EXPECT_TRUE(g["direct_cold_degF"].is_null());
    EXPECT_EQ(g["checks"], (nlohmann::json{{"lft_hot_inside_rho", 0.5},
                                           {"lft_hot_outside_rho", 1.5},
                                           {"lft_cold_inside_rho", 0.25},
                                           {"lft_cold_outside_rho", 1.25},
                                           {"direct_hot_inside_rho", 0.75},
                                           {"direct_hot_outside_rho", 1.75},
                                           {"direct_cold_inside_rho", 0.125},
                                           {"direct_cold_outside_rho", 1.125},
                                           {"direct_hot_outside_abscissa_per_s", 0.0625},
                                           {"direct_cold_outside_abscissa_per_s", -0.0625}}));
    EXPECT_NEAR(g["rms_vibration_um"].get<double>(), 3.0 + w, 1e-12);
    EXPECT_EQ(g["rms_current_A"], 0.25 + w);
    if (w == 0) {
      EXPECT_TRUE(g["worst_fbavc_um"].is_null());
    } else {
      EXPECT_NEAR(g["worst_fbavc_um"].get<double>(), 5, 1e-12);
    }
    EXPECT_EQ(g["confirmed"], w == 1);
  }
}

TEST(Config2HinfResults, TheThresholdIsNullWhenNotFoundAndAMessageWhenTheSearchThrew) {
  Config2HinfStudyResults r = Designed();
  r.savc = Savc();
  r.savc->threshold->found = false;
  EXPECT_TRUE(ToJson(r)["savc"]["smallest_weight_meeting_required_margin"].is_null());
  r.savc->threshold.reset();
  r.savc->threshold_error = "passing fails";
  EXPECT_EQ(ToJson(r)["savc"]["smallest_weight_meeting_required_margin"],
            (nlohmann::json{{"message", "passing fails"}}));
  r.savc->threshold_error.clear();
  r.savc->smallest_listed_weight_m2_A2.reset();
  const nlohmann::json j = ToJson(r)["savc"];
  EXPECT_TRUE(j["smallest_listed_weight_meeting_required_margin_m2_A2"].is_null());
  EXPECT_TRUE(j["smallest_weight_meeting_required_margin"].is_null());
}

}  // namespace
}  // namespace design::study
