// The design_optimization kind with the Floquet evaluators on Configuration I read from files
// (studies/design/config1_floquet_pid.toml: ah64_config1_ncv.toml, the chain and the
// driveline it includes):
//  - the baseline's worst exponent and S equal the robust library's on the built-in
//    study::ConfigurationOneSpec() over the same refined box (the same files brought through
//    the design layer's parametric builder against the built-in reduced-model path);
//  - the optimiser improves on the Table 4.5 start;
//  - a Floquet evaluator without the U-joint chain or the box is refused at its key;
//  - the critical-set scheme: its optimum against the robust library's brute force, its journals
//    and stored verifications, a resume that replays them, and its refusal of a non-grid
//    objective.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "design/control/closed_loop.h"
#include "design/core/units.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"
#include "design/study/kinds.h"
#include "design/study/runner.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

std::string Shipped() {
  return std::string(DESIGN_SOURCE_DIR) + "/studies/design/config1_floquet_pid.toml";
}

using testing::ReadFile;
using testing::ScratchDir;

// The shipped file with `from` replaced by `to` (each must occur), written into `dir`, whose
// include is made absolute.
fs::path Edited(const fs::path& dir, std::vector<std::pair<std::string, std::string>> edits) {
  std::string s = ReadFile(Shipped());
  edits.push_back(
      {"\"../drivelines/", "\"" + std::string(DESIGN_SOURCE_DIR) + "/studies/drivelines/"});
  for (const auto& [from, to] : edits) {
    const std::size_t at = s.find(from);
    if (at == std::string::npos) throw std::runtime_error("not in the shipped file: " + from);
    s.replace(at, from.size(), to);
  }
  fs::create_directories(dir);
  const fs::path file = dir / "study.toml";
  std::ofstream(file) << s;
  return file;
}

// Runs the study file `file` into `out` on 2 threads, without plots (the caller asserts that it
// completed); `resume` continues the journals already there.
RunReport RunFile(const std::string& file, const fs::path& out, bool resume = false) {
  RunOptions o;
  o.output_dir = out.string();
  o.parallelism.num_threads = 2;
  o.plots.enabled = false;
  o.resume = resume;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(), file, o, progress);
}

// The "results" part of a run's results.json.
nlohmann::json Results(const RunReport& r) {
  return nlohmann::json::parse(ReadFile(r.results_json))["results"];
}

// The robust library's brute force on the built-in Configuration I (9 modes) under `chain`
// over the shipped file's box, refined at that design's combination speeds, every point at
// full accuracy: the reference a file-read driveline is checked against.
robust::RobustStabilityResult BuiltInBruteForce(const control::AxisControllerOptions& chain,
                                                std::size_t* points = nullptr) {
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;
  const robust::NcvAmbDriveline model(spec);
  const control::AmbFeedback fb = control::UniformFeedback(model.ambs(), chain);
  robust::OperatingBox box;
  box.speeds_rad_s = {0.0, 2500 * units::kRpmToRadPerS, 5000 * units::kRpmToRadPerS};
  box.torques_N_m = {0.0, 2500.0};
  box.misalignments_rad = {0.0, 8 * units::kPi / 180};
  const robust::OperatingBoxKinematics kin = robust::DesignBoxKinematics(
      model, fb, robust::ComputeBoxKinematics(model, box, {2}), box.speeds_rad_s);
  if (points != nullptr) *points = kin.box.size();
  floquet::FloquetOptions fo;
  fo.multiplier_tolerance = 1e-6;
  return robust::EvaluateRobustStabilityParallel(model, kin, fb, fo, {2});
}

class Config1FloquetStudy : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = ScratchDir("config1_floquet"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Config1FloquetStudy, BaselineEqualsTheBuiltInModelAndTheOptimumImprovesOnIt) {
  // A short run: one start (Table 4.5), a few evaluations, 9 modes (the fewest that keep the
  // bending pairs whole) for speed; the built-in model below is cut the same way.
  const fs::path file = Edited(dir_, {{"[uncertainty]", "[ncv]\nmodes = 9\n\n[uncertainty]"},
                                      {"starts = 2", "starts = 1"},
                                      {"max_evaluations = 30", "max_evaluations = 6"}});
  const RunReport r = RunFile(file.string(), dir_ / "out");
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  const nlohmann::json j = Results(r);

