// Sensitivity of a design's criteria to model parameters (design/parametric/sensitivity.h) on
// the pinned-pinned aluminium tube, where the answers are closed forms: the shaft mass is
// proportional to the density (derivative m/ρ exactly, at both steps), the first bending
// frequency goes as ρ^(-1/2) (the FE mass matrix is proportional to ρ, so this holds for the
// discrete model too: the central differences must match the exact central differences of
// c ρ^(-1/2) and, after Richardson extrapolation of the two steps, f'(ρ) = −f/(2ρ)), the
// undamped frequencies do not depend on the material damping (derivative 0), and a constraint
// active at the nominal design is met on the side that helps it and violated on the other.
// The same numbers on 1 and 2 threads; bad names are refused.

#include "design/parametric/sensitivity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "design/core/error.h"
#include "test_designs.h"

namespace design::parametric {
namespace {

using namespace test_designs;

DesignProblem TubeProblem(double frequency_bound) {
  DesignProblem p = MinimumMassTube();
  p.constraints = {
      {"first_bending_frequency_Hz", optimize::Bound::kGreaterEqual, frequency_bound, 1.0}};
  return p;
}

const SensitivityValue& Of(const ParameterSensitivity& p, const std::string& evaluator) {
  for (const SensitivityValue& v : p.values) {
    if (v.evaluator == evaluator) return v;
  }
  throw std::runtime_error("no " + evaluator);
}

TEST(Sensitivity, DensityAndDampingOfATubeGiveTheClosedFormDerivatives) {
  Design d = AluminiumTube();
  d.driveline.materials[0].stiffness_damping_s = 1e-5;
  const EvaluatorRegistry registry = BuiltinEvaluators();
  // The nominal frequency, to make the constraint active there.
  const double f0 =
      EvaluateAll(d, {"first_bending_frequency_Hz"}, registry, {}).front().value.value;
  const DesignProblem p = TubeProblem(f0);
  const std::vector<ModelParameter> ps = {FindModelParameter(d, "material_density:Al"),
                                          FindModelParameter(d, "material_damping:Al")};
  SensitivityOptions o;
  o.relative_step = 0.1;
  const SensitivityResult r = EvaluateSensitivity(d, p, ps, registry, o);
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.evaluations, 9u);
  ASSERT_EQ(r.parameters.size(), 2u);
  const double rho = 2800, h = 0.1 * rho;
  EXPECT_DOUBLE_EQ(r.parameters[0].step, h);

  // Mass: linear in ρ.
  const SensitivityValue& m = Of(r.parameters[0], "shaft_mass_kg");
  EXPECT_NEAR(m.derivative / (m.nominal / rho), 1.0, 1e-12);
  EXPECT_NEAR(m.derivative_half / (m.nominal / rho), 1.0, 1e-12);
  EXPECT_LT(m.step_agreement, 1e-10);
  EXPECT_NEAR(m.elasticity, 1.0, 1e-12);
  EXPECT_FALSE(m.constrained);

  // Frequency: c ρ^(-1/2), so the central differences are those of that function.
  const SensitivityValue& f = Of(r.parameters[0], "first_bending_frequency_Hz");
  auto g = [&](double x) { return f.nominal * std::sqrt(rho / x); };
  const double exact_h = (g(rho + h) - g(rho - h)) / (2 * h);
  const double exact_half = (g(rho + h / 2) - g(rho - h / 2)) / h;
  EXPECT_NEAR(f.derivative / exact_h, 1.0, 1e-9);
  EXPECT_NEAR(f.derivative_half / exact_half, 1.0, 1e-9);
  const double richardson = (4 * f.derivative_half - f.derivative) / 3;
  const double closed = -f.nominal / (2 * rho);
  std::cout << "[ achieved ] df/drho: h " << f.derivative << ", h/2 " << f.derivative_half
            << ", Richardson " << richardson << ", closed form " << closed << "\n";
  EXPECT_NEAR(richardson / closed, 1.0, 1e-4);
  EXPECT_GT(std::abs(f.derivative / closed - 1.0), 1e-4);  // the extrapolation did something
  EXPECT_NEAR(f.elasticity, -0.5, 2e-3);
  // Active at p: a denser tube is slower (violated), a lighter one faster (met).
  EXPECT_TRUE(f.constrained);
  EXPECT_TRUE(f.met_nominal);
  EXPECT_FALSE(f.met_plus);
  EXPECT_TRUE(f.met_minus);

