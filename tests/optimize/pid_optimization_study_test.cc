// The `pid_optimization` study kind end to end on studies/optimize/smoke.toml (8 modes, a
// 3 x 2 x 2 box, two short COBYLA starts, two active-set rounds):
//  - the run completes and says how many full-box verifications it took;
//  - the optimised design is at least as good as the start (Table 4.5) by the study's own
//    objective F = worst/σ + w·peak, re-evaluated here from library calls (the Floquet stability
//    of each critical point and control::AxisSensitivities), not through the study's evaluator;
//  - the full-box verdict of the optimum agrees with robust::EvaluateRobustStability over the
//    same box (a second code path: the library's box loop instead of the study's sweep);
//  - a second run with --resume re-evaluates nothing and gives the same optimum;
//  - 1 and 2 threads give identical results.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "design/control/frequency_response.h"
#include "design/core/units.h"
#include "design/robust/robust_stability.h"
#include "design/study/runner.h"
#include "design/study/study_kind.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;

// The smoke file's settings the independent re-evaluation needs.
constexpr double kExponentScale = 0.01;   // [objective] default exponent_scale_per_s
constexpr double kTieBreakWeight = 0.01;  // [objective] default tie_break_weight
constexpr double kTwoPi = 6.28318530717958647692;
// F must not get worse; equality is allowed (the start may already be optimal).
constexpr double kObjectiveSlack = 1e-12;
// The re-evaluated F is the same computation in a different order of calls: bit-identical up to
// round-off of the sum.
constexpr double kReEvaluationTolerance = 1e-9;

std::string Read(const fs::path& p) {
  std::ifstream is(p);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

RunReport RunSmoke(const fs::path& out, int threads, bool resume) {
  RunOptions options;
  options.output_dir = out.string();
  options.parallelism.num_threads = threads;
  options.plots.enabled = false;
  options.resume = resume;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(),
                      std::string(DESIGN_SOURCE_DIR) + "/studies/optimize/smoke.toml", options,
                      progress);
}

nlohmann::json Results(const RunReport& r) {
  return nlohmann::json::parse(Read(r.results_json))["results"];
}

// The smoke file's box and driveline, built here from the library.
robust::OperatingBox SmokeBox() {
  robust::OperatingBox box;
  box.speeds_rad_s = {1000 * units::kRpmToRadPerS, 3000 * units::kRpmToRadPerS,
                      4815 * units::kRpmToRadPerS};
  box.torques_N_m = {0.0, 2500.0};
  box.misalignments_rad = {0.0, 8.0 * units::kDegToRad};
  return box;
}

struct Reevaluated {
  double worst{0.0};
  double peak{0.0};
  double objective{0.0};
};

// F of a design over the critical set listed in results.json, from library calls.
Reevaluated Reevaluate(const robust::NcvAmbDriveline& d, const robust::OperatingBoxKinematics& kin,
                       const nlohmann::json& set, double kp, double kd, double ki) {
  control::AxisControllerOptions c;
  c.pid.kp_A_m = kp;
  c.pid.kd_A_s_m = kd;
  c.pid.ki_A_m_s = ki;
  const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), c);
  floquet::FloquetOptions fo;
  fo.multiplier_tolerance = 1e-6;
  robust::StabilityWorkspace ws;
  Reevaluated r;
  r.worst = -HUGE_VAL;
  for (const nlohmann::json& p : set) {
    const std::size_t k = p["case"].get<std::size_t>();
    robust::DrivelineOperatingPoint op;
    op.speed_rad_s = p["speed_rad_s"].get<double>();
    op.load_torque_N_m = kin.cases[k].load_torque_N_m;
    op.misalignment_v_rad = kin.cases[k].misalignment_v_rad;
    op.misalignment_w_rad = kin.cases[k].misalignment_w_rad;
    const robust::PointStability s =
        robust::EvaluatePointStability(d.Plant(op, kin.cases[k]), fb, fo, &ws);
    r.worst = std::max(r.worst, s.max_real_exponent_per_s);
  }
  const control::ClosedLoop loop = control::AssembleClosedLoop(d.NominalPlant(0.0), fb);
  r.peak = control::AxisSensitivities(loop, control::LogSpace(kTwoPi * 1.0, kTwoPi * 2000.0, 300))
               .worst_peak_magnitude;
  r.objective = r.worst / kExponentScale + kTieBreakWeight * r.peak;
  return r;
}