  std::size_t points = 0;
  const robust::RobustStabilityResult ref =
      BuiltInBruteForce(control::AxisControllerOptions{}, &points);

  const double base = j["baseline"]["worst_floquet_exponent_per_s"]["value"].get<double>();
  std::cout << "[ achieved ] baseline " << base << " 1/s vs built-in " << ref.worst_exponent_per_s
            << " 1/s over " << points << " points\n";
  EXPECT_NEAR(base, ref.worst_exponent_per_s, 1e-6 * std::abs(ref.worst_exponent_per_s));
  const double best = j["optimum"]["worst_floquet_exponent_per_s"]["value"].get<double>();
  EXPECT_LT(best, base);
  EXPECT_GE(j["optimum"]["levitation_margin"]["value"].get<double>(), 1.2 - 1e-9);
  // The torsion floor is reported, and the objective_at_floor warning fires exactly when the
  // optimum sits within 5 % of it.
  ASSERT_TRUE(j.contains("torsion_floor_per_s"));
  const double floor = j["torsion_floor_per_s"].get<double>();
  EXPECT_LT(floor, 0.0);
  const nlohmann::json all = nlohmann::json::parse(ReadFile(r.results_json));
  bool flagged = false;
  for (const nlohmann::json& w : all["warnings"])
    flagged = flagged || w["code"] == "objective_at_floor";
  EXPECT_EQ(flagged, std::abs(best - floor) <= 0.05 * std::abs(floor)) << best << " vs " << floor;
}

TEST_F(Config1FloquetStudy, AFloquetEvaluatorWithoutTheChainOrTheBoxIsRefusedAtItsKey) {
  auto error_of = [&](const fs::path& file) -> std::pair<std::string, std::string> {
    try {
      ValidateStudyFile(BuiltinStudies(), file.string());
    } catch (const StudyFileError& e) {
      return {e.key_path(), e.what()};
    }
    return {"", ""};
  };
  const auto no_box = error_of(Edited(dir_ / "a", {{"[uncertainty]", "[unused_box]"}}));
  EXPECT_EQ(no_box.first, "objective.evaluator") << no_box.second;
  EXPECT_NE(no_box.second.find("[uncertainty]"), std::string::npos) << no_box.second;
  // The driveline without its U-joint chain: the file the chain file includes.
  const auto no_chain =
      error_of(Edited(dir_ / "b", {{"ah64_config1_ncv.toml\"]", "ah64_config1.toml\"]"}}));
  EXPECT_EQ(no_chain.first, "objective.evaluator") << no_chain.second;
  EXPECT_NE(no_chain.second.find("[ncv]"), std::string::npos) << no_chain.second;
  // The temperature law of a file-read driveline is its materials': no per-degree keys in [ncv].
  const auto law = error_of(Edited(
      dir_ / "c",
      {{"[uncertainty]", "[ncv]\nbending_stiffness_percent_per_degF = -0.1\n\n[uncertainty]"}}));
  EXPECT_NE(law.second.find("bending_stiffness_percent_per_degF"), std::string::npos) << law.second;
}

