// The design_optimization study kind end to end on studies/design/smoke.toml: what results.json
// says, the same answer on 1 and 2 threads, a resumed run replays every evaluation instead of
// recomputing, and an existing history is not overwritten without --resume.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "design/core/error.h"
#include "design/study/kinds.h"
#include "design/study/runner.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

std::string Smoke() { return std::string(DESIGN_SOURCE_DIR) + "/studies/design/smoke.toml"; }

RunReport RunSmoke(const fs::path& out, int threads, bool resume) {
  RunOptions o;
  o.output_dir = out.string();
  o.parallelism.num_threads = threads;
  o.plots.enabled = false;
  o.resume = resume;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(), Smoke(), o, progress);
}

nlohmann::json Results(const RunReport& r) {
  std::ifstream in(r.results_json);
  return nlohmann::json::parse(in)["results"];
}

class DesignOptimizationStudy : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("design_opt_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(DesignOptimizationStudy, SmokeFindsAFeasibleOptimumAndReportsBothDesigns) {
  const RunReport r = RunSmoke(dir_ / "a", 1, false);
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  const nlohmann::json j = Results(r);
  EXPECT_TRUE(j["feasible"].get<bool>());
  // Lighter than the 0.1143 m baseline, with the frequency bound active.
  EXPECT_LT(j["optimum"]["shaft_mass_kg"]["value"].get<double>(),
            j["baseline"]["shaft_mass_kg"]["value"].get<double>());
  EXPECT_NEAR(j["optimum"]["first_bending_frequency_Hz"]["value"].get<double>(), 80.0, 0.01);
  EXPECT_EQ(j["variables"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["variables"][0]["baseline"].get<double>(), 0.1143);
  EXPECT_EQ(j["starts"].size(), 2u);
  for (const char* f : {"history.csv", "evaluators.csv", "design_map.csv"}) {
    EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
  }
}

// The smoke study without its AMB-position variable and clearance constraint.
std::string WithoutAmbVariable(std::string text) {
  auto cut = [&](const std::string& from, const std::string& to) {
    const std::size_t a = text.find(from);
    const std::size_t b = text.find(to, a);
    if (a == std::string::npos || b == std::string::npos) return false;
    text.erase(a, b - a);
    return true;
  };
  EXPECT_TRUE(cut("[[variables]]\nname = \"x_amb\"", "[objective]"));
  EXPECT_TRUE(cut("[[constraints]]\nevaluator = \"amb_placement_clearance_m\"", "[driver]"));
  return text;
}

// The smoke study without its map (which applies to one optimisation) and its AMB variable.
std::string SmokeWithoutMapOrAmbVariable() {
  std::ifstream in(Smoke());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string base = ss.str();
  base.erase(base.find("[map]"));
  return WithoutAmbVariable(base);
}

RunReport RunText(const fs::path& dir, const std::string& name, const std::string& text,
                  bool resume = false) {
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".toml");
  std::ofstream(file) << text;
  RunOptions o;
  o.output_dir = (dir / name).string();
  o.parallelism.num_threads = 2;
  o.plots.enabled = false;
  o.resume = resume;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(), file.string(), o, progress);
}

// Study `text`, written as `name`.toml in `dir`, is refused with a message naming `what` and the
// file.
void ExpectRefused(const fs::path& dir, const std::string& name, const std::string& text,
                   const std::string& what) {
  try {
    RunText(dir, name, text);
    ADD_FAILURE() << name << " was accepted";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(what), std::string::npos) << m;
    EXPECT_NE(m.find(name + ".toml"), std::string::npos) << m;  // the file
  }
}

