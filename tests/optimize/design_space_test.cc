// design/optimize/design_space.h: the scaled-box maps against their closed forms, validation
// messages that name the field, and the discrete combinations.

#include "design/optimize/design_space.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/core/error.h"

namespace design::optimize {
namespace {

DesignSpace Space() {
  DesignSpace s;
  s.continuous = {{"kp", "A/m", 1e2, 1e6, Scaling::kLog},
                  {"position", "m", 0.2, 1.4, Scaling::kLinear, 0.5}};
  s.discrete = {IntegerParameter("num_ambs", 2, 4), {"filter", "", {0.0, 1.0}}};
  return s;
}

TEST(DesignSpace, ScaledMapsMatchTheirClosedForms) {
  const DesignSpace s = Space();
  // kp = 1e4 is two of four decades above 1e2: u = 0.5; position 0.5 m: u = 0.3/1.2 = 0.25.
  const Eigen::Vector2d u = s.ToScaled(Eigen::Vector2d(1e4, 0.5));
  EXPECT_NEAR(u[0], 0.5, 1e-15);
  EXPECT_NEAR(u[1], 0.25, 1e-15);
  const Eigen::VectorXd x = s.ToPhysical(Eigen::Vector2d(0.75, 1.0));
  EXPECT_NEAR(x[0], 1e5, 1e5 * 1e-14);
  EXPECT_EQ(x[1], 1.4);  // exactly the bound
  // dx/du: x ln(b/a) for log, b − a for linear.
  const Eigen::VectorXd d = s.PhysicalPerScaled(Eigen::Vector2d(0.5, 0.1));
  EXPECT_NEAR(d[0], 1e4 * std::log(1e4), 1e-8);
  EXPECT_NEAR(d[1], 1.2, 1e-15);
  // Round trip over the box, and clamping outside it.
  double worst = 0.0;
  for (double v = 0.0; v <= 1.0; v += 0.0625) {
    const Eigen::Vector2d w(v, 1.0 - v);
    worst = std::max(worst, (s.ToScaled(s.ToPhysical(w)) - w).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LE(worst, 1e-14);
  EXPECT_EQ(s.ToScaled(Eigen::Vector2d(1e9, -5.0)), Eigen::Vector2d(1.0, 0.0));
  // Initial: NaN → centre; 0.5 m → 0.25.
  EXPECT_EQ(s.InitialScaled(), Eigen::Vector2d(0.5, 0.25));
}

TEST(DesignSpace, DiscreteCombinationsEnumerateTheProduct) {
  const DesignSpace s = Space();
  ASSERT_EQ(s.NumDiscreteCombinations(), 6u);
  EXPECT_EQ(s.DiscreteCombination(0), (std::vector<double>{2.0, 0.0}));
  EXPECT_EQ(s.DiscreteCombination(1), (std::vector<double>{3.0, 0.0}));
  EXPECT_EQ(s.DiscreteCombination(5), (std::vector<double>{4.0, 1.0}));
  DesignPoint p{Eigen::Vector2d(1e3, 0.7), {3.0, 1.0}};
  EXPECT_EQ(s.Value(p, "position"), 0.7);
  EXPECT_EQ(s.Value(p, "num_ambs"), 3.0);
  EXPECT_THROW(s.Value(p, "nope"), InputError);
}

TEST(DesignSpace, IsValidNamesTheBadField) {
  std::string error;
  DesignSpace s = Space();
  EXPECT_TRUE(s.IsValid(&error)) << error;
  s.continuous[0].lower = 0.0;
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("continuous[0] (kp): lower = 0"), std::string::npos) << error;
  EXPECT_NE(error.find("log scaling"), std::string::npos) << error;
  s = Space();
  s.continuous[1].initial = 2.0;
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("continuous[1] (position): initial"), std::string::npos) << error;
  s = Space();
  s.discrete[1].name = "kp";
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("discrete[1] (kp): name: duplicate"), std::string::npos) << error;
  s = Space();
  s.discrete[1].values = {1.0, 1.0};
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("values[1]"), std::string::npos) << error;
}

}  // namespace
}  // namespace design::optimize
