// The avc_simulation study kind on studies/avc/simulation_smoke.toml:
//  - its per-update table equals robust::PrepareAvcSimulation + AdvanceAvcSimulation on the same
//    model and case built here (the study edge maps the keys and units one to one), and its
//    last window agrees with the harmonic-balance prediction it reports;
//  - a run stopped half way (cancel) leaves a checkpoint, and --resume finishes it with the same
//    time history as an uninterrupted run, bit for bit;
//  - bad input is refused at its key.

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "design/core/units.h"
#include "design/robust/avc_simulation_case.h"
#include "design/study/configuration_one.h"
#include "design/study/kinds.h"
#include "design/study/runner.h"
#include "study_test_support.h"

namespace design::study {
namespace {

namespace fs = std::filesystem;
using testing::ReadCsv;
using testing::ReadFile;
using testing::ScratchDir;

const char kSmoke[] = "studies/avc/simulation_smoke.toml";

// Stops the run (through the cancel flag) once `after` samples are done.
class StopAfter final : public ProgressSink {
 public:
  StopAfter(std::size_t after, std::atomic<bool>* cancel) : after_(after), cancel_(cancel) {}
  void Start(const std::string&, std::size_t, std::size_t) override {}
  void Update(std::size_t done) override {
    if (done >= after_) cancel_->store(true);
  }
  void Finish() override {}
  void Note(const std::string&) override {}

 private:
  std::size_t after_;
  std::atomic<bool>* cancel_;
};

RunReport RunSmoke(const fs::path& out, bool resume, ProgressSink& progress,
                   const std::atomic<bool>* cancel) {
  RunOptions o;
  o.output_dir = out.string();
  o.plots.enabled = false;
  o.resume = resume;
  return RunStudyFile(BuiltinStudies(), std::string(DESIGN_SOURCE_DIR) + "/" + kSmoke, o, progress,
                      cancel);
}

class AvcSimulationStudy : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = ScratchDir("avc_simulation_study"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(AvcSimulationStudy, SmokeEqualsTheLibraryAndResumesBitForBit) {
  SilentProgress silent;
  const RunReport a = RunSmoke(dir_ / "a", false, silent, nullptr);
  ASSERT_EQ(a.status.code, StudyStatus::Code::kComplete) << a.status.message;
  const nlohmann::json r = nlohmann::json::parse(ReadFile(a.results_json))["results"];

  // The library on the smoke file's case.
  robust::NcvAmbDrivelineSpec spec = ConfigurationOneSpec();
  spec.num_modes = 9;
  spec.torsion_damping_ratio = 0.002;
  const robust::NcvAmbDriveline d(spec);
  robust::AvcSimulationCase c;
  c.point.speed_rad_s = 4815 * units::kRpmToRadPerS;
  c.point.load_torque_N_m = 488;
  c.point.misalignment_v_rad = 6 * units::kDegToRad;
  c.num_harmonics = 2;
  c.start_on_orbit = true;
  c.simulation.duration_s = 3.5;
  c.simulation.avc_start_s = 1;
  c.simulation.update_period_s = 0.5;
  c.simulation.estimator_revolutions = 20;
  c.simulation.weights = {1.0, 10e-12};
  c.simulation.noise_std_m = 0.05e-6;
  c.simulation.seed = 3;
  const robust::PreparedAvcSimulation p = robust::PrepareAvcSimulation(
      d, control::UniformFeedback(d.ambs(), ConfigurationOneController()), c);
  robust::AvcSimulationState s = p.simulation->InitialState();
  s.x = p.initial_state;
  robust::AdvanceAvcSimulation(*p.simulation, &s);

  const testing::Csv up = ReadCsv(dir_ / "a" / "updates.csv");
  ASSERT_EQ(up.rows.size(), s.updates.size());
  for (std::size_t i = 0; i < s.updates.size(); ++i) {
    EXPECT_EQ(up.rows[i][up.Column("norm_next_U_A")], s.updates[i].next.norm()) << i;
  }
  EXPECT_EQ(r["steps_per_sample"].get<int>(), p.simulation->steps_per_sample());
  const double err = r["prediction"]["last_window_vs_prediction_relative_to_pid"].get<double>();
  std::cout << "[ achieved ] smoke: last window vs harmonic-balance Y_c, relative to PID: " << err
            << "\n";
  EXPECT_LT(err, 0.02);

  // Stopped at sample 1700 of 3500 (the checkpoint is written there), then resumed.
  std::atomic<bool> cancel{false};
  StopAfter stop(1700, &cancel);
  const RunReport b1 = RunSmoke(dir_ / "b", false, stop, &cancel);
  EXPECT_EQ(b1.status.code, StudyStatus::Code::kPartial) << b1.status.message;
  ASSERT_TRUE(fs::exists(dir_ / "b" / "simulation.checkpoint"));
  const RunReport b2 = RunSmoke(dir_ / "b", true, silent, nullptr);
  ASSERT_EQ(b2.status.code, StudyStatus::Code::kComplete) << b2.status.message;
  EXPECT_FALSE(fs::exists(dir_ / "b" / "simulation.checkpoint"));
  EXPECT_EQ(ReadFile(dir_ / "a" / "time_history.csv"), ReadFile(dir_ / "b" / "time_history.csv"));
  EXPECT_EQ(ReadFile(dir_ / "a" / "updates.csv"), ReadFile(dir_ / "b" / "updates.csv"));
}

TEST_F(AvcSimulationStudy, BadInputIsRefusedAtItsKey) {
  const std::string text = ReadFile(std::string(DESIGN_SOURCE_DIR) + "/" + kSmoke);
  auto refused = [&](const std::string& from, const std::string& to) {
    return testing::ValidationErrorOfEdit(text, from, to, dir_).first;
  };
  EXPECT_EQ(refused("effort_weight_um2_A2 = 10", "effort_weight_um2_A2 = -1"),
            "avc.effort_weight_um2_A2");
  EXPECT_EQ(refused("duration_s = 3.5", "duration_s = 0"), "simulation.duration_s");
  EXPECT_EQ(refused("speed_rpm = 4815", "speed_rpm = 0"), "operating.speed_rpm");
  EXPECT_EQ(refused("[avc]", "[run_up]\ntime_s = [0, 1]\nspeed_rpm = [100, 200]\n\n[avc]"),
            "run_up.speed_rpm");
  EXPECT_EQ(refused("start = \"periodic_orbit\"", "start = \"orbit\""), "simulation.start");
  EXPECT_EQ(refused("update_period_s = 0.5", "update_period_s = 0.1"), "avc.estimator_revolutions");
}

}  // namespace
}  // namespace design::study
