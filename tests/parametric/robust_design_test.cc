// The robust (min-max) driver against closed-form min-max problems: the optimum of
// max_p (x − p)² over a grid of p is the grid's midrange with the half range squared as value,
// and the loop's rounds follow by hand from the start design (see each test).

#include "design/parametric/robust_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "design/core/error.h"

namespace design::parametric {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// g(x, p) = |x − c(p)|² with the centres c of the grid (one "case" per centre, speed unused).
class EnclosingBall final : public RobustDesignProblem {
 public:
  explicit EnclosingBall(std::vector<std::vector<double>> centres, double lo = -5, double hi = 5)
      : centres_(std::move(centres)), lo_(lo), hi_(hi) {}

  double G(const double* x, std::size_t c) const {
    double s = 0.0;
    for (std::size_t k = 0; k < centres_[c].size(); ++k) {
      s += (x[k] - centres_[c][k]) * (x[k] - centres_[c][k]);
    }
    return s;
  }

  optimize::Problem Problem(const std::vector<GridPoint>& critical,
                            const std::vector<double>& start) const override {
    optimize::Problem p;
    for (std::size_t k = 0; k < start.size(); ++k) {
      p.space.continuous.push_back(
          {"x" + std::to_string(k), "", lo_, hi_, optimize::Scaling::kLinear, start[k]});
    }
    p.objectives = {{"worst", "", optimize::Sense::kMinimize, 1.0, 1.0}};
    p.make_evaluator = optimize::MakeEvaluatorFactory(
        [this, &critical](const optimize::DesignPoint& x, optimize::Evaluation* out) {
          double worst = -std::numeric_limits<double>::infinity();
          for (const GridPoint& q : critical) {
            worst = std::max(worst, G(x.continuous.data(), q.case_index));
          }
          out->objectives = {worst};
        });
    return p;
  }

  GridVerification Verify(const std::vector<double>& x, const std::string& tag) const override {
    tags.push_back(tag);
    GridVerification v;
    if (interrupt_at == static_cast<int>(tags.size())) return v;  // complete = false
    v.complete = true;
    v.worst = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < centres_.size(); ++c) {
      v.points.push_back({0.0, c});
      v.values.push_back(G(x.data(), c));
      v.worst = std::max(v.worst, v.values.back());
    }
    return v;
  }

  mutable std::vector<std::string> tags;
  int interrupt_at{0};  // 1-based verification to interrupt; 0: none

 private:
  std::vector<std::vector<double>> centres_;
  double lo_, hi_;
};

RobustDesignOptions Options(int initial, int added, int max_evaluations = 200) {
  RobustDesignOptions o;
  o.active_set.initial_points = initial;
  o.active_set.points_added = added;
  o.active_set.agreement_tolerance = 1e-4;
  o.active_set.max_rounds = 6;
  o.optimize = [max_evaluations](int) {
    optimize::OptimizeOptions oo;
    oo.driver.nlopt.algorithm = optimize::NloptAlgorithm::kCobyla;
    oo.driver.max_evaluations = max_evaluations;
    oo.driver.x_tolerance = 1e-10;
    oo.driver.f_tolerance = 1e-12;
    oo.multistart.num_starts = 1;
    return oo;
  };
  return o;
}

std::vector<std::vector<double>> Line(double from, double to, int n) {
  std::vector<std::vector<double>> c;
  for (int i = 0; i < n; ++i) c.push_back({from + (to - from) * i / (n - 1)});
  return c;
}

// p ∈ {−1, −0.9, …, 3}: min_x max_p (x − p)² = 4 at x = 1. From x = −1.5 the start's two worst
// points are 3 and 2.9; round 1's optimum over them (2.95) is worst at −1 and −0.9 on the grid,
// which round 2 adds; round 2's optimum is the true one and the grid agrees.
TEST(RobustDesign, OneDimensionalMinMaxTakesTheRoundsPredictedByHand) {
  const EnclosingBall problem(Line(-1, 3, 41));
  const RobustDesignResult r = SolveRobustDesign(problem, {-1.5}, Options(2, 2));
  ASSERT_EQ(r.status, RobustDesignResult::Status::kAgreed) << r.message;
  ASSERT_EQ(r.rounds.size(), 2u);
  EXPECT_EQ(r.verifications, 3);
  EXPECT_EQ(r.rounds[0].critical_points, 2u);
  EXPECT_NEAR(r.rounds[0].x[0], 2.95, 1e-4);
  EXPECT_NEAR(r.rounds[0].verification.worst, 3.95 * 3.95, 1e-3);
  EXPECT_EQ(r.rounds[1].critical_points, 4u);
  EXPECT_NEAR(r.x[0], 1.0, 1e-4);
  EXPECT_NEAR(r.rounds[1].verification.worst, 4.0, 1e-3);
  ASSERT_EQ(r.final_set.size(), 4u);
  EXPECT_EQ(r.final_set[0].case_index, 40u);  // p = 3
  EXPECT_EQ(r.final_set[2].case_index, 0u);   // p = −1
  EXPECT_EQ(problem.tags,
            (std::vector<std::string>{"full_box_thesis", "full_box_round1", "full_box_round2"}));
}