// [pareto]: the smoke tube's diameter for minimum mass against its first bending frequency at
// three levels. Each level's design must equal the single constrained optimisation of the same
// problem at that level (the kind's direct scheme with the frequency bound set to the level),
// the front must rise with the level, and a resumed run replays every level's history.
TEST_F(DesignOptimizationStudy, ParetoLevelsEqualTheSingleConstrainedOptimisations) {
  std::ifstream in(Smoke());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string base = ss.str();
  const std::size_t map = base.find("[map]");
  ASSERT_NE(map, std::string::npos);
  base.erase(map);  // the map applies to one optimisation
  base = WithoutAmbVariable(base);
  const std::string bound = "evaluator = \"first_bending_frequency_Hz\"\nmin = 80.0";
  ASSERT_NE(base.find(bound), std::string::npos);
  std::string front = base;
  front.replace(front.find("[[constraints]]\n" + bound), bound.size() + 16, "");
  front +=
      "[pareto]\nevaluator = \"first_bending_frequency_Hz\"\nsense = \"maximize\"\n"
      "scale = 10\nlevels = [60, 80, 100]\n";
  const RunReport r = RunText(dir_, "front", front);
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  const nlohmann::json j = Results(r)["pareto"];
  ASSERT_EQ(j["levels"].size(), 3u);
  double previous = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const nlohmann::json& q = j["levels"][i];
    const double level = q["level"].get<double>();
    ASSERT_TRUE(q["feasible"].get<bool>()) << level;
    EXPECT_FALSE(q["dominated"].get<bool>()) << level;
    EXPECT_NEAR(q["second"].get<double>(), level, 1e-3 * level);
    EXPECT_GT(q["objective"].get<double>(), previous);
    previous = q["objective"].get<double>();
    std::string single = base;
    single.replace(single.find(bound), bound.size(),
                   "evaluator = \"first_bending_frequency_Hz\"\nmin = " + std::to_string(level));
    const RunReport one = RunText(dir_, "single" + std::to_string(i), single);
    ASSERT_EQ(one.status.code, StudyStatus::Code::kComplete) << one.status.message;
    const double od = Results(one)["variables"][0]["optimum"].get<double>();
    EXPECT_NEAR(q["variables"]["od"].get<double>() / od, 1.0, 1e-6) << level;
  }
  EXPECT_TRUE(fs::exists(dir_ / "front" / "pareto.csv"));
  const RunReport again = RunText(dir_, "front", front, true);
  ASSERT_EQ(again.status.code, StudyStatus::Code::kComplete) << again.status.message;
  const nlohmann::json k = Results(again)["pareto"];
  EXPECT_EQ(k["evaluations"].get<std::size_t>(), 0u);
  EXPECT_EQ(k["replayed"].get<std::size_t>(), j["evaluations"].get<std::size_t>());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(k["levels"][i]["variables"], j["levels"][i]["variables"]) << i;
  }
}

// [pareto.verify] and [pareto.reference] from the study file: the smoke tube's front against its
// first bending frequency with the frequency verified (the same evaluator, so the recorded value
// must equal the front's and meet the level) and the baseline tube (0.1143 m) as the reference,
// whose mass must be the tube formula's; pareto.csv carries the verification columns.
TEST_F(DesignOptimizationStudy, ParetoVerificationAndReferenceAreRecorded) {
  std::string base = SmokeWithoutMapOrAmbVariable();
  const std::string bound =
      "[[constraints]]\nevaluator = \"first_bending_frequency_Hz\"\nmin = 80.0";
  ASSERT_NE(base.find(bound), std::string::npos);
  base.replace(base.find(bound), bound.size(), "");
  const std::string front =
      base +
      "[pareto]\nevaluator = \"first_bending_frequency_Hz\"\nsense = \"maximize\"\n"
      "scale = 10\nlevels = [60, 100]\n"
      "[pareto.verify]\nevaluators = [\"first_bending_frequency_Hz\", \"shaft_mass_kg\"]\n"
      "[pareto.reference]\nlabel = \"the file's tube\"\nod_m = 0.1143\n";
  const RunReport r = RunText(dir_, "verified", front);
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  const nlohmann::json j = Results(r)["pareto"];
  ASSERT_EQ(j["levels"].size(), 2u);
  for (const nlohmann::json& q : j["levels"]) {
    EXPECT_TRUE(q["verified"].get<bool>());
    const nlohmann::json& f = q["verification"]["first_bending_frequency_Hz"];
    EXPECT_EQ(f["value"].get<double>(), q["second"].get<double>());
    EXPECT_EQ(f["bound"].get<double>(), q["level"].get<double>());
    EXPECT_TRUE(f["met"].get<bool>());
    EXPECT_TRUE(q["verification"]["shaft_mass_kg"]["bound"].is_null());
  }
  ASSERT_EQ(j["references"].size(), 1u);
  const double ro = 0.1143 / 2, ri = ro - 1.651e-3;
  EXPECT_NEAR(j["references"][0]["objective"].get<double>() /
                  (2800 * 3.14159265358979323846 * (ro * ro - ri * ri) * 3.0),
              1.0, 1e-12);
  std::ifstream csv(dir_ / "verified" / "pareto.csv");
  std::string header, line;
  while (std::getline(csv, line)) {
    if (!line.empty() && line[0] != '#') {
      header = line;
      break;
    }
  }
  EXPECT_NE(header.find("verified,verify_first_bending_frequency_Hz,verify_shaft_mass_kg"),
            std::string::npos)
      << header;
}