// The shipped joint (kp, kd, w_eff) study reads; an AVC evaluator over a box with a standing
// speed is refused at its key.
TEST_F(Config1FloquetStudy, TheJointAvcStudyValidatesAndAStandingSpeedIsRefused) {
  const std::string avc = std::string(DESIGN_SOURCE_DIR) + "/studies/design/config1_avc_pid.toml";
  EXPECT_NO_THROW(ValidateStudyFile(BuiltinStudies(), avc));
  std::string text = ReadFile(avc);
  const std::string from = "speed_rpm = [3000, 4000, 4815]";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "speed_rpm = [0, 4815]");
  const std::string inc = "include = [\"config1_floquet_pid.toml\"]";
  text.replace(text.find(inc), inc.size(),
               "include = [\"" + std::string(DESIGN_SOURCE_DIR) +
                   "/studies/design/config1_floquet_pid.toml\"]");
  fs::create_directories(dir_);
  const fs::path file = dir_ / "avc.toml";
  std::ofstream(file) << text;
  try {
    ValidateStudyFile(BuiltinStudies(), file.string());
    ADD_FAILURE() << "a standing speed must be refused for the AVC evaluators";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.key_path(), "objective.evaluator") << e.what();
    EXPECT_NE(std::string(e.what()).find("speeds > 0"), std::string::npos) << e.what();
  }
}

// The critical-set scheme of the same problem ([driver] scheme = "critical_set"): the optimum's
// verified worst equals the robust library's brute force on the built-in model at the optimum's
// gains over that design's refined box; every round is journalled and every verification
// stored, and --resume replays both (a stored verification is read, not recomputed: one edited
// on disk comes back as edited).
// The vibration-against-current front (studies/design/config1_avc_pareto_smoke.toml, the smoke
// size of config1_avc_pareto.toml): every level meets its current level and the problem's
// constraints, and its verification - the same box, the Floquet multipliers integrated by
// Dormand-Prince 5(4) instead of the front's exponential RK4 / Magnus - gives the worst exponent
// to 1e-6 relative and meets every bound; the sequential reference (Table 4.5 gains, w_eff =
// 1000) is placed and verified, and its converged peak current exceeds the 2.5 A bias current.
TEST_F(Config1FloquetStudy, TheControlFrontIsVerifiedByAnotherFloquetIntegrator) {
  const std::string file =
      std::string(DESIGN_SOURCE_DIR) + "/studies/design/config1_avc_pareto_smoke.toml";
  const RunReport r = RunFile(file, dir_ / "front");
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  const nlohmann::json j = Results(r)["pareto"];
  ASSERT_EQ(j["levels"].size(), 2u);
  auto check = [](const nlohmann::json& q, const std::string& what) {
    const nlohmann::json& v = q["verification"];
    const double front = v["worst_floquet_exponent_per_s"]["front_value"].get<double>();
    const double again = v["worst_floquet_exponent_per_s"]["value"].get<double>();
    std::cout << "[ achieved ] " << what << ": worst exponent " << front << " 1/s, by DOPRI54 "
              << again << " (rel. " << std::abs(again / front - 1) << ")\n";
    EXPECT_NEAR(again / front, 1.0, 1e-6) << what;
    EXPECT_LE(again, -0.01) << what;
    EXPECT_TRUE(q["verified"].get<bool>()) << what;
    for (const char* e : {"avc_robust_convergence", "avc_worst_rms_vibration_m"}) {
      EXPECT_EQ(v[e]["value"], v[e]["front_value"]) << what << " " << e;  // same box, method
    }
  };
  for (const nlohmann::json& q : j["levels"]) {
    ASSERT_TRUE(q["feasible"].get<bool>()) << q["level"];
    EXPECT_LE(q["second"].get<double>(), q["level"].get<double>() * (1 + 1e-6));
    check(q, "level " + q["level"].dump());
  }
  ASSERT_EQ(j["references"].size(), 1u);
  const nlohmann::json& ref = j["references"][0];
  check(ref, "sequential design");
  EXPECT_GT(ref["verification"]["avc_worst_peak_current_A"]["value"].get<double>(), 2.5);
}