  // Damping: the undamped frequency and the mass do not move.
  const SensitivityValue& fd = Of(r.parameters[1], "first_bending_frequency_Hz");
  EXPECT_EQ(fd.derivative, 0.0);
  EXPECT_EQ(fd.step_agreement, 0.0);
  EXPECT_TRUE(fd.met_minus && fd.met_plus);

  // Any thread count: the same numbers.
  o.parallelism = parallel::Parallelism{2};
  const SensitivityResult r2 = EvaluateSensitivity(d, p, ps, registry, o);
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t k = 0; k < r.parameters[i].values.size(); ++k) {
      EXPECT_EQ(r2.parameters[i].values[k].plus, r.parameters[i].values[k].plus);
      EXPECT_EQ(r2.parameters[i].values[k].minus_half, r.parameters[i].values[k].minus_half);
    }
  }
}

// The AMB and chain parameters the uncertainty grid also perturbs: each reads and sets its own
// field, on every AMB by the same factor.
TEST(ModelParameters, AmbAndChainParametersSetTheirFieldsOnEveryAmb) {
  const Design d = ConfigurationOne();
  struct Case {
    const char* name;
    double control::AmbOptions::*field;
  };
  for (const Case& c : {Case{"amb_force_constant", &control::AmbOptions::force_constant_N_m2_A2},
                        Case{"amb_bias_current", &control::AmbOptions::bias_current_A},
                        Case{"amb_gap", &control::AmbOptions::gap_m}}) {
    const ModelParameter p = FindModelParameter(d, c.name);
    EXPECT_TRUE(p.relative) << c.name;
    EXPECT_EQ(p.nominal, d.driveline.ambs.front().amb.*c.field) << c.name;
    Design x = d;
    p.set(&x, 1.5 * p.nominal);
    for (std::size_t k = 0; k < d.driveline.ambs.size(); ++k) {
      EXPECT_EQ(x.driveline.ambs[k].amb.*c.field, 1.5 * (d.driveline.ambs[k].amb.*c.field))
          << c.name << " AMB " << k;
    }
  }
  const ModelParameter j = FindModelParameter(d, "load_inertia");
  EXPECT_EQ(j.nominal, 12.5);  // Table 4.1
  Design x = d;
  j.set(&x, 25.0);
  EXPECT_EQ(x.driveline.ncv->chain.load_inertia_kg_m2, 25.0);
}

TEST(Sensitivity, UnknownOrAbsentParametersAreRefused) {
  const Design tube = AluminiumTube();
  EXPECT_THROW(FindModelParameter(tube, "no_such_parameter"), InputError);
  EXPECT_THROW(FindModelParameter(tube, "material_density:steel"), InputError);
  EXPECT_THROW(FindModelParameter(tube, "material_density"), InputError);
  EXPECT_THROW(FindModelParameter(tube, "torsion_damping_ratio"), InputError);  // no U-joints
  EXPECT_THROW(FindModelParameter(tube, "amb_rotor_mass"), InputError);         // no AMBs
  EXPECT_THROW(FindModelParameter(tube, "material_damping:Al"), InputError);    // 0: relative
  const Design fmc = FmcTube(45 * kDeg, 0.772e-3);
  EXPECT_THROW(FindModelParameter(fmc, "material_density:" + fmc.driveline.materials[0].name),
               InputError);  // a laminate
  const Design c1 = ConfigurationOne();
  const ModelParameter phase = FindModelParameter(c1, "joint_phase:B");
  EXPECT_FALSE(phase.relative);
  EXPECT_NEAR(phase.nominal, 90 * kDeg, 1e-12);
  EXPECT_THROW(FindModelParameter(c1, "joint_phase:D"), InputError);
  Design moved = c1;
  FindModelParameter(c1, "amb_rotor_mass").set(&moved, 1.29);
  for (const robust::AmbSite& s : moved.driveline.ambs) EXPECT_DOUBLE_EQ(s.amb.rotor_mass_kg, 1.29);
  SensitivityOptions bad;
  bad.relative_step = 0.0;
  EXPECT_THROW(EvaluateSensitivity(tube, TubeProblem(1.0), {}, BuiltinEvaluators(), bad),
               InputError);
}

}  // namespace
}  // namespace design::parametric