// 36 centres on a circle of radius 1 about (0.3, −0.2): the smallest enclosing ball of the
// centres is that circle, so the min-max value is 1 at its centre.
TEST(RobustDesign, EnclosingCircleOfPointsOnACircle) {
  std::vector<std::vector<double>> c;
  for (int k = 0; k < 36; ++k) {
    c.push_back({0.3 + std::cos(2 * kPi * k / 36), -0.2 + std::sin(2 * kPi * k / 36)});
  }
  const EnclosingBall problem(c);
  const RobustDesignResult r = SolveRobustDesign(problem, {2.0, 2.0}, Options(3, 3, 400));
  ASSERT_EQ(r.status, RobustDesignResult::Status::kAgreed) << r.message;
  EXPECT_NEAR(r.x[0], 0.3, 2e-3);
  EXPECT_NEAR(r.x[1], -0.2, 2e-3);
  EXPECT_NEAR(r.last()->verification.worst, 1.0, 5e-3);
  // The critical set is a handful of the 36 points, not the grid.
  EXPECT_LT(r.final_set.size(), 20u);
  EXPECT_GE(r.final_set.size(), 3u);
}

TEST(RobustDesign, AnInterruptedVerificationIsReportedWithItsTag) {
  EnclosingBall problem(Line(-1, 3, 41));
  problem.interrupt_at = 2;
  const RobustDesignResult r = SolveRobustDesign(problem, {-1.5}, Options(2, 2));
  EXPECT_EQ(r.status, RobustDesignResult::Status::kIncomplete);
  EXPECT_EQ(r.incomplete_tag, "full_box_round1");
  EXPECT_EQ(r.verifications, 1);
}

TEST(RobustDesign, StopsWithoutAgreementWhenRoundsRunOut) {
  const EnclosingBall problem(Line(-1, 3, 41));
  RobustDesignOptions o = Options(1, 1);
  o.active_set.max_rounds = 1;  // round 1 over {3} alone cannot see the point −1
  const RobustDesignResult r = SolveRobustDesign(problem, {-1.5}, o);
  EXPECT_EQ(r.status, RobustDesignResult::Status::kNotAgreed);
  EXPECT_NE(r.message.find("NOT agreed"), std::string::npos);
}

// A problem whose critical-set optimum moves to x = r in round r and whose grid worst at x is
// {1: 2.0, 2: 1.0, 3: 3.0}: the loop never agrees (the set's worst is 0), and the design it
// reports is round 2's, the best verified, not the last.
class MovingOptimum final : public RobustDesignProblem {
 public:
  optimize::Problem Problem(const std::vector<GridPoint>& critical,
                            const std::vector<double>& start) const override {
    const double target = static_cast<double>(critical.size());  // one point added per round
    optimize::Problem p;
    p.space.continuous = {{"x", "", 0.0, 5.0, optimize::Scaling::kLinear, start[0]}};
    p.objectives = {{"worst", "", optimize::Sense::kMinimize, 1.0, 1.0}};
    p.make_evaluator = optimize::MakeEvaluatorFactory(
        [target](const optimize::DesignPoint& x, optimize::Evaluation* out) {
          out->objectives = {(x.continuous[0] - target) * (x.continuous[0] - target)};
        });
    return p;
  }
  GridVerification Verify(const std::vector<double>& x, const std::string&) const override {
    GridVerification v;
    v.complete = true;
    const int r = static_cast<int>(std::lround(x[0]));
    v.worst = r == 1 ? 2.0 : r == 2 ? 1.0 : r == 3 ? 3.0 : 5.0;
    for (std::size_t i = 0; i < 5; ++i) {
      v.points.push_back({static_cast<double>(i), 0});
      v.values.push_back(i == static_cast<std::size_t>(r) ? v.worst : 0.0);
    }
    return v;
  }
};

TEST(RobustDesign, ReportsTheBestVerifiedRoundWhenLaterRoundsVerifyWorse) {
  RobustDesignOptions o = Options(1, 1);
  o.active_set.max_rounds = 3;
  const RobustDesignResult r = SolveRobustDesign(MovingOptimum{}, {0.0}, o);
  ASSERT_EQ(r.rounds.size(), 3u);
  EXPECT_EQ(r.status, RobustDesignResult::Status::kNotAgreed);
  EXPECT_EQ(r.best_round, 1u);
  EXPECT_NEAR(r.x[0], 2.0, 1e-6);
  EXPECT_EQ(r.best()->verification.worst, 1.0);
  EXPECT_NE(r.message.find("round 2"), std::string::npos) << r.message;
}

TEST(RobustDesign, WorstPointsPutFailedEvaluationsFirstAndSkipKnownPoints) {
  GridVerification v;
  v.complete = true;
  v.points = {{1, 0}, {2, 0}, {3, 0}, {4, 0}};
  v.values = {0.5, std::numeric_limits<double>::quiet_NaN(), 2.0, 2.0};
  std::vector<GridPoint> set = {{3, 0}};
  AddWorstPoints(v, 2, &set);
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(set[1].speed_rad_s, 2);  // NaN: worst
  EXPECT_EQ(set[2].speed_rad_s, 4);  // 2.0 tie: (3, 0) is known, so the next in grid order
}

TEST(RobustDesign, RejectsBadOptions) {
  const EnclosingBall problem(Line(-1, 3, 5));
  RobustDesignOptions o = Options(0, 1);
  EXPECT_THROW(SolveRobustDesign(problem, {0.0}, o), InputError);
  o = Options(1, 1);
  o.optimize = nullptr;
  EXPECT_THROW(SolveRobustDesign(problem, {0.0}, o), InputError);
}

}  // namespace
}  // namespace design::parametric
