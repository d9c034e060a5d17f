// The `pid_optimization` study kind end to end on studies/optimize/smoke.toml (9 modes, a
// 3 x 2 x 2 box, two short COBYLA starts, two active-set rounds):
//  - the run completes and says how many full-box verifications it took;
//  - the optimised design is at least as good as the start (Table 4.5) by the study's own
//    objective F = worst/σ + w·peak, re-evaluated here from library calls (the Floquet stability
//    of each critical point and control::AxisSensitivities), not through the study's evaluator;
//  - the full-box verdict of the optimum agrees with robust::EvaluateRobustStability over the
//    same box (a second code path: the library's box loop instead of the study's sweep);
//  - a second run with --resume re-evaluates nothing and gives the same optimum;
//  - 1 and 2 threads give identical results;
//  - the nominal checks ([imbalance], [frequency_placement], the optional constraints) are wired:
//    the reported peak-current/force ratios and frequency separation of both designs equal the
//    library's evaluators on a driveline built here, the constraints appear in the optimiser's
//    report with those values, and bad keys name file, key and the allowed range;
//  - [map] over = "full_box": every cell is robust::EvaluateRobustStability of that design over
//    its own refined box (built in the test), the start design's cell is the study's own
//    verification of it (a different code path: a per-point sweep), a resumed run computes no
//    map design again; with verdict_only the map equals robust::ComputeGainMap with the same
//    early stop (robust flags, S, Floquet analyses per design);
//  - the shipped study files validate.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "design/control/closed_loop.h"
#include "design/control/closed_loop_modes.h"
#include "design/control/frequency_response.h"
#include "design/core/units.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"
#include "design/study/input.h"
#include "design/study/runner.h"
#include "design/study/study_kind.h"
#include "reported_design.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;
using testing::Csv;
using testing::ReadCsv;
using testing::ReadFile;

