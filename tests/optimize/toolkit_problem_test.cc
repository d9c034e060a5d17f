// Ipopt and NLopt reach the same optimum on a smooth problem built from the toolkit's own
// evaluators (issue 8): the angle θ of a balanced [+θ/−θ/+θ/−θ] FMC wall (Table 5.1 plies)
// that maximises the axial modulus E* subject to a torsional-stiffness floor G* ≥ G_min,
// both from classical lamination theory (design::material::ComputeEquivalentWall). E* falls and
// G* rises with θ on (0°, 45°), so the floor is active and the optimum is the root of
// G*(θ) = G_min, found here independently by bisection on the same CLT function.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "design/material/equivalent_wall.h"
#include "design/material/layup.h"
#include "design/material/reference_data.h"
#include "design/optimize/optimize.h"

namespace design::optimize {
namespace {

constexpr double kPi = 3.14159265358979323846;

material::EquivalentWall Wall(double theta) {
  const material::Layup layup =
      material::MakeLayup(material::reference::FmcPly(), {theta, -theta, theta, -theta},
                          material::reference::FmcPlyThickness_m());
  return material::ComputeEquivalentWall(layup);
}

double ShearFloor() { return 0.5 * Wall(kPi / 4).shear_modulus_Pa; }

Problem LayupProblem() {
  Problem p;
  p.space.continuous = {
      {"theta", "rad", 1.0 * kPi / 180, 44.0 * kPi / 180, Scaling::kLinear, 10.0 * kPi / 180}};
  const double e0 = Wall(0.0).youngs_modulus_Pa;
  const double g_min = ShearFloor();
  p.objectives = {{"axial_modulus", "Pa", Sense::kMaximize, e0}};
  p.constraints = {{"shear_modulus", "Pa", Bound::kGreaterEqual, g_min, g_min}};
  p.make_evaluator = MakeEvaluatorFactory([](const DesignPoint& d, Evaluation* e) {
    const material::EquivalentWall w = Wall(d.continuous[0]);
    e->objectives = {w.youngs_modulus_Pa};
    e->constraints = {w.shear_modulus_Pa};
  });
  return p;
}

TEST(ToolkitProblem, IpoptAndNloptReachTheRootOfTheActiveShearFloor) {
  // Independent reference: bisection of G*(θ) = G_min (G* increasing on the interval).
  const double g_min = ShearFloor();
  double lo = 1.0 * kPi / 180, hi = 44.0 * kPi / 180;
  ASSERT_LT(Wall(lo).shear_modulus_Pa, g_min);
  ASSERT_GT(Wall(hi).shear_modulus_Pa, g_min);
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (Wall(mid).shear_modulus_Pa < g_min ? lo : hi) = mid;
  }
  const double theta_ref = 0.5 * (lo + hi);
  // E* must be decreasing there, or the floor would not be active.
  ASSERT_GT(Wall(theta_ref - 1e-3).youngs_modulus_Pa, Wall(theta_ref + 1e-3).youngs_modulus_Pa);

  const Problem problem = LayupProblem();
  OptimizeOptions cobyla;
  cobyla.driver.nlopt.algorithm = NloptAlgorithm::kCobyla;
  cobyla.driver.max_evaluations = 500;
  cobyla.driver.x_tolerance = 1e-10;
  const OptimizeResult a = Optimize(problem, cobyla);
  OptimizeOptions ipopt;
  ipopt.driver.driver = Driver::kIpopt;
  ipopt.driver.ipopt.tolerance = 1e-10;
  const OptimizeResult b = Optimize(problem, ipopt);
  ASSERT_TRUE(a.feasible) << a.message;
  ASSERT_TRUE(b.feasible) << b.message;
  EXPECT_NEAR(a.best.continuous[0], theta_ref, 1e-6) << a.BriefReport();
  EXPECT_NEAR(b.best.continuous[0], theta_ref, 1e-6) << b.BriefReport();
  EXPECT_NEAR(a.best.continuous[0], b.best.continuous[0], 1e-6);
  std::printf("theta_ref = %.9f deg; COBYLA error %.2e rad, Ipopt error %.2e rad\n",
              theta_ref * 180 / kPi, a.best.continuous[0] - theta_ref,
              b.best.continuous[0] - theta_ref);
  ASSERT_EQ(b.constraints.size(), 1u);
  EXPECT_TRUE(b.constraints[0].active);
}

}  // namespace
}  // namespace design::optimize