// The same front with the amplifier's stated limits as a constraint
// (studies/design/config1_avc_pareto_amplifier_smoke.toml): every level meets them in its
// verification, whose limit ratio is the largest of coil voltage, slew rate and coil power over
// the file's 150 V, 4 A/ms and 500 W (an invariant of the four evaluators); the sequential
// reference exceeds them and is reported unverified.
TEST_F(Config1FloquetStudy, TheAmplifierLimitedFrontMeetsTheStatedLimits) {
  const std::string file =
      std::string(DESIGN_SOURCE_DIR) + "/studies/design/config1_avc_pareto_amplifier_smoke.toml";
  const RunReport r = RunFile(file, dir_ / "amplifier");
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  const nlohmann::json j = Results(r)["pareto"];
  auto ratio = [](const nlohmann::json& q, const std::string& what) {
    const nlohmann::json& v = q["verification"];
    auto value = [&](const char* e) { return v[e]["value"].get<double>(); };
    const double expected = std::max({value("avc_worst_peak_coil_voltage_V") / 150.0,
                                      value("avc_worst_peak_slew_rate_A_per_s") / 4000.0,
                                      value("avc_worst_peak_coil_power_W") / 500.0});
    const double got = value("avc_worst_amplifier_limit_ratio");
    std::cout << "[ achieved ] " << what << ": amplifier limit ratio " << got << " ("
              << value("avc_worst_peak_coil_voltage_V") << " V, "
              << value("avc_worst_peak_slew_rate_A_per_s") << " A/s, "
              << value("avc_worst_peak_coil_power_W") << " W)\n";
    EXPECT_NEAR(got, expected, 1e-12 * expected) << what;
    return got;
  };
  ASSERT_EQ(j["levels"].size(), 2u);
  for (const nlohmann::json& q : j["levels"]) {
    ASSERT_TRUE(q["feasible"].get<bool>()) << q["level"];
    EXPECT_TRUE(q["verified"].get<bool>()) << q["level"];
    EXPECT_LE(ratio(q, "level " + q["level"].dump()), 1.0 + 1e-6);
  }
  ASSERT_EQ(j["references"].size(), 1u);
  EXPECT_GT(ratio(j["references"][0], "sequential design"), 1.0);
  EXPECT_FALSE(j["references"][0]["verified"].get<bool>());
}

TEST_F(Config1FloquetStudy, TheCriticalSetSchemeVerifiesJournalsAndResumes) {
  const fs::path file =
      Edited(dir_, {{"[uncertainty]", "[ncv]\nmodes = 9\n\n[uncertainty]"},
                    {"starts = 2", "starts = 1"},
                    {"max_evaluations = 30", "max_evaluations = 8"},
                    {"x_tolerance = 1e-3",
                     "x_tolerance = 1e-3\nscheme = \"critical_set\"\n\n[driver.critical_set]\n"
                     "initial_points = 4\npoints_added = 4\nagreement_tolerance = 1e-4\n"
                     "max_rounds = 2"}});
  const RunReport r = RunFile(file.string(), dir_ / "out");
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  const nlohmann::json j = Results(r);
  const nlohmann::json& cs = j["critical_set"];
  ASSERT_GE(cs["verifications"].get<int>(), 2) << cs;
  const double kp = j["variables"][0]["optimum"], kd = j["variables"][1]["optimum"];

  control::AxisControllerOptions c;
  c.pid.kp_A_m = kp;
  c.pid.kd_A_s_m = kd;
  const robust::RobustStabilityResult ref = BuiltInBruteForce(c);
  const double best = j["optimum"]["worst_floquet_exponent_per_s"]["value"].get<double>();
  std::cout << "[ achieved ] critical-set optimum kp " << kp << ", kd " << kd << ": " << best
            << " 1/s vs built-in brute force " << ref.worst_exponent_per_s << " 1/s\n";
  EXPECT_NEAR(best, ref.worst_exponent_per_s, 1e-6 * std::abs(ref.worst_exponent_per_s));
  EXPECT_LE(best, cs["start_full_grid_worst"].get<double>());

  // Journals and stored verifications; a resume replays them.
  const fs::path out = dir_ / "out";
  for (const nlohmann::json& round : cs["rounds"]) {
    EXPECT_TRUE(fs::exists(out / round["history"].get<std::string>()));
  }
  const fs::path start = out / "verification_full_box_thesis.json";
  ASSERT_TRUE(fs::exists(start));
  nlohmann::json stored = nlohmann::json::parse(ReadFile(start));
  const double edited = stored["worst"].get<double>() + 1.0;
  stored["worst"] = edited;
  std::ofstream(start) << stored.dump();
  const RunReport again = RunFile(file.string(), dir_ / "out", /*resume=*/true);
  ASSERT_EQ(again.status.code, StudyStatus::Code::kComplete) << again.status.message;
  const nlohmann::json k = Results(again);
  EXPECT_EQ(k["critical_set"]["start_full_grid_worst"].get<double>(), edited);
  EXPECT_EQ(k["replayed"], j["evaluations"]);  // every evaluation replayed, none computed
  EXPECT_EQ(k["evaluations"], 0);
  EXPECT_EQ(k["variables"][0]["optimum"].get<double>(), kp);
  EXPECT_EQ(k["variables"][1]["optimum"].get<double>(), kd);
}