// The smoke file's settings the independent re-evaluation needs.
constexpr double kExponentScale = 0.01;   // [objective] default exponent_scale_per_s
constexpr double kTieBreakWeight = 0.01;  // [objective] default tie_break_weight
constexpr double kTwoPi = 6.28318530717958647692;
// F must not get worse; equality is allowed (the start may already be optimal).
constexpr double kObjectiveSlack = 1e-12;
// The re-evaluated F is the same computation in a different order of calls: bit-identical up to
// round-off of the sum.
constexpr double kReEvaluationTolerance = 1e-9;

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
  return nlohmann::json::parse(ReadFile(r.results_json))["results"];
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
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;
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

  // The refined sensitivity peak reported beside the criterion: never below the grid's maximum
  // (it starts from it), the 1 Hz-2 kHz grid's end flagged by a warning for each such design.
  int grid_end_designs = 0;
  for (const nlohmann::json* design : {&th, &op}) {
    const nlohmann::json& refined = (*design)["peak_sensitivity_refined"];
    ASSERT_TRUE(refined.is_object());
    EXPECT_GE(refined["value"].get<double>(), (*design)["peak_sensitivity"].get<double>());
    grid_end_designs += refined["at_grid_end"].get<bool>() ? 1 : 0;
  }
  int grid_end_warnings = 0;
  const nlohmann::json whole = nlohmann::json::parse(ReadFile(one.results_json));
  for (const nlohmann::json& w : whole["warnings"]) {
    grid_end_warnings += w["code"] == "peak_at_grid_end" ? 1 : 0;
  }
  EXPECT_EQ(grid_end_warnings, grid_end_designs);

  // Full box of the optimum: the library's own box loop over the same (unrefined) box.
  {
    const robust::RobustStabilityResult rr = testing::ReportedFullBox(d, kin, op);
    EXPECT_EQ(rr.index, op["full_box"]["robust_stability_index_S"].get<double>());
    EXPECT_EQ(rr.worst_exponent_per_s, op["full_box"]["worst_exponent_per_s"].get<double>());
  }

  // convergence.csv is the rounds' journals: one row per evaluation, and the last best feasible
  // F of each round is the F that round reports for its optimum (the best feasible point any
  // start evaluated).
  {
    const Csv c = ReadCsv(dir / "one" / "convergence.csv");
    EXPECT_EQ(c.rows.size(), r["evaluations"].get<std::size_t>());
    for (const nlohmann::json& round : r["rounds"]) {
      const std::string tag = "round" + std::to_string(round["round"].get<int>());
      const std::size_t best = c.Column(tag + "_best_feasible_F");
      double last = std::nan("");
      for (const std::vector<double>& row : c.rows) {
        if (!std::isnan(row[best])) last = row[best];
      }
      ASSERT_TRUE(round["feasible"].get<bool>()) << tag;
      EXPECT_EQ(last, round["objective_F"].get<double>()) << tag;
    }
  }
  // campbell_optimised.csv: each row holds exactly the optimum's nominal closed-loop modes
  // (Im λ > 0) below the frequency cap at that speed, as the library gives them (3 × the top
  // speed of 4815 RPM = 240.75 Hz without [frequency_placement]; checked below 240 Hz, clear
  // of a mode that could sit on the cap), and the order lines are k Ω / 2π.
  {
    const Csv cb = ReadCsv(dir / "one" / "campbell_optimised.csv");
    ASSERT_EQ(cb.rows.size(), 101u);
    control::AxisControllerOptions c;
    c.pid.kp_A_m = op["kp_A_m"];
    c.pid.kd_A_s_m = op["kd_A_s_m"];
    c.pid.ki_A_m_s = op["ki_A_m_s"];
    const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), c);
    std::vector<std::size_t> frequency, damping;
    for (std::size_t k = 0; k < cb.columns.size(); ++k) {
      const std::string& name = cb.columns[k];
      if (name.find("_frequency_Hz") != std::string::npos) frequency.push_back(k);
      if (name.find("_damping_ratio") != std::string::npos) damping.push_back(k);
    }
    ASSERT_EQ(frequency.size(), damping.size());
    ASSERT_GT(frequency.size(), 0u);
    for (std::size_t s : {std::size_t{0}, std::size_t{37}, std::size_t{100}}) {
      const std::vector<double>& row = cb.rows[s];
      const double w = row[cb.Column("speed_rad_s")];
      EXPECT_DOUBLE_EQ(row[cb.Column("1x_Hz")], w / kTwoPi);
      EXPECT_DOUBLE_EQ(row[cb.Column("2x_Hz")], 2 * w / kTwoPi);
      std::vector<std::pair<double, double>> table, library;
      for (std::size_t k = 0; k < frequency.size(); ++k) {
        if (!std::isnan(row[frequency[k]]) && row[frequency[k]] < 240.0) {
          table.emplace_back(row[frequency[k]], row[damping[k]]);
        }
      }
      for (const control::ClosedLoopMode& m :
           control::ClosedLoopModes(control::AssembleClosedLoop(d.NominalPlant(w), fb))) {
        if (m.eigenvalue.imag() > 0 && m.frequency_hz < 240.0) {
          library.emplace_back(m.frequency_hz, m.damping_ratio);
        }
      }
      std::sort(table.begin(), table.end());
      std::sort(library.begin(), library.end());
      ASSERT_EQ(table.size(), library.size()) << "speed " << w;
      for (std::size_t k = 0; k < table.size(); ++k) {
        EXPECT_NEAR(table[k].first, library[k].first, 1e-12 * library[k].first) << w;
        EXPECT_NEAR(table[k].second, library[k].second, 1e-12) << w;
      }
    }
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
    EXPECT_EQ(ReadFile(dir / "one" / f), ReadFile(dir / "two" / f))
        << f << " differs between threads";
  }
  fs::remove_all(dir);
}

