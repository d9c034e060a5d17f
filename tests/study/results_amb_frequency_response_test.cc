// The results.json form of AmbFrequencyResponseStudyResults: a value built by hand with
// distinctive numbers must come out key for key, with the unit conversions (rad/s to Hz and
// RPM) checked against independent constants, derived flags (stable, zone letters) from their
// definitions, and optional parts present exactly when set.

#include <gtest/gtest.h>

#include <cmath>

#include "design/study/results/amb_frequency_response.h"
#include "study/result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Set = std::set<std::string>;
constexpr double kTwoPi = 2 * M_PI;

AmbFrequencyResponseStudyResults Sample() {
  AmbFrequencyResponseStudyResults r;
  r.model = {120, 250, "modal reduction, 20 modes", kTwoPi * 50.0, true, 812.5, 903.25};
  r.spectral_abscissa_1_s = -3.5;
  r.closed_loop_modes = {{{-1.0, 2.0}, 10.5, 11.0, 0.05}, {{-2.0, 3.0}, 20.25, 21.0, 0.125}};
  r.sensitivity.axes = {{"amb1_b2", 2.5, kTwoPi * 100.0, 2.375, control::IsoZone::kA},
                        {"amb1_b3", 4.5, kTwoPi * 200.0, 4.25, control::IsoZone::kC}};
  r.sensitivity.worst_axis = 1;
  r.sensitivity.note = "the note";
  r.modal_convergence = AmbFrequencyResponseStudyResults::ModalConvergence{
      {{20, 500.5, true, 1e-3}, {0, 0.0, false, 0.25}}, 8};
  return r;
}

TEST(AmbFrequencyResponseResults, EveryFieldIsWritten) {
  const nlohmann::json j = AsWritten(ToJson(Sample()));
  EXPECT_EQ(Keys(j),
            (Set{"model", "stability", "closed_loop_modes", "sensitivity", "modal_convergence"}));
  const nlohmann::json& m = j["model"];
  EXPECT_EQ(Keys(m), (Set{"dofs", "closed_loop_states", "description", "speed_rpm",
                          "highest_retained_frequency_Hz", "first_truncated_frequency_Hz"}));
  EXPECT_EQ(m["dofs"], 120);
  EXPECT_EQ(m["closed_loop_states"], 250);
  EXPECT_EQ(m["description"], "modal reduction, 20 modes");
  EXPECT_NEAR(m["speed_rpm"].get<double>(), 3000.0, 1e-9);  // 50 Hz
  EXPECT_EQ(m["highest_retained_frequency_Hz"], 812.5);
  EXPECT_EQ(m["first_truncated_frequency_Hz"], 903.25);

  EXPECT_EQ(Keys(j["stability"]), (Set{"spectral_abscissa_1_s", "stable"}));
  EXPECT_EQ(j["stability"]["spectral_abscissa_1_s"], -3.5);
  EXPECT_EQ(j["stability"]["stable"], true);

  ASSERT_EQ(j["closed_loop_modes"].size(), 2u);
  EXPECT_EQ(Keys(j["closed_loop_modes"][1]), (Set{"frequency_Hz", "damping_ratio"}));
  EXPECT_EQ(j["closed_loop_modes"][1]["frequency_Hz"], 20.25);
  EXPECT_EQ(j["closed_loop_modes"][1]["damping_ratio"], 0.125);

  const nlohmann::json& s = j["sensitivity"];
  EXPECT_EQ(Keys(s), (Set{"axes", "worst_axis", "worst_peak_magnitude", "worst_zone", "note"}));
  ASSERT_EQ(s["axes"].size(), 2u);
  const nlohmann::json& a = s["axes"][1];
  EXPECT_EQ(Keys(a), (Set{"axis", "peak_magnitude", "peak_frequency_Hz",
                          "coarse_grid_peak_magnitude", "iso_14839_zone"}));
  EXPECT_EQ(a["axis"], "amb1_b3");
  EXPECT_EQ(a["peak_magnitude"], 4.5);
  EXPECT_NEAR(a["peak_frequency_Hz"].get<double>(), 200.0, 1e-12);
  EXPECT_EQ(a["coarse_grid_peak_magnitude"], 4.25);
  EXPECT_EQ(a["iso_14839_zone"], "C");
  EXPECT_EQ(s["axes"][0]["iso_14839_zone"], "A");
  EXPECT_EQ(s["worst_axis"], "amb1_b3");
  EXPECT_EQ(s["worst_peak_magnitude"], 4.5);
  EXPECT_EQ(s["worst_zone"], "C");
  EXPECT_EQ(s["note"], "the note");

  const nlohmann::json& c = j["modal_convergence"];
  EXPECT_EQ(Keys(c), (Set{"rows", "tracked_fe_modes", "note"}));
  EXPECT_EQ(c["tracked_fe_modes"], 8);
  ASSERT_EQ(c["rows"].size(), 2u);
  EXPECT_EQ(Keys(c["rows"][0]), (Set{"num_modes", "highest_retained_frequency_Hz", "stable",
                                     "worst_relative_eigenvalue_error"}));
  EXPECT_EQ(c["rows"][0]["num_modes"], 20);
  EXPECT_EQ(c["rows"][0]["highest_retained_frequency_Hz"], 500.5);
  EXPECT_EQ(c["rows"][0]["stable"], true);
  EXPECT_EQ(c["rows"][0]["worst_relative_eigenvalue_error"], 1e-3);
  EXPECT_EQ(c["rows"][1]["stable"], false);
  EXPECT_EQ(c["rows"][1]["worst_relative_eigenvalue_error"], 0.25);
}

TEST(AmbFrequencyResponseResults, OptionalPartsFollowTheValue) {
  AmbFrequencyResponseStudyResults r = Sample();
  r.model.modal = false;
  r.modal_convergence.reset();
  r.spectral_abscissa_1_s = 0.0;  // on the axis: not asymptotically stable
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Set{"model", "stability", "closed_loop_modes", "sensitivity"}));
  EXPECT_EQ(Keys(j["model"]), (Set{"dofs", "closed_loop_states", "description", "speed_rpm"}));
  EXPECT_EQ(j["stability"]["stable"], false);
}

}  // namespace
}  // namespace design::study
