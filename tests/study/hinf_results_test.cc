// The results.json form of an `hinf` study (ToJson(HinfStudyResults)) is a faithful image of
// the typed value: every field under its key, a non-finite number as null, and for a synthesis
// that gave no controller the plant's sizes, the status and the zeros only.

#include <gtest/gtest.h>

#include <limits>

#include "design/study/results/hinf.h"
#include "result_keys.h"

namespace design::study {
namespace {

using testing::AsWritten;
using testing::Keys;
using Strings = std::set<std::string>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::MatrixXd Scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

HinfStudyResults Synthesised() {
  HinfStudyResults r;
  r.states = 4;
  r.disturbances = 1;
  r.controls = 2;
  r.performance_outputs = 3;
  r.measurements = 5;
  r.relative_tolerance = 0.01;
  r.control_path_zeros.zeros = {{-1.0, 2.0}, {-3.0, 0.0}};
  hinf::HinfSynthesisResult& s = r.synthesis;
  s.status = hinf::SynthesisStatus::kOk;
  s.message = "bracketed";
  s.gamma = 2.5;
  s.gamma_lower = 2.25;
  s.cheap_lower_bound = 1.0;
  s.initial_gamma_given = 0.0;
  s.initial_gamma_used = 3.0;
  s.iterations = 7;
  s.rcond = {{0.1, 0.2, 0.3, 0.4}};
  s.control_weight_used = 0.01;
  s.measurement_noise_weight_used = 0.02;
  s.gamma_at_tenth_weights = kNaN;  // not computed: null
  s.controller.A = Scalar(-1.0);
  s.controller.B = Scalar(2.0);
  s.controller.C = Scalar(3.0);
  s.controller.D = Scalar(4.0);
  s.closed_loop_spectral_abscissa = -0.5;
  HinfClosedLoopNormCheck& c = r.closed_loop_norm.emplace();
  c.ab13dd.norm = 2.4;
  c.ab13dd.peak_frequency_rad_s = kInf;  // peak at infinity: null
  c.hamiltonian_bisection.norm = 2.41;
  c.plant_as_given.norm = 2.3;
  c.relative_difference = 0.004;
  c.within_gamma_bracket = true;
  return r;
}

TEST(HinfResults, EveryFieldOfASynthesisIsWrittenUnderItsKey) {
  const HinfStudyResults r = Synthesised();
  const nlohmann::json j = AsWritten(ToJson(r));
  EXPECT_EQ(Keys(j), (Strings{"cheap_lower_bound",
                              "closed_loop_norm",
                              "closed_loop_spectral_abscissa_per_s",
                              "control_path_zeros_per_s",
                              "controller",
                              "controls",
                              "disturbances",
                              "gamma",
                              "gamma_lower",
                              "initial_gamma_given",
                              "initial_gamma_used",
                              "measurements",
                              "message",
                              "performance_outputs",
                              "rcond",
                              "regularization",
                              "relative_tolerance",
                              "sb10fd_calls",
                              "states",
                              "status",
                              "summary"}));
  EXPECT_EQ(j["states"], 4);
  EXPECT_EQ(j["disturbances"], 1);
  EXPECT_EQ(j["controls"], 2);
  EXPECT_EQ(j["performance_outputs"], 3);
  EXPECT_EQ(j["measurements"], 5);
  EXPECT_EQ(j["status"], hinf::StatusName(hinf::SynthesisStatus::kOk));
  EXPECT_EQ(j["message"], "bracketed");
  EXPECT_EQ(j["summary"], r.synthesis.BriefReport());
  EXPECT_EQ(j["control_path_zeros_per_s"], (nlohmann::json{{-1.0, 2.0}, {-3.0, 0.0}}));
  EXPECT_EQ(j["gamma"], 2.5);
  EXPECT_EQ(j["gamma_lower"], 2.25);
  EXPECT_EQ(j["cheap_lower_bound"], 1.0);
  EXPECT_EQ(j["initial_gamma_given"], 0.0);
  EXPECT_EQ(j["initial_gamma_used"], 3.0);
  EXPECT_EQ(j["sb10fd_calls"], 7);
  EXPECT_EQ(j["relative_tolerance"], 0.01);
  EXPECT_EQ(j["rcond"], (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(j["regularization"], (nlohmann::json{{"control_weight_used", 0.01},
                                                 {"measurement_noise_weight_used", 0.02},
                                                 {"gamma_at_tenth_weights", nullptr}}));
  EXPECT_EQ(j["controller"],
            nlohmann::json::parse(R"({"A": [[-1.0]], "B": [[2.0]], "C": [[3.0]], "D": [[4.0]]})"));
  EXPECT_EQ(j["closed_loop_spectral_abscissa_per_s"], -0.5);
  EXPECT_EQ(j["closed_loop_norm"], (nlohmann::json{{"ab13dd", 2.4},
                                                   {"hamiltonian_bisection", 2.41},
                                                   {"relative_difference", 0.004},
                                                   {"peak_frequency_rad_s", nullptr},
                                                   {"plant_as_given_ab13dd", 2.3},
                                                   {"within_gamma_bracket", true}}));
}

TEST(HinfResults, AFiniteGammaAtTenthWeightsIsWrittenAsANumber) {
  HinfStudyResults r = Synthesised();
  r.synthesis.gamma_at_tenth_weights = 2.75;
  EXPECT_EQ(AsWritten(ToJson(r))["regularization"]["gamma_at_tenth_weights"], 2.75);
}

TEST(HinfResults, ANotConvergedSynthesisStillReportsItsController) {
  HinfStudyResults r = Synthesised();
  r.synthesis.status = hinf::SynthesisStatus::kNotConverged;
  EXPECT_TRUE(HasController(r.synthesis));
  const nlohmann::json j = ToJson(r);
  EXPECT_EQ(j["status"], hinf::StatusName(hinf::SynthesisStatus::kNotConverged));
  EXPECT_TRUE(j.contains("controller"));
  EXPECT_TRUE(j.contains("closed_loop_norm"));
}

TEST(HinfResults, AFailedSynthesisWritesThePlantTheStatusAndTheZerosOnly) {
  for (hinf::SynthesisStatus status :
       {hinf::SynthesisStatus::kInfeasible, hinf::SynthesisStatus::kNotStabilizable,
        hinf::SynthesisStatus::kRankCondition, hinf::SynthesisStatus::kFailed}) {
    HinfStudyResults r = Synthesised();
    r.synthesis.status = status;
    r.synthesis.message = "D12 has not full column rank";
    EXPECT_FALSE(HasController(r.synthesis));
    const nlohmann::json j = AsWritten(ToJson(r));
    EXPECT_EQ(Keys(j),
              (Strings{"control_path_zeros_per_s", "controls", "disturbances", "measurements",
                       "message", "performance_outputs", "states", "status", "summary"}))
        << hinf::StatusName(status);
    EXPECT_EQ(j["status"], hinf::StatusName(status));
    EXPECT_EQ(j["message"], "D12 has not full column rank");
    EXPECT_EQ(j["control_path_zeros_per_s"].size(), 2u);
  }
}

}  // namespace
}  // namespace design::study