// smoke.toml with the nominal checks on and constrained (one round, no map), written to `dir`.
fs::path NominalChecksStudy(const fs::path& dir, const std::string& extra) {
  std::string text = ReadFile(fs::path(DESIGN_SOURCE_DIR) / "studies/optimize/smoke.toml");
  const auto cut = [&](const std::string& from) { text = text.substr(0, text.find(from)); };
  cut("[active_set]");
  text +=
      "[active_set]\ninitial_points = 2\nmax_rounds = 1\n\n[map]\ncount = 0\n\n"
      "[floquet]\nmultiplier_tolerance = 1e-6\n\n" +
      extra;
  fs::create_directories(dir);
  const fs::path file = dir / "study.toml";
  std::ofstream(file) << text;
  return file;
}

RunReport RunFile(const fs::path& file, const fs::path& out) {
  RunOptions options;
  options.output_dir = out.string();
  options.parallelism.num_threads = 2;
  options.plots.enabled = false;
  SilentProgress progress;
  return RunStudyFile(BuiltinStudies(), file.string(), options, progress);
}

TEST(PidOptimizationStudy, NominalImbalanceAndFrequencyPlacementAreReportedAndConstrained) {
  const fs::path dir = fs::temp_directory_path() / ("pid_opt_nominal_" + std::to_string(getpid()));
  fs::remove_all(dir);
  // The smoke box has no [constraints] table: add one with the three optional bounds.
  const std::string extra =
      "[constraints]\nmax_current_ratio = 1.0\nmax_force_ratio = 1.0\n"
      "min_frequency_separation = 0.001\n\n"
      "[imbalance]\ngrade_mm_s = 40\nservice_speed_rpm = 5000\nuniform_speeds = 20\n\n"
      "[frequency_placement]\noperating_speed_rpm = 4815\nband_percent = 5\norders = [1, 2]\n";
  const RunReport run = RunFile(NominalChecksStudy(dir, extra), dir / "out");
  ASSERT_EQ(run.status.code, StudyStatus::Code::kComplete) << run.status.message;
  const nlohmann::json r = Results(run);

  // The library's evaluators on a driveline built here: 9 modes (+ static correction for the
  // imbalance), the smoke box's speeds, G 40 at 5000 RPM on the Eq. 4.5 distribution.
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;
  const robust::NcvAmbDriveline d(spec);
  spec.static_correction = true;
  const robust::NcvAmbDriveline dc(spec);
  robust::ReferenceImbalance imb;
  imb.midspan_eccentricity_m =
      robust::MidspanEccentricityForBalanceGrade(40.0, 5000 * units::kRpmToRadPerS);
  control::SynchronousSweepOptions so;
  so.speeds_rad_s = SmokeBox().speeds_rad_s;
  so.uniform_points = 20;
  control::FrequencyPlacementOptions fo;
  fo.operating_speed_rad_s = 4815 * units::kRpmToRadPerS;
  for (const char* name : {"thesis_design", "optimised_design"}) {
    const nlohmann::json& design = r[name];
    control::AxisControllerOptions c;
    c.pid.kp_A_m = design["kp_A_m"];
    c.pid.kd_A_s_m = design["kd_A_s_m"];
    c.pid.ki_A_m_s = design["ki_A_m_s"];
    const control::SynchronousSweepResult sw =
        robust::EvaluateAmbImbalance(dc, control::UniformFeedback(dc.ambs(), c),
                                     robust::ReferenceExcitation(dc.fe_model(), imb), so);
    const control::FrequencyPlacementResult fp =
        robust::EvaluateFrequencyPlacement(d, control::UniformFeedback(d.ambs(), c), fo);
    const nlohmann::json& ji = design["imbalance"];
    EXPECT_EQ(ji["max_current_ratio"].get<double>(), sw.max_current_ratio) << name;
    EXPECT_EQ(ji["max_force_ratio"].get<double>(), sw.max_force_ratio) << name;
    ASSERT_EQ(ji["ambs"].size(), 3u);
    EXPECT_EQ(ji["ambs"][0]["current_limit_A"].get<double>(), 2.5);
    EXPECT_EQ(ji["ambs"][0]["force_limit_N"].get<double>(), 445.0);
    EXPECT_NEAR(ji["ambs"][0]["peak_force_speed_rpm"].get<double>(),
                sw.ambs[0].force_speed_rad_s / units::kRpmToRadPerS, 1e-9);
    EXPECT_EQ(design["frequency_placement"]["min_separation"].get<double>(),
              std::min(fp.min_separation, 100.0))
        << name;
    std::printf("[ achieved ] %s: current ratio %.4f, force ratio %.4f, separation %.4f\n", name,
                sw.max_current_ratio, sw.max_force_ratio, fp.min_separation);
  }
  // The optimiser saw the three constraints (the design layer's evaluators, by name) with the
  // values the study reports from its own model.
  const nlohmann::json& op = r["optimised_design"];
  std::map<std::string, double> reported;
  for (const nlohmann::json& c : op["constraints"]) reported[c["name"]] = c["value"];
  ASSERT_EQ(reported.count("ncv_max_amb_current_ratio"), 1u);
  ASSERT_EQ(reported.count("ncv_max_amb_force_ratio"), 1u);
  ASSERT_EQ(reported.count("ncv_min_frequency_separation"), 1u);
  EXPECT_EQ(reported["ncv_max_amb_current_ratio"],
            op["imbalance"]["max_current_ratio"].get<double>());
  EXPECT_EQ(reported["ncv_max_amb_force_ratio"], op["imbalance"]["max_force_ratio"].get<double>());
  EXPECT_EQ(reported["ncv_min_frequency_separation"],
            op["frequency_placement"]["min_separation"].get<double>());
  EXPECT_TRUE(fs::exists(dir / "out" / "imbalance_thesis.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "imbalance_optimised.csv"));

  // Input errors name the key and what is allowed.
  auto error_of = [&](const std::string& bad) -> std::string {
    try {
      ValidateStudyFile(BuiltinStudies(), NominalChecksStudy(dir / "bad", bad).string());
    } catch (const StudyFileError& e) {
      return e.what();
    }
    return "";
  };
  const std::string both =
      error_of("[imbalance]\nmidspan_eccentricity_m = 2e-4\ngrade_mm_s = 6.3\n");
  EXPECT_NE(both.find("grade_mm_s"), std::string::npos) << both;
  EXPECT_NE(both.find("study.toml"), std::string::npos) << both;
  const std::string order = error_of("[frequency_placement]\norders = [1, 2.5]\n");
  EXPECT_NE(order.find("orders"), std::string::npos) << order;
  const std::string range = error_of("[frequency_placement]\nband_percent = 150\n");
  EXPECT_NE(range.find("band_percent"), std::string::npos) << range;
  EXPECT_NE(range.find("99"), std::string::npos) << range;
  fs::remove_all(dir);
}

// smoke.toml with the given (text, replacement) edits, written to `dir`/study.toml.
fs::path EditedSmokeStudy(const fs::path& dir,
                          const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = ReadFile(fs::path(DESIGN_SOURCE_DIR) / "studies/optimize/smoke.toml");
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  fs::create_directories(dir);
  const fs::path file = dir / "study.toml";
  std::ofstream(file) << text;
  return file;
}

control::AxisControllerOptions Pid(double kp, double kd, double ki) {
  control::AxisControllerOptions c;
  c.pid.kp_A_m = kp;
  c.pid.kd_A_s_m = kd;
  c.pid.ki_A_m_s = ki;
  return c;
}

// [map] over = "full_box" with [box] refine_speeds = true: every map cell is the library's
// robust stability (EvaluateRobustStability) of that design over ITS OWN refined box, built here
// from RefineSpeedsAtCombinations; the start design is a map corner, and its cell equals the
// study's own full-box verification of it (results.json). A resumed run computes nothing again.
TEST(PidOptimizationStudy, FullBoxMapCellsAreEachDesignsRobustStabilityOverItsOwnBox) {
  const fs::path dir = fs::temp_directory_path() / ("pid_opt_fullmap_" + std::to_string(getpid()));
  fs::remove_all(dir);
  // 20 modes and a box through the 4088 RPM combination zone at 2500 N m, 8 deg that breaks the
  // Table 4.5 design (config1.md), so S lies strictly between 0 and 1 on a refined, non-uniform
  // speed grid; kp lower and kd upper = the start design (15000, 175), a map corner. The
  // optimisation is cut to one short start: only the map is under test here.
  const fs::path file = EditedSmokeStudy(
      dir, {{"modes = 9", "modes = 20"},
            {"speed_rpm = [1000, 3000, 4815]", "speed_rpm = [3000, 4088, 4815]"},
            {"refine_speeds = false", "refine_speeds = true"},
            {"kp_A_m = [1000, 3162277.66]\nkd_A_s_m = [1, 1000]",
             "kp_A_m = [15000, 60000]\nkd_A_s_m = [20, 175]"},
            {"starts = 2\nmax_evaluations = 16", "starts = 1\nmax_evaluations = 3"},
            {"max_rounds = 2", "max_rounds = 1"},
            {"[map]\ncount = 3\n", "[map]\ncount = 2\nover = \"full_box\"\n"}});
  const RunReport run = RunFile(file, dir / "out");
  ASSERT_EQ(run.status.code, StudyStatus::Code::kComplete) << run.status.message;
  const nlohmann::json r = Results(run);
  EXPECT_EQ(r["gain_map"]["over"], "full_box");
  const Csv map = ReadCsv(dir / "out" / "gain_map_full_box.csv");
  ASSERT_EQ(map.rows.size(), 4u);
  const std::size_t ckp = map.Column("kp_A_m"), ckd = map.Column("kd_A_s_m"),
                    cs = map.Column("robust_stability_index_S"),
                    cw = map.Column("worst_exponent_per_s"), cn = map.Column("box_points"),
                    cu = map.Column("unstable_points"), cr = map.Column("robust");

  robust::OperatingBox box = SmokeBox();
  box.speeds_rad_s = {3000 * units::kRpmToRadPerS, 4088 * units::kRpmToRadPerS,
                      4815 * units::kRpmToRadPerS};
  const robust::NcvAmbDriveline d(study::ConfigurationOneSpec());  // 20 modes
  const robust::OperatingBoxKinematics base = robust::ComputeBoxKinematics(d, box);
  robust::RobustStabilityOptions ro;
  ro.floquet.multiplier_tolerance = 1e-6;
  robust::StabilityWorkspace ws;
  bool any_refined = false, any_fractional = false;
  for (const std::vector<double>& row : map.rows) {
    const control::AmbFeedback fb =
        control::UniformFeedback(d.ambs(), Pid(row[ckp], row[ckd], 1000.0));
    robust::OperatingBoxKinematics kin = base;
    kin.box.speeds_rad_s = robust::RefineSpeedsAtCombinations(d, fb, base.box.speeds_rad_s);
    any_refined |= kin.box.speeds_rad_s.size() > base.box.speeds_rad_s.size();
    const robust::RobustStabilityResult rr = robust::EvaluateRobustStability(d, kin, fb, ro, &ws);
    any_fractional |= rr.index > 0 && rr.index < 1;
    EXPECT_EQ(row[cn], static_cast<double>(kin.box.size())) << row[ckp] << ", " << row[ckd];
    EXPECT_EQ(row[cs], rr.index) << row[ckp] << ", " << row[ckd];
    EXPECT_EQ(row[cw], rr.worst_exponent_per_s) << row[ckp] << ", " << row[ckd];
    EXPECT_EQ(row[cu], static_cast<double>(rr.unstable_count));
    EXPECT_EQ(row[cr], rr.robustly_stable ? 1.0 : 0.0);
    std::printf("[ achieved ] cell kp %.0f kd %.0f: %zu points, S %.6f, worst %.6g 1/s\n", row[ckp],
                row[ckd], kin.box.size(), rr.index, rr.worst_exponent_per_s);
  }
  EXPECT_TRUE(any_refined) << "the refinement added no speed: the per-design box is untested";
  EXPECT_TRUE(any_fractional) << "no cell has 0 < S < 1: the weights of Eq. 4.29 are untested";
  // The start design's cell (15000, 175) is its verification in results.json.
  const nlohmann::json& th = r["thesis_design"]["full_box"];
  bool found = false;
  for (const std::vector<double>& row : map.rows) {
    if (row[ckp] != 15000.0 || row[ckd] != 175.0) continue;
    found = true;
    EXPECT_EQ(row[cs], th["robust_stability_index_S"].get<double>());
    EXPECT_EQ(row[cw], th["worst_exponent_per_s"].get<double>());
    EXPECT_EQ(row[cn], th["points"].get<double>());
    EXPECT_EQ(row[cu], th["unstable_points"].get<double>());
  }
  EXPECT_TRUE(found) << "the start design is not a map cell";

  // Resume in the same folder: the map's journal gains no line (nothing computed again).
  const std::string journal = ReadFile(dir / "out" / "journal-gain_map_full_box.jsonl");
  const std::string table = ReadFile(dir / "out" / "gain_map_full_box.csv");
  RunOptions options;
  options.output_dir = (dir / "out").string();
  options.parallelism.num_threads = 2;
  options.plots.enabled = false;
  options.resume = true;
  SilentProgress progress;
  const RunReport again = RunStudyFile(BuiltinStudies(), file.string(), options, progress);
  ASSERT_EQ(again.status.code, StudyStatus::Code::kComplete) << again.status.message;
  EXPECT_EQ(Results(again)["evaluations"].get<int>(), 0);
  EXPECT_EQ(ReadFile(dir / "out" / "journal-gain_map_full_box.jsonl"), journal);
  EXPECT_EQ(ReadFile(dir / "out" / "gain_map_full_box.csv"), table);
  fs::remove_all(dir);
}

// Verdict only, unrefined smoke box, 3 x 3 over the smoke design space: the map's robust flags,
// S (where robust) and Floquet analyses per design equal robust::ComputeGainMap with the same
// early stop and first point (the start design's worst box point, found here).
TEST(PidOptimizationStudy, VerdictOnlyFullBoxMapEqualsTheLibrarysGainMap) {
  const fs::path dir = fs::temp_directory_path() / ("pid_opt_verdict_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const fs::path file = EditedSmokeStudy(
      dir,
      {{"[map]\ncount = 3\n", "[map]\ncount = 3\nover = \"full_box\"\nverdict_only = true\n"}});
  const RunReport run = RunFile(file, dir / "out");
  ASSERT_EQ(run.status.code, StudyStatus::Code::kComplete) << run.status.message;
  const nlohmann::json r = Results(run);
  EXPECT_TRUE(r["gain_map"]["verdict_only"].get<bool>());
  const Csv map = ReadCsv(dir / "out" / "gain_map_full_box.csv");
  ASSERT_EQ(map.rows.size(), 9u);

  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;
  const robust::NcvAmbDriveline d(spec);
  const robust::OperatingBoxKinematics kin = robust::ComputeBoxKinematics(d, SmokeBox());
  robust::RobustStabilityOptions ro;
  ro.floquet.multiplier_tolerance = 1e-6;
  robust::StabilityWorkspace ws;
  const robust::RobustStabilityResult start = robust::EvaluateRobustStability(
      d, kin, control::UniformFeedback(d.ambs(), Pid(15000, 175, 1000)), ro, &ws);
  robust::GainMapOptions go;
  for (std::size_t i = 0; i < 3; ++i) {
    go.kp_A_m.push_back(map.rows[3 * i][map.Column("kp_A_m")]);
    go.kd_A_s_m.push_back(map.rows[i][map.Column("kd_A_s_m")]);
  }
  go.controller = Pid(1.0, 1.0, 1000.0);
  go.verdict_only = true;
  go.first_point_hint = start.worst_point;
  go.floquet.multiplier_tolerance = 1e-6;
  const robust::GainMapResult g = robust::ComputeGainMap(d, kin, go, {2});
  int robust_cells = 0, stopped_early = 0;
  for (std::size_t k = 0; k < map.rows.size(); ++k) {
    const std::vector<double>& row = map.rows[k];
    const int i = static_cast<int>(k / 3), j = static_cast<int>(k % 3);
    EXPECT_EQ(row[map.Column("robust")], g.robust(i, j)) << k;
    EXPECT_EQ(row[map.Column("points_evaluated")], g.points_evaluated(i, j)) << k;
    const double s = row[map.Column("robust_stability_index_S")];
    if (g.robust(i, j)) {
      ++robust_cells;
      EXPECT_EQ(s, 1.0) << k;
      EXPECT_EQ(row[map.Column("worst_exponent_per_s")], g.worst_exponent_per_s(i, j)) << k;
    } else {
      EXPECT_TRUE(std::isnan(s)) << k;
      if (g.points_evaluated(i, j) < static_cast<int>(kin.box.size())) ++stopped_early;
    }
  }
  std::printf("[ achieved ] verdict-only 3 x 3: %d robust cells, %d stopped early\n", robust_cells,
              stopped_early);
  EXPECT_GT(stopped_early, 0) << "no design stopped early: the early stop is untested";
  fs::remove_all(dir);
}

TEST(PidOptimizationStudy, MapOverKeysValidate) {
  const fs::path dir = fs::temp_directory_path() / ("pid_opt_mapkeys_" + std::to_string(getpid()));
  fs::remove_all(dir);
  auto error_of = [&](const std::string& map) -> std::string {
    try {
      ValidateStudyFile(BuiltinStudies(),
                        EditedSmokeStudy(dir, {{"[map]\ncount = 3\n", map}}).string());
    } catch (const StudyFileError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of("[map]\ncount = 3\nover = \"full_box\"\nverdict_only = true\n"), "");
  const std::string bad = error_of("[map]\ncount = 3\nover = \"everywhere\"\n");
  EXPECT_NE(bad.find("over"), std::string::npos) << bad;
  EXPECT_NE(bad.find("full_box"), std::string::npos) << bad;
  const std::string misplaced = error_of("[map]\ncount = 3\nverdict_only = true\n");
  EXPECT_NE(misplaced.find("verdict_only"), std::string::npos) << misplaced;
  EXPECT_EQ(error_of("[map]\ncount = 3\nkp_A_m = [5000, 80000]\nkd_A_s_m = [2, 320]\n"), "");
  const std::string window = error_of("[map]\ncount = 3\nkd_A_s_m = [320, 2]\n");
  EXPECT_NE(window.find("kd_A_s_m"), std::string::npos) << window;
  fs::remove_all(dir);
}

TEST(PidOptimizationStudy, ShippedStudyFilesValidate) {
  for (const char* f : {"config1_pid.toml", "config1_pid_ki.toml", "config1_pid_imbalance.toml",
                        "config1_pid_fullmap.toml", "smoke.toml"}) {
    EXPECT_NO_THROW(ValidateStudyFile(BuiltinStudies(),
                                      std::string(DESIGN_SOURCE_DIR) + "/studies/optimize/" + f))
        << f;
  }
}

}  // namespace
}  // namespace design::study