// [sensitivity] with [sensitivity.at]: the smoke tube at a given diameter, the density of its
// material perturbed: the mass's elasticity is 1 and the frequency's -1/2 (closed forms; the
// library test checks the derivatives), sensitivity.csv is written; and bad input names its key.
TEST_F(DesignOptimizationStudy, SensitivityAtAGivenDesignAndItsBadInput) {
  std::string base = SmokeWithoutMapOrAmbVariable();
  const std::string text = base +
                           "[sensitivity]\nparameters = [\"material_density:aluminium\"]\n"
                           "relative_step = 0.01\n[sensitivity.at]\nod_m = 0.1\n";
  const RunReport r = RunText(dir_, "sens", text);
  ASSERT_EQ(r.status.code, StudyStatus::Code::kComplete) << r.status.message;
  const nlohmann::json j = Results(r)["sensitivity"];
  ASSERT_EQ(j["parameters"].size(), 1u);
  const nlohmann::json& v = j["parameters"][0]["values"];
  EXPECT_NEAR(v["shaft_mass_kg"]["elasticity"].get<double>(), 1.0, 1e-10);
  EXPECT_NEAR(v["first_bending_frequency_Hz"]["elasticity"].get<double>(), -0.5, 1e-4);
  EXPECT_TRUE(fs::exists(dir_ / "sens" / "sensitivity.csv"));
  // Bad input: the message names the key and the allowed range or the known names.
  std::string outside = text;
  outside.replace(outside.find("od_m = 0.1\n"), 11, "od_m = 0.3\n");
  ExpectRefused(dir_, "outside", outside, "[0.05, 0.2] m");
  std::string unknown = text;
  unknown.replace(unknown.find("material_density:aluminium"), 26, "material_density:steel");
  ExpectRefused(dir_, "unknown", unknown, "no material called 'steel'");
  ExpectRefused(dir_, "with_pareto",
                text + "[pareto]\nevaluator = \"first_bending_frequency_Hz\"\nlevels = [60]\n",
                "[sensitivity.at] evaluates one given design");
}

// [pareto.verify.avc_time_domain] (the avc_* levels simulated in the time domain): σ, which is
// not simulated, is refused there, and a key outside its range names the key, the range and the
// file (the run itself: ParetoVerification.TheAvcEvaluatorsAreVerifiedInTheTimeDomainAt...).
TEST_F(DesignOptimizationStudy, TimeDomainVerificationRefusesSigmaAndBadKeys) {
  std::string base = SmokeWithoutMapOrAmbVariable();
  const std::string front = base +
                            "[pareto]\nevaluator = \"first_bending_frequency_Hz\"\n"
                            "sense = \"maximize\"\nlevels = [60]\n";
  ExpectRefused(dir_, "sigma",
                front +
                    "[pareto.verify]\nevaluators = [\"avc_robust_convergence\"]\n"
                    "[pareto.verify.avc_time_domain]\n",
                "avc_robust_convergence is not simulated");
  ExpectRefused(dir_, "updates",
                front +
                    "[pareto.verify]\nevaluators = [\"avc_worst_rms_vibration_m\"]\n"
                    "[pareto.verify.avc_time_domain]\nupdates = 1\n",
                "updates");
}

TEST_F(DesignOptimizationStudy, SameOptimumOnOneAndTwoThreads) {
  const nlohmann::json one = Results(RunSmoke(dir_ / "one", 1, false));
  const nlohmann::json two = Results(RunSmoke(dir_ / "two", 2, false));
  for (std::size_t k = 0; k < one["variables"].size(); ++k) {
    EXPECT_EQ(one["variables"][k]["optimum"].get<double>(),
              two["variables"][k]["optimum"].get<double>());
  }
  EXPECT_EQ(one["optimum"], two["optimum"]);
  EXPECT_EQ(one["evaluations"], two["evaluations"]);
}