TEST_F(Config1FloquetStudy, TheCriticalSetSchemeNeedsAGridObjective) {
  const fs::path file =
      Edited(dir_, {{"evaluator = \"worst_floquet_exponent_per_s\"",
                     "evaluator = \"levitation_margin\"\nsense = \"maximize\""},
                    {"x_tolerance = 1e-3", "x_tolerance = 1e-3\nscheme = \"critical_set\""}});
  try {
    ValidateStudyFile(BuiltinStudies(), file.string());
    ADD_FAILURE() << "a critical set needs a grid objective";
  } catch (const StudyFileError& e) {
    EXPECT_EQ(e.key_path(), "driver.scheme") << e.what();
    EXPECT_NE(std::string(e.what()).find("worst over the uncertainty grid"), std::string::npos)
        << e.what();
  }
}

// [[uncertainty.perturbations]]: an axis of relative perturbations is read into the settings
// (percent to fractions) and a bad one is refused at its key with what is allowed, before
// anything is computed.
TEST_F(Config1FloquetStudy, PerturbationAxesAreReadAndBadOnesRefusedAtTheirKey) {
  const std::string anchor = "refine_speeds = true";
  auto with = [&](const std::string& axis) {
    return Edited(dir_, {{anchor, anchor + "\n\n[[uncertainty.perturbations]]\n" + axis}});
  };
  EXPECT_NO_THROW(ValidateStudyFile(
      BuiltinStudies(), with("parameter = \"amb_gap\"\nrelative_percent = [-5, 0, 5]").string()));
  auto error_of = [&](const std::string& axis, std::string* key) -> std::string {
    try {
      ValidateStudyFile(BuiltinStudies(), with(axis).string());
    } catch (const StudyFileError& e) {
      *key = e.key_path();
      return e.what();
    }
    return "";
  };
  std::string key;
  std::string e = error_of("parameter = \"amb_wear\"\nrelative_percent = [0]", &key);
  EXPECT_EQ(key, "uncertainty.perturbations[0].parameter") << e;
  EXPECT_NE(e.find("amb_bias_current"), std::string::npos) << e;  // the allowed names
  e = error_of("parameter = \"load_inertia\"\nrelative_percent = [10, 0]", &key);
  EXPECT_EQ(key, "uncertainty.perturbations[0].relative_percent") << e;
  EXPECT_NE(e.find("ascending"), std::string::npos) << e;
  e = error_of("parameter = \"amb_bias_current\"\nrelative_percent = [-100, 0]", &key);
  EXPECT_EQ(key, "uncertainty.perturbations[0].relative_percent") << e;
  e = error_of(
      "parameter = \"amb_gap\"\nrelative_percent = [0]\n\n"
      "[[uncertainty.perturbations]]\nparameter = \"amb_gap\"\nrelative_percent = [5]",
      &key);
  EXPECT_EQ(key, "uncertainty.perturbations[1].parameter") << e;
}

}  // namespace
}  // namespace design::study
