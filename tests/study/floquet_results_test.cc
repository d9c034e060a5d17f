// The results.json form of a `floquet` study (ToJson(FloquetStudyResults)) is a faithful image
// of the typed value: every field under its key, a non-finite number as null, nothing else.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "design/study/results/floquet.h"
#include "result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Strings = std::set<std::string>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(FloquetResults, EveryFieldOfTheAnalysisIsWrittenUnderItsKey) {
  FloquetStudyResults r;
  r.states = 3;
  r.period_s = 0.25;
  floquet::FloquetResult& f = r.floquet.emplace();
  f.status = floquet::FloquetStatus::kVerdictDecided;
  f.message = "decided early";
  f.verdict = floquet::Verdict::kUnstable;
  f.max_real_exponent_per_s = 0.125;
  f.spectral_radius = 1.5;
  f.steps = 64;
  f.period_multiplicity = 2;
  f.estimated_multiplier_error = kNaN;  // unchecked: null
  floquet::FloquetMultiplier m;
  m.multiplier = {0.6, -0.8};
  m.exponent_per_s = {-0.1, 2.0};
  m.frequency_rad_s = 3.0;
  m.nominal_mode = 1;
  m.participation = 0.75;
  m.convergence_error = kNaN;
  f.multipliers = {m};

  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"estimated_multiplier_error", "max_real_exponent_per_s", "message",
                              "multipliers", "period_multiplicity", "period_s", "spectral_radius",
                              "states", "status", "steps_per_base_period", "summary", "verdict"}));
  EXPECT_EQ(j["states"], 3);
  EXPECT_EQ(j["period_s"], 0.25);
  EXPECT_EQ(j["status"], "verdict_decided");
  EXPECT_EQ(j["message"], "decided early");
  EXPECT_EQ(j["summary"], f.BriefReport());
  EXPECT_EQ(j["verdict"], "unstable");
  EXPECT_EQ(j["max_real_exponent_per_s"], 0.125);
  EXPECT_EQ(j["spectral_radius"], 1.5);
  EXPECT_EQ(j["steps_per_base_period"], 64);
  EXPECT_EQ(j["period_multiplicity"], 2);
  EXPECT_TRUE(j["estimated_multiplier_error"].is_null());
  ASSERT_EQ(j["multipliers"].size(), 1u);
  const nlohmann::json& mj = j["multipliers"][0];
  EXPECT_EQ(Keys(mj), (Strings{"abs", "convergence_error", "exponent_per_s", "frequency_rad_s",
                               "multiplier", "nominal_mode", "participation"}));
  EXPECT_EQ(mj["multiplier"], (std::vector<double>{0.6, -0.8}));
  EXPECT_DOUBLE_EQ(mj["abs"].get<double>(), 1.0);  // |0.6 - 0.8i|
  EXPECT_EQ(mj["exponent_per_s"], (std::vector<double>{-0.1, 2.0}));
  EXPECT_EQ(mj["frequency_rad_s"], 3.0);
  EXPECT_EQ(mj["nominal_mode"], 1);
  EXPECT_EQ(mj["participation"], 0.75);
  EXPECT_TRUE(mj["convergence_error"].is_null());
}

TEST(FloquetResults, AFrozenPhaseStudyWritesOnlyItsWorstCase) {
  FloquetStudyResults r;
  r.states = 2;
  r.period_s = 0.5;
  floquet::FrozenPhaseResult& f = r.frozen_phase.emplace();
  f.message = "90 phases";
  f.worst_phase_rad = 1.25;
  f.max_real_exponent_per_s = -0.5;
  f.verdict = floquet::Verdict::kStable;
  f.eigenvalues = {{-0.5, 1.0}};  // not reported

  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"frozen_phase", "period_s", "states"}));
  EXPECT_EQ(j["states"], 2);
  EXPECT_EQ(j["period_s"], 0.5);
  EXPECT_EQ(j["frozen_phase"], (nlohmann::json{{"message", "90 phases"},
                                               {"worst_phase_rad", 1.25},
                                               {"max_real_exponent_per_s", -0.5},
                                               {"verdict", "stable"}}));
}

TEST(FloquetResults, StatusAndVerdictNames) {
  const std::vector<std::pair<floquet::FloquetStatus, std::string>> statuses = {
      {floquet::FloquetStatus::kConverged, "converged"},
      {floquet::FloquetStatus::kVerdictDecided, "verdict_decided"},
      {floquet::FloquetStatus::kNotConverged, "not_converged"},
      {floquet::FloquetStatus::kFailed, "failed"}};
  for (const auto& [status, name] : statuses) {
    FloquetStudyResults r;
    r.floquet.emplace().status = status;
    EXPECT_EQ(ToJson(r)["status"], name);
  }
  EXPECT_EQ(FloquetVerdictName(floquet::Verdict::kStable), "stable");
  EXPECT_EQ(FloquetVerdictName(floquet::Verdict::kUnstable), "unstable");
  EXPECT_EQ(FloquetVerdictName(floquet::Verdict::kMarginal), "marginal");
}

}  // namespace
}  // namespace design::study
