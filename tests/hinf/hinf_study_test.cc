// The `hinf` study kind end to end: the shipped SLICOT-example study against Octave's γ (a
// number from Octave 7.3 / control 3.4.0, hinfsyn with tolgam 1e-6, recorded here) and against
// the library called directly; the regularised two-mass study; bad shapes refused at their key
// with file:line.

#include <gtest/gtest.h>

#include <Eigen/Dense>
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

// Octave 7.3.0, control 3.4.0: [K, N, GAM] = hinfsyn(P, 2, 2, 'gmax', 1000, 'tolgam', 1e-6).
constexpr double kOctaveGamma = 10.1842572923;
constexpr double kGammaTolerance = 1e-3;  // relative

TEST(HinfStudy, SlicotExampleMatchesOctaveAndTheLibrary) {
  const fs::path out = ScratchDir("hinf_study_slicot");
  const RunReport report = RunShippedStudy("studies/hinf/slicot_example.toml", out, 1);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "results.json"));
  const nlohmann::json& r = j.contains("results") ? j["results"] : j;
  ASSERT_EQ(r["status"], "ok") << r.dump(2);
  const double gamma = r["gamma"];
  EXPECT_NEAR(gamma, kOctaveGamma, kGammaTolerance * kOctaveGamma);
  EXPECT_TRUE(r["closed_loop_norm"]["within_gamma_bracket"].get<bool>());
  EXPECT_LT(r["closed_loop_norm"]["relative_difference"].get<double>(), 1e-8);
  EXPECT_LT(r["closed_loop_spectral_abscissa_per_s"].get<double>(), 0.0);
  EXPECT_EQ(ReadCsv(out / "controller_A.csv").rows.size(), 6u);
  EXPECT_EQ(ReadCsv(out / "closed_loop_sigma.csv").rows.size(), 300u);
  // The CSV and the JSON carry the same controller (round-trip precision).
  const Eigen::MatrixXd a_csv = [&] {
    const auto t = ReadCsv(out / "controller_A.csv");
    Eigen::MatrixXd m(6, 6);
    for (int i = 0; i < 6; ++i)
      for (int k = 0; k < 6; ++k)
        m(i, k) = t.rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
    return m;
  }();
  const auto& ak = r["controller"]["A"];
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 6; ++k)
      EXPECT_EQ(a_csv(i, k),
                ak[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)].get<double>());
  (void)report;
}

TEST(HinfStudy, TwoMassPlantIsRegularisedAndReportsTheEffect) {
  const fs::path out = ScratchDir("hinf_study_two_mass");
  RunShippedStudy("studies/hinf/two_mass_regularised.toml", out, 1);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out / "results.json"));
  const nlohmann::json& r = j.contains("results") ? j["results"] : j;
  ASSERT_EQ(r["status"], "ok") << r.dump(2);
  EXPECT_EQ(r["regularization"]["control_weight_used"].get<double>(), 0.01);
  EXPECT_EQ(r["regularization"]["measurement_noise_weight_used"].get<double>(), 0.01);
  const double gamma = r["gamma"], tenth = r["regularization"]["gamma_at_tenth_weights"];
  EXPECT_LE(tenth, gamma * (1 + 2 * kGammaTolerance));
  EXPECT_LE(r["closed_loop_norm"]["plant_as_given_ab13dd"].get<double>(), gamma);
}

TEST(HinfStudy, BadShapesAreRefusedAtTheirKey) {
  const std::string text =
      ReadFile(fs::path(DESIGN_SOURCE_DIR) / "studies/hinf/two_mass_regularised.toml");
  const fs::path dir = ScratchDir("hinf_study_bad");
  fs::create_directories(dir);
  auto error_of = [&](const std::string& from, const std::string& to) {
    return design::testing::ValidationErrorOfEdit(text, from, to, dir);
  };
  const auto b1 = error_of("B1 = [[0.0], [0.0], [0.0], [1.0]]", "B1 = [[0.0], [1.0]]");
  EXPECT_EQ(b1.first, "plant.B1") << b1.second;
  EXPECT_NE(b1.second.find("must be 4x"), std::string::npos) << b1.second;
  EXPECT_NE(b1.second.find("study.toml:"), std::string::npos) << b1.second;
  const auto d12 = error_of("[synthesis]", "D12 = [[1.0, 2.0]]\n[synthesis]");
  EXPECT_EQ(d12.first, "plant.D12") << d12.second;
  const auto reg = error_of("regularization = \"automatic\"", "regularization = \"sometimes\"");
  EXPECT_EQ(reg.first, "synthesis.regularization") << reg.second;
  const auto missing = error_of("C2 = [[0.0, 1.0, 0.0, 0.0]]", "");
  EXPECT_EQ(missing.first, "plant.C2") << missing.second;
}

}  // namespace
}  // namespace design::study
