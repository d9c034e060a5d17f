// The `config2_hinf` study end to end on the shipped studies/hinf/fmc_config2.toml: the
// invariants of what it writes (γ bounds the loop's ‖G_qp‖, two norm methods agree, the
// small-gain bound lies below the exact margins at every speed, every margin confirmed by the
// direct eigenvalue checks inside/outside, the controller CSV = JSON), and a bad key refused
// with file:line. The numbers themselves are validated in tests/parametric/config2_hinf_test.cc.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "design/study/input.h"
#include "design/study/runner.h"
#include "design/study/study_kind.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;
using design::testing::ReadCsv;
using design::testing::ReadFile;
using design::testing::RunShippedStudy;
using design::testing::ScratchDir;

TEST(Config2HinfStudy, ShippedStudyIsCertifiedAndConfirmedAtEverySpeed) {
  const fs::path out = ScratchDir("config2_hinf_study");
  RunShippedStudy("studies/hinf/fmc_config2.toml", out, 1);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "results.json"));
  const nlohmann::json& r = j.contains("results") ? j["results"] : j;
  ASSERT_EQ(r["synthesis"]["status"], "ok") << r["synthesis"].dump(2);
  EXPECT_EQ(r["model"]["states"], 20);
  const double gamma = r["synthesis"]["gamma_per_degF"];
  const nlohmann::json& d = r["design"];
  const double norm = d["gqp_norm_per_degF"];
  EXPECT_LE(norm, gamma * (1 + 1e-9));
  EXPECT_NEAR(norm / d["gqp_norm_hamiltonian_bisection_per_degF"].get<double>(), 1, 1e-6);
  EXPECT_NEAR(d["dT_stab_degF"].get<double>() * norm, 1, 1e-12);
  EXPECT_LE(r["synthesis"]["gamma_at_tenth_weights_per_degF"].get<double>(), gamma * (1 + 2e-3));
  EXPECT_TRUE(d["confirmed"].get<bool>()) << d["message"];
  EXPECT_TRUE(r["all_confirmed"].get<bool>());
  ASSERT_EQ(r["vs_speed"].size(), 7u);
  for (const auto& g : r["vs_speed"]) {
    SCOPED_TRACE(g["speed_rpm"].get<double>());
    EXPECT_LT(g["nominal_spectral_abscissa_per_s"].get<double>(), 0);
    const double bound = g["dT_stab_degF"];
    EXPECT_LE(bound, g["exact_margin_lft_hot_degF"].get<double>());
    EXPECT_LE(bound, g["exact_margin_lft_cold_degF"].get<double>());
    EXPECT_LE(g["dT_stab_structural_factorisation_degF"].get<double>(),
              g["exact_margin_lft_hot_degF"].get<double>());
    EXPECT_LT(g["checks"]["lft_hot_inside"].get<double>(), 0);
    EXPECT_GE(g["checks"]["lft_hot_outside"].get<double>(), 0);
    EXPECT_LT(g["checks"]["direct_hot_inside"].get<double>(), 0);
    EXPECT_GE(g["checks"]["direct_hot_outside"].get<double>(), 0);
  }
  // The controller: 20 states, 6 sensors in, 6 currents out; CSV and JSON agree.
  const auto a = ReadCsv(out / "controller_A.csv");
  ASSERT_EQ(a.rows.size(), 20u);
  const auto& ak = r["controller_si"]["A"];
  for (std::size_t i = 0; i < 20; ++i) {
    for (std::size_t k = 0; k < 20; ++k) EXPECT_EQ(a.rows[i][k], ak[i][k].get<double>());
  }
  EXPECT_EQ(ReadCsv(out / "controller_B.csv").rows.size(), 20u);
  EXPECT_EQ(ReadCsv(out / "controller_C.csv").rows.size(), 6u);
  EXPECT_EQ(ReadCsv(out / "margins_vs_speed.csv").rows.size(), 7u);
  EXPECT_TRUE(r["thesis"]["gamma"].get<std::string>().find("withheld") != std::string::npos);
}

TEST(Config2HinfStudy, BadSettingsAreRefusedAtTheirKey) {
  std::string text = ReadFile(fs::path(DESIGN_SOURCE_DIR) / "studies/hinf/fmc_config2.toml");
  const std::string include = "include = [\"../drivelines/fmc_config2.toml\"]";
  const std::size_t at = text.find(include);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, include.size(),
               "include = [\"" +
                   (fs::path(DESIGN_SOURCE_DIR) / "studies/drivelines/fmc_config2.toml").string() +
                   "\"]");
  const fs::path dir = ScratchDir("config2_hinf_bad");
  fs::create_directories(dir);
  auto error_of = [&](const std::string& from, const std::string& to) {
    return design::testing::ValidationErrorOfEdit(text, from, to, dir);
  };
  const auto modes = error_of("num_modes = 10", "num_modes = 0");
  EXPECT_EQ(modes.first, "settings.num_modes") << modes.second;
  EXPECT_NE(modes.second.find("study.toml:"), std::string::npos) << modes.second;
  const auto speed = error_of("design_speed_rpm = 4815", "design_speed_rpm = -1");
  EXPECT_EQ(speed.first, "settings.design_speed_rpm") << speed.second;
  const auto weight = error_of("control_weight = 1e-4", "control_weight = -1");
  EXPECT_EQ(weight.first, "synthesis.control_weight") << weight.second;
}

}  // namespace
}  // namespace design::study
