// The shipped studies/hinf/fmc_config2_savc.toml end to end (about 30 s, label long): every
// margin confirmed at all 64 speeds, and w_eff* (found by the study's bisection on a 1 °F scan
// of ρ) checked by the library's margin search (scan and bisection per side, an independent
// path): at w_eff* every grid speed has δT_max ≥ 100 °F, and 2 % below it some speed does not.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "design/parametric/config2_hinf.h"
#include "design/parametric/config2_savc.h"
#include "design/study/amb_input.h"
#include "design/study/input.h"
#include "design/study/runner.h"
#include "design/study/study_kind.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

TEST(Config2SavcStudyLong, ShippedGridIsConfirmedAndItsSmallestWeightHoldsTheMargin) {
  const fs::path out = design::testing::ScratchDir("config2_savc_long");
  design::testing::RunShippedStudy("studies/hinf/fmc_config2_savc.toml", out, 1);
  const nlohmann::json j = nlohmann::json::parse(design::testing::ReadFile(out / "results.json"));
  const nlohmann::json& r = j.contains("results") ? j["results"] : j;
  const nlohmann::json& s = r["savc"];
  EXPECT_TRUE(s["all_confirmed"].get<bool>());
  EXPECT_EQ(s["vs_speed"].size(), 64u);
  ASSERT_FALSE(s["smallest_weight_meeting_required_margin"].is_null());
  const double star = s["smallest_weight_meeting_required_margin"]["effort_weight_m2_A2"];

  const StudyInput in =
      StudyInput::Load(std::string(DESIGN_SOURCE_DIR) + "/studies/drivelines/fmc_config2.toml");
  const AmbDrivelineInput d = ReadAmbDriveline(in.Root().Subtable("driveline"));
  const parametric::Config2TemperatureModel model(d.driveline.baseline);
  const double rpm = 2 * M_PI / 60;
  const parametric::Config2HinfDesign h = parametric::DesignConfig2Hinf(model, 4815 * rpm);
  ASSERT_TRUE(h.synthesis.ok());
  parametric::Config2SavcOptions o;
  o.effort_weights_m2_A2 = {star, star / 1.02};
  o.direct_checks = false;
  o.performance_points = 2;
  o.max_deviation_degF = 101.0;
  double worst_at = INFINITY, worst_below = INFINITY;
  for (const auto& p : s["vs_speed"]) {
    const parametric::Config2SavcPoint pt = parametric::EvaluateConfig2Savc(
        model, p["speed_rpm"].get<double>() * rpm, h.controller_si, o);
    worst_at = std::min(worst_at, pt.margins[0].max_degF);
    worst_below = std::min(worst_below, pt.margins[1].max_degF);
  }
  std::cout << "[ achieved ] w_eff* = " << star << " m^2/A^2: min dT_max " << worst_at
            << " degF; at w_eff*/1.02: " << worst_below << " degF\n";
  EXPECT_GE(worst_at, 100.0);
  EXPECT_LT(worst_below, 100.0);
}

}  // namespace
}  // namespace design::study