TEST(PidOptimizationStudy, SmokeRunImprovesTheStartResumesWithoutWorkAndIsThreadInvariant) {
  const fs::path dir = fs::temp_directory_path() / ("pid_opt_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const RunReport one = RunSmoke(dir / "one", 1, false);
  ASSERT_EQ(one.status.code, StudyStatus::Code::kComplete) << one.status.message;
  const nlohmann::json r = Results(one);
  // The one-point initial set misses the optimum's worst point: the loop adds points and runs a
  // second round, which agrees (start design + 2 rounds = 3 full-box verifications).
  ASSERT_EQ(r["rounds"].size(), 2u);
  EXPECT_EQ(r["full_box_verifications"].get<int>(), 3);
  EXPECT_TRUE(r["verification_agreed"].get<bool>());
  EXPECT_GT(r["critical_set"].size(), 1u);
  ASSERT_GT(r["evaluations"].get<int>(), 0);

  // Independent re-evaluation of the objective of both designs over the final critical set.
  robust::NcvAmbDrivelineSpec spec = robust::ConfigurationOneSpec();
  spec.num_modes = 8;
  const robust::NcvAmbDriveline d(spec);
  const robust::OperatingBoxKinematics kin = robust::ComputeBoxKinematics(d, SmokeBox());
  const nlohmann::json& th = r["thesis_design"];
  const nlohmann::json& op = r["optimised_design"];
  const Reevaluated ft =
      Reevaluate(d, kin, r["critical_set"], th["kp_A_m"], th["kd_A_s_m"], th["ki_A_m_s"]);
  const Reevaluated fo =
      Reevaluate(d, kin, r["critical_set"], op["kp_A_m"], op["kd_A_s_m"], op["ki_A_m_s"]);
  EXPECT_LE(fo.objective, ft.objective + kObjectiveSlack)
      << "optimised F " << fo.objective << " vs start F " << ft.objective;
  EXPECT_NEAR(fo.objective, op["critical_set"]["objective_F"].get<double>(),
              kReEvaluationTolerance * std::abs(fo.objective));
  EXPECT_NEAR(ft.objective, th["critical_set"]["objective_F"].get<double>(),
              kReEvaluationTolerance * std::abs(ft.objective));
  // The optimum meets its constraints as the library computes them.
  EXPECT_LE(fo.peak, 3.0);
  for (const nlohmann::json& c : op["constraints"]) EXPECT_FALSE(c["violated"].get<bool>()) << c;

  // Full box of the optimum: the library's own box loop over the same (unrefined) box.
  {
    control::AxisControllerOptions c;
    c.pid.kp_A_m = op["kp_A_m"];
    c.pid.kd_A_s_m = op["kd_A_s_m"];
    c.pid.ki_A_m_s = op["ki_A_m_s"];
    robust::RobustStabilityOptions ro;
    ro.floquet.multiplier_tolerance = 1e-6;
    robust::StabilityWorkspace ws;
    const robust::RobustStabilityResult rr =
        robust::EvaluateRobustStability(d, kin, control::UniformFeedback(d.ambs(), c), ro, &ws);
    EXPECT_EQ(rr.index, op["full_box"]["robust_stability_index_S"].get<double>());
    EXPECT_EQ(rr.worst_exponent_per_s, op["full_box"]["worst_exponent_per_s"].get<double>());
  }

  // Resume: nothing is evaluated again, and the answer is the same.
  const RunReport again = RunSmoke(dir / "one", 1, true);
  ASSERT_EQ(again.status.code, StudyStatus::Code::kComplete) << again.status.message;
  const nlohmann::json ra = Results(again);
  EXPECT_EQ(ra["evaluations"].get<int>(), 0);
  EXPECT_EQ(ra["replayed"].get<int>(), r["evaluations"].get<int>());
  EXPECT_EQ(ra["optimised_design"]["kp_A_m"], op["kp_A_m"]);
  EXPECT_EQ(ra["optimised_design"]["kd_A_s_m"], op["kd_A_s_m"]);

  // Two threads: identical designs, margins and tables.
  const RunReport two = RunSmoke(dir / "two", 2, false);
  ASSERT_EQ(two.status.code, StudyStatus::Code::kComplete) << two.status.message;
  const nlohmann::json r2 = Results(two);
  for (const char* design : {"thesis_design", "optimised_design"}) {
    nlohmann::json a = r[design], b = r2[design];
    EXPECT_EQ(a, b) << design;
  }
  EXPECT_EQ(r["critical_set"], r2["critical_set"]);
  EXPECT_EQ(r["full_box_verifications"], r2["full_box_verifications"]);
  for (const char* f :
       {"full_box_thesis.csv", "full_box_round1.csv", "full_box_round2.csv", "gain_map.csv"}) {
    ASSERT_TRUE(fs::exists(dir / "one" / f)) << f;
    EXPECT_EQ(Read(dir / "one" / f), Read(dir / "two" / f)) << f << " differs between threads";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace design::study