TEST_F(DesignOptimizationStudy, ResumeReplaysTheHistoryAndARunWithoutResumeKeepsIt) {
  const nlohmann::json first = Results(RunSmoke(dir_ / "r", 1, false));
  // Without --resume the history is not overwritten.
  EXPECT_THROW(RunSmoke(dir_ / "r", 1, false), InputError);
  fs::remove(dir_ / "r" / "results.json");
  const nlohmann::json again = Results(RunSmoke(dir_ / "r", 1, true));
  EXPECT_EQ(again["evaluations"].get<std::size_t>(), 0u);  // nothing recomputed
  EXPECT_EQ(again["replayed"].get<std::size_t>(), first["evaluations"].get<std::size_t>());
  EXPECT_EQ(again["optimum"], first["optimum"]);
}

// smoke.toml with its [driver] table replaced by `driver`, written into `dir`.
fs::path WithDriver(const fs::path& dir, const std::string& driver) {
  std::ifstream in(Smoke());
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::size_t from = s.find("[driver]"), to = s.find("[map]");
  s.replace(from, to - from, driver + "\n\n");
  fs::create_directories(dir);
  const fs::path file = dir / "study.toml";
  std::ofstream(file) << s;
  return file;
}

// Ipopt (central differences) from the study file reaches the optimum COBYLA finds.
TEST_F(DesignOptimizationStudy, IpoptFromTheStudyFileReachesTheSameOptimum) {
  const nlohmann::json cobyla = Results(RunSmoke(dir_ / "cobyla", 2, false));
  RunOptions o;
  o.output_dir = (dir_ / "ipopt").string();
  o.parallelism.num_threads = 2;
  o.plots.enabled = false;
  SilentProgress progress;
  const fs::path file = WithDriver(
      dir_, "[driver]\nalgorithm = \"ipopt\"\nmax_evaluations = 200\ntolerance = 1e-9\n");
  const nlohmann::json ipopt = Results(RunStudyFile(BuiltinStudies(), file.string(), o, progress));
  EXPECT_NE(ipopt["driver"].get<std::string>().find("Ipopt"), std::string::npos);
  ASSERT_TRUE(ipopt["feasible"].get<bool>()) << ipopt["message"];
  const double mc = cobyla["optimum"]["shaft_mass_kg"]["value"];
  const double mi = ipopt["optimum"]["shaft_mass_kg"]["value"];
  std::cout << "[ achieved ] Ipopt " << mi << " kg vs COBYLA " << mc << " kg\n";
  EXPECT_NEAR(mi / mc, 1.0, 1e-3);
}

// Every results.json carries a warnings list; a run cut short by its budget says so there.
TEST_F(DesignOptimizationStudy, WarningsListWhatWouldPassUnflagged) {
  RunOptions o;
  o.output_dir = (dir_ / "short").string();
  o.plots.enabled = false;
  SilentProgress progress;
  const fs::path file = WithDriver(dir_, "[driver]\nmax_evaluations = 3\n");
  const RunReport r = RunStudyFile(BuiltinStudies(), file.string(), o, progress);
  std::ifstream in(r.results_json);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j["warnings"].is_array());
  bool budget = false;
  for (const nlohmann::json& w : j["warnings"]) budget = budget || w["code"] == "budget";
  EXPECT_TRUE(budget) << j["warnings"];
  // A full run of the same file: the list is there and empty (no bound, budget or grid end).
  std::ifstream full(RunSmoke(dir_ / "full", 1, false).results_json);
  const nlohmann::json jf = nlohmann::json::parse(full);
  ASSERT_TRUE(jf["warnings"].is_array());
  EXPECT_TRUE(jf["warnings"].empty()) << jf["warnings"];
}

TEST_F(DesignOptimizationStudy, DriverKeysOfAnotherAlgorithmAreRefused) {
  auto error_of = [&](const std::string& driver) -> std::string {
    try {
      ValidateStudyFile(BuiltinStudies(), WithDriver(dir_, driver).string());
    } catch (const StudyFileError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of("[driver]\nalgorithm = \"slsqp\"\ndifference_step = 1e-5"), "");
  const std::string tol = error_of("[driver]\nalgorithm = \"cobyla\"\ntolerance = 1e-9");
  EXPECT_NE(tol.find("tolerance"), std::string::npos) << tol;
  EXPECT_NE(tol.find("ipopt"), std::string::npos) << tol;
  const std::string step = error_of("[driver]\ndifference_step = 1e-5");
  EXPECT_NE(step.find("difference_step"), std::string::npos) << step;
  const std::string range = error_of("[driver]\nalgorithm = \"ipopt\"\ndifference_step = 0.5");
  EXPECT_NE(range.find("0.1"), std::string::npos) << range;
}

}  // namespace
}  // namespace design::study
