// AMB positions as design variables of the Configuration I PID problem:
//  - PidStudyModel::Place builds what a driveline built directly from an edited spec gives (the
//    same basis frequencies, levitation limit and AMB rows, bit for bit), and the moved AMB's
//    rows are the modal basis at an FE node at the new position: the node moved, and with it
//    the AMB's modal participation;
//  - the placement-clearance evaluator equals the distances worked out by hand;
//  - the study (studies/optimize/placement_smoke.toml) runs, keeps the positions inside their
//    ranges, reports each design at its own placement — the levitation limit and the full-box
//    margin of the optimum equal the library's, recomputed here on a driveline built from the
//    spec with those positions — and compares the optimised gains at the baseline positions;
//  - bad input is refused with the key and the allowed range.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "design/control/levitation.h"
#include "design/core/units.h"
#include "design/parametric/config1_pid.h"
#include "design/parametric/design_problem.h"
#include "design/control/closed_loop.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"
#include "design/study/input.h"
#include "design/study/runner.h"
#include "design/study/study_kind.h"
#include "reported_design.h"
#include "study_test_support.h"

namespace design {
namespace {

namespace fs = std::filesystem;
using parametric::config1_pid::PidStudyModel;
using parametric::config1_pid::PlacedDriveline;
using testing::ReadFile;

robust::OperatingBox SmallBox() {
  robust::OperatingBox box;
  box.speeds_rad_s = {1000 * units::kRpmToRadPerS, 4815 * units::kRpmToRadPerS};
  box.torques_N_m = {0.0, 2500.0};
  box.misalignments_rad = {0.0, 8.0 * units::kDegToRad};
  return box;
}

robust::NcvAmbDrivelineSpec NineModes() {
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;
  return spec;
}

TEST(PidPlacement, PlaceEqualsADrivelineBuiltFromTheEditedSpecAndMovesTheNode) {
  const PidStudyModel model(NineModes(), SmallBox(), {}, {}, {}, parallel::Parallelism{1});
  const std::vector<double> baseline = model.baseline().amb_positions_m();
  ASSERT_EQ(baseline, (std::vector<double>{1.33, 3.67, 5.34}));

  const std::vector<double> moved = {0.8, 3.67, 5.34};
  const std::unique_ptr<PlacedDriveline> placed = model.Place(moved);
  robust::NcvAmbDrivelineSpec edited = NineModes();
  edited.ambs[0].at.x_m = 0.8;
  edited.ambs[2].at.x_m = 5.34;
  edited.complete_repeated_groups = true;  // as Place builds it (no pair is cut here)
  const robust::NcvAmbDriveline direct(edited);
  const robust::NcvAmbDriveline& d = *placed->driveline;
  EXPECT_EQ(d.basis_frequencies_rad_s(), direct.basis_frequencies_rad_s());
  const double lev =
      control::FindLevitationLimit(direct.NominalPlant(0.0).stiffness, direct.ambs()).kp_A_m;
  EXPECT_EQ(placed->levitation_kp_A_m, lev);
  ASSERT_EQ(d.ambs().size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(d.ambs()[k].actuator_rows, direct.ambs()[k].actuator_rows) << k;
  }
  // The moved AMB acts at an FE node at 0.8 m: its rows are the basis there.
  const model::RotorModel& fe = d.fe_model();
  const int node = fe.FindNode({0, 0.8});
  EXPECT_NEAR(fe.nodes()[node].x_m, 0.8, 1e-12);
  const Eigen::RowVectorXd phi_y = fe.DofRow(node, model::Dof::kLateralY) * d.basis();
  EXPECT_EQ((d.ambs()[0].actuator_rows.row(0) - phi_y).cwiseAbs().maxCoeff(), 0.0);
  // ... and its modal participation changed (a different point of the mode shapes).
  const double before = model.driveline().ambs()[0].actuator_rows.norm();
  const double after = d.ambs()[0].actuator_rows.norm();
  EXPECT_GT(std::abs(after - before), 1e-3 * before);
  // The levitation limit depends on where the AMBs are.
  EXPECT_NE(placed->levitation_kp_A_m, model.levitation_limit_kp_A_m());
  // Where 9 modes would split a bending pair (at this placement the 9th and 10th are the two
  // planes of one pair; the baseline's 9th is a torsion mode), the placement keeps the pair.
  const std::unique_ptr<PlacedDriveline> pair = model.Place({1.0, 3.67, 5.5});
  EXPECT_EQ(pair->driveline->num_modes(), 10);
  EXPECT_NEAR(pair->driveline->basis_frequencies_rad_s()(8),
              pair->driveline->basis_frequencies_rad_s()(9),
              1e-6 * pair->driveline->basis_frequencies_rad_s()(9));
  // Off its segment: refused.
  EXPECT_THROW(model.Place({3.5, 3.67, 5.34}), InputError);
}

// A critical point at one design's combination speed follows the next design's own refined
// speeds (the zones move with the gains): it is evaluated at the nearest speed of
// RefineSpeedsAtCombinations for that design, and its exponent is the Floquet analysis there.
TEST(PidPlacement, TrackedCriticalPointsMoveToTheDesignsOwnCombinationSpeeds) {
  robust::OperatingBox box;
  for (int k = 0; k <= 5; ++k) box.speeds_rad_s.push_back(1000.0 * k * units::kRpmToRadPerS);
  box.torques_N_m = {2500.0};
  box.misalignments_rad = {8.0 * units::kDegToRad};
  parametric::config1_pid::Criteria c;
  c.tracked_base_speeds_rad_s = box.speeds_rad_s;
  floquet::FloquetOptions fo;
  fo.multiplier_tolerance = 1e-6;
  const PidStudyModel model(NineModes(), box, {}, c, fo, parallel::Parallelism{1});
  const control::AxisControllerOptions a = model.Controller(15000, 175, 1000);
  const control::AxisControllerOptions b = model.Controller(13000, 150, 1000);
  const robust::NcvAmbDriveline& d = model.driveline();
  const std::vector<double> ra = robust::RefineSpeedsAtCombinations(
      d, control::UniformFeedback(d.ambs(), a), box.speeds_rad_s);
  const std::vector<double> rb = robust::RefineSpeedsAtCombinations(
      d, control::UniformFeedback(d.ambs(), b), box.speeds_rad_s);
  // A refined (not base) speed of design a near 4000 RPM.
  double from = 0.0;
  for (double w : ra) {
    const bool is_base =
        std::find(box.speeds_rad_s.begin(), box.speeds_rad_s.end(), w) != box.speeds_rad_s.end();
    if (!is_base &&
        std::abs(w - 4000 * units::kRpmToRadPerS) < std::abs(from - 4000 * units::kRpmToRadPerS)) {
      from = w;
    }
  }
  ASSERT_GT(from, 0.0);
  double to = -1.0;  // the nearest refined, not base, speed of design b
  for (double w : rb) {
    const bool is_base =
        std::find(box.speeds_rad_s.begin(), box.speeds_rad_s.end(), w) != box.speeds_rad_s.end();
    if (!is_base && (to < 0 || std::abs(w - from) < std::abs(to - from))) to = w;
  }
  ASSERT_LE(std::abs(to - from), 0.05 * from) << "no speed of design b within 5 %";
  ASSERT_NE(to, from);  // the zone moved with the gains
  std::cout << "[ achieved ] point at " << from << " rad/s moved to " << to << " rad/s\n";
  robust::StabilityWorkspace ws;
  const parametric::config1_pid::DesignMetrics m = model.Evaluate(b, {{from, 0}}, &ws);
  ASSERT_EQ(m.speeds_rad_s.size(), 1u);
  EXPECT_EQ(m.speeds_rad_s[0], to);
  robust::DrivelineOperatingPoint op = model.Point({to, 0});
  const robust::PointStability ps = robust::EvaluatePointStability(
      d.Plant(op, model.kinematics().cases[0]), control::UniformFeedback(d.ambs(), b), fo, &ws);
  EXPECT_EQ(m.exponents_per_s[0], ps.max_real_exponent_per_s);
  // A base speed stays where it is.
  const parametric::config1_pid::DesignMetrics mb =
      model.Evaluate(b, {{box.speeds_rad_s[3], 0}}, &ws);
  EXPECT_EQ(mb.speeds_rad_s[0], box.speeds_rad_s[3]);
}

// The study's problem as the design layer states it (config1_pid::MakeDesignProblem, which the
// study's optimiser runs) evaluates a design exactly as the study's own model reports it
// (PidStudyModel::Place + Evaluate, the numbers in results.json): the worst exponent over the
// critical set with tracked points, the peak sensitivity, and every constraint — levitation,
// bending damping, sensitivity, the AMB current and force at the reference imbalance, the
// frequency separation and the placement clearance — bit for bit, at moved AMBs. A placement
// closer to a joint than the limit is not built: NaN everywhere but the clearance.
TEST(PidPlacement, TheDesignLayerProblemEvaluatesADesignAsTheStudysModelReportsIt) {
  robust::OperatingBox box;
  for (int k = 0; k <= 5; ++k) box.speeds_rad_s.push_back(1000.0 * k * units::kRpmToRadPerS);
  box.torques_N_m = {2500.0};
  box.misalignments_rad = {0.0, 8.0 * units::kDegToRad};
  parametric::config1_pid::Criteria c;
  c.sensitivity_speeds_rad_s = {0.0, 5000 * units::kRpmToRadPerS};
  c.imbalance = true;
  c.reference_imbalance.midspan_eccentricity_m = 2e-4;
  c.imbalance_sweep.uniform_points = 10;
  c.max_current_ratio = 1.0;
  c.max_force_ratio = 1.0;
  c.placement = true;
  c.placement_options.operating_speed_rad_s = 4815 * units::kRpmToRadPerS;
  c.placement_options.orders = {1, 2};
  c.min_frequency_separation = 0.01;
  c.tracked_base_speeds_rad_s = box.speeds_rad_s;
  floquet::FloquetOptions fo;
  fo.multiplier_tolerance = 1e-6;
  const PidStudyModel model(NineModes(), box, {}, c, fo, parallel::Parallelism{1});
  parametric::config1_pid::GainSpace space;
  space.amb_positions = {{0, 0.5, 2.8}, {2, 4.5, 6.4}};
  space.placement.min_joint_clearance_m = 0.1;
  space.placement.min_amb_spacing_m = 0.3;
  const parametric::DesignProblem dp =
      parametric::config1_pid::MakeDesignProblem(model, space, {15000.0, 175.0, 1.33, 5.34}, true);
  const parametric::EvaluatorRegistry registry = parametric::BuiltinEvaluators();
  // A point off the base speeds — a combination speed of the Table 4.5 design near 4000 RPM,
  // which the design below tracks to its own — and a base speed.
  double zone = 0.0;
  const double target = 4000 * units::kRpmToRadPerS;
  for (double w : robust::RefineSpeedsAtCombinations(
           model.driveline(),
           control::UniformFeedback(model.driveline().ambs(), model.base_controller()),
           box.speeds_rad_s)) {
    const bool base =
        std::find(box.speeds_rad_s.begin(), box.speeds_rad_s.end(), w) != box.speeds_rad_s.end();
    if (!base && std::abs(w - target) < std::abs(zone - target)) zone = w;
  }
  ASSERT_GT(zone, 0.0);
  const std::vector<parametric::GridPoint> critical = {{zone, 1, 0}, {box.speeds_rad_s[3], 0, 0}};
  const optimize::Problem problem = parametric::MakeCriticalSetProblem(dp, registry, critical);
  ASSERT_EQ(problem.objectives.size(), 2u);
  ASSERT_EQ(problem.constraints.size(), 7u);
  const std::unique_ptr<optimize::Evaluator> evaluator = problem.make_evaluator();

  const double kp = 13000, kd = 150, x1 = 1.25, x3 = 5.3;
  optimize::DesignPoint x;
  x.continuous.resize(4);
  x.continuous << kp, kd, x1, x3;
  optimize::Evaluation e;
  evaluator->Evaluate(x, &e);
  const std::unique_ptr<PlacedDriveline> placed = model.Place({x1, 3.67, x3});
  robust::StabilityWorkspace ws;
  const parametric::config1_pid::DesignMetrics m =
      model.Evaluate(*placed, model.Controller(kp, kd), critical, &ws);
  ASSERT_TRUE(std::isfinite(m.worst_exponent_per_s));
  EXPECT_EQ(e.objectives[0], m.worst_exponent_per_s);
  EXPECT_EQ(e.objectives[1], m.peak_sensitivity);
  const std::vector<double> expected = {
      m.kp_over_levitation,
      m.min_bending_damping_ratio,
      m.peak_sensitivity,
      m.max_current_ratio,
      m.max_force_ratio,
      m.min_frequency_separation,
      parametric::config1_pid::PlacementClearance(model.driveline().spec(), {x1, 3.67, x3},
                                                  space.placement)};
  ASSERT_EQ(e.constraints.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(e.constraints[k], expected[k]) << problem.constraints[k].name;
  }
  EXPECT_NE(m.speeds_rad_s[0], critical[0].speed_rad_s);  // the zone point was tracked

  // AMB1 0.05 m from the support at x = 0: not built.
  x.continuous << kp, kd, 0.05, x3;  // Evaluate does not clip to the range
  optimize::Evaluation f;
  evaluator->Evaluate(x, &f);
  EXPECT_TRUE(std::isnan(f.objectives[0]) && std::isnan(f.objectives[1]));
  for (std::size_t k = 0; k + 1 < f.constraints.size(); ++k)
    EXPECT_TRUE(std::isnan(f.constraints[k]));
  EXPECT_DOUBLE_EQ(f.constraints.back(), -0.05);
}

TEST(PidPlacement, ClearanceIsTheSmallestDistanceToAJointOrAnotherAmbMinusItsLimit) {
  parametric::PlacementLimits limits;
  limits.min_joint_clearance_m = 0.1;
  limits.min_amb_spacing_m = 0.3;
  const robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  // Table 4.2: AMB2 at 3.67 m is 0.335 m from joint B (3.335 m): 0.235 past the limit; AMB1
  // 1.33 m from A; AMB2-AMB3 1.67 m apart.
  EXPECT_NEAR(parametric::config1_pid::PlacementClearance(spec, {1.33, 3.67, 5.34}, limits), 0.235,
              1e-12);
  // AMB3 0.2 m from AMB2: 0.2 - 0.3 = -0.1.
  EXPECT_NEAR(parametric::config1_pid::PlacementClearance(spec, {1.33, 4.0, 4.2}, limits), -0.1,
              1e-12);
  // AMB1 0.05 m from the drive-end support A at 0: 0.05 - 0.1.
  EXPECT_NEAR(parametric::config1_pid::PlacementClearance(spec, {0.05, 3.67, 5.34}, limits), -0.05,
              1e-12);
}

fs::path SmokeFile() {
  return fs::path(DESIGN_SOURCE_DIR) / "studies/optimize/placement_smoke.toml";
}

TEST(PidPlacement, StudyKeepsPositionsInRangeAndReportsEachDesignAtItsOwnPlacement) {
  const fs::path dir = fs::temp_directory_path() / ("pid_place_" + std::to_string(getpid()));
  fs::remove_all(dir);
  study::RunOptions options;
  options.output_dir = dir.string();
  options.parallelism.num_threads = 2;
  options.plots.enabled = false;
  study::SilentProgress progress;
  const study::RunReport rep =
      study::RunStudyFile(study::BuiltinStudies(), SmokeFile().string(), options, progress);
  ASSERT_EQ(rep.status.code, study::StudyStatus::Code::kComplete) << rep.status.message;
  const nlohmann::json r = nlohmann::json::parse(ReadFile(rep.results_json))["results"];
  const nlohmann::json& op = r["optimised_design"];
  const double x1 = op["amb_positions_m"]["AMB1"], x2 = op["amb_positions_m"]["AMB2"],
               x3 = op["amb_positions_m"]["AMB3"];
  EXPECT_GE(x1, 0.5);
  EXPECT_LE(x1, 2.8);
  EXPECT_EQ(x2, 3.67);  // not freed
  EXPECT_GE(x3, 4.5);
  EXPECT_LE(x3, 6.4);
  EXPECT_EQ(r["thesis_design"]["amb_positions_m"]["AMB1"].get<double>(), 1.33);
  ASSERT_EQ(r["rounds"].size(), 1u);
  EXPECT_EQ(r["rounds"][0]["amb_positions_m"]["AMB1"].get<double>(), x1);
  bool clearance_reported = false;
  for (const nlohmann::json& c : op["constraints"]) {
    if (c["name"] == "amb_placement_clearance_m") clearance_reported = true;
  }
  EXPECT_TRUE(clearance_reported);
  ASSERT_TRUE(r.contains("optimised_gains_at_baseline_positions"));
  EXPECT_EQ(r["optimised_gains_at_baseline_positions"]["kp_A_m"], op["kp_A_m"]);

  // The optimum at its own placement, rebuilt here from the spec.
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  spec.num_modes = 9;  // placement_smoke.toml's
  spec.ambs[0].at.x_m = x1;
  spec.ambs[2].at.x_m = x3;
  spec.complete_repeated_groups = true;  // as every placement is built
  const robust::NcvAmbDriveline d(spec);
  const double lev = control::FindLevitationLimit(d.NominalPlant(0.0).stiffness, d.ambs()).kp_A_m;
  EXPECT_EQ(op["levitation_limit_kp_A_m"].get<double>(), lev);
  robust::OperatingBox box = SmallBox();
  box.speeds_rad_s = {1000 * units::kRpmToRadPerS, 3000 * units::kRpmToRadPerS,
                      4815 * units::kRpmToRadPerS};
  const robust::OperatingBoxKinematics kin = robust::ComputeBoxKinematics(d, box);
  const robust::RobustStabilityResult rr = testing::ReportedFullBox(d, kin, op);
  EXPECT_EQ(rr.worst_exponent_per_s, op["full_box"]["worst_exponent_per_s"].get<double>());
  EXPECT_EQ(rr.index, op["full_box"]["robust_stability_index_S"].get<double>());
  EXPECT_FALSE(fs::exists(dir / "gain_map.csv"));  // no (kp, kd) map with free positions
  // The warnings list: a force ratio above 1 for a reported design is flagged.
  const nlohmann::json all = nlohmann::json::parse(ReadFile(rep.results_json));
  ASSERT_TRUE(all["warnings"].is_array());
  bool flagged = false;
  for (const nlohmann::json& w : all["warnings"])
    flagged = flagged || w["code"] == "force_capacity";
  EXPECT_EQ(flagged, r["thesis_design"]["imbalance"]["max_force_ratio"].get<double>() > 1.0 ||
                         op["imbalance"]["max_force_ratio"].get<double>() > 1.0);
  fs::remove_all(dir);
}

std::string ErrorOf(const fs::path& dir, const std::string& from, const std::string& to) {
  std::string text = ReadFile(SmokeFile());
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  fs::create_directories(dir);
  const fs::path file = dir / "study.toml";
  std::ofstream(file) << text;
  try {
    study::ValidateStudyFile(study::BuiltinStudies(), file.string());
  } catch (const study::StudyFileError& e) {
    return e.what();
  }
  return "";
}

TEST(PidPlacement, BadPositionsAreRefusedWithTheKeyAndTheAllowedRange) {
  const fs::path dir = fs::temp_directory_path() / ("pid_place_bad_" + std::to_string(getpid()));
  const std::string unknown = ErrorOf(dir, "amb = \"AMB3\"", "amb = \"AMB4\"");
  EXPECT_NE(unknown.find("AMB4"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("\"AMB1\", \"AMB2\", \"AMB3\""), std::string::npos) << unknown;
  // AMB3 lives on shaft 2 (3.335 .. 6.67 m): with 0.1 m clearance and the 25.4 mm sensor
  // offset its plane may go from 3.435 to 6.5446 m.
  const std::string off = ErrorOf(dir, "range_m = [4.5, 6.4]", "range_m = [4.5, 6.6]");
  EXPECT_NE(off.find("range_m"), std::string::npos) << off;
  EXPECT_NE(off.find("6.5446"), std::string::npos) << off;
  const std::string twice = ErrorOf(dir, "amb = \"AMB3\"", "amb = \"AMB1\"");
  EXPECT_NE(twice.find("twice"), std::string::npos) << twice;
  const std::string start = ErrorOf(dir, "range_m = [0.5, 2.8]", "range_m = [1.5, 2.8]");
  EXPECT_NE(start.find("start 0"), std::string::npos) << start;
  const std::string map = ErrorOf(dir, "[floquet]", "[map]\ncount = 3\n\n[floquet]");
  EXPECT_NE(map.find("count"), std::string::npos) << map;
  EXPECT_EQ(ErrorOf(dir, "[floquet]", "[map]\ncount = 0\n\n[floquet]"), "");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace design
