// A custom design study against the library API: the Configuration II FMC tube's winding angle
// and hoop-ply thickness for minimum mass, with torsional buckling and the first torsion
// frequency as constraints. The same problem a `design_optimization` study file states, written
// in C++ (design/parametric/): baseline, variables, named evaluators, one call to solve.
//
//   ./build/examples/example_design_layup

#include <cstdio>

#include "design/material/reference_data.h"
#include "design/parametric/design_problem.h"

using namespace design;

int main() {
  constexpr double kDeg = 3.14159265358979323846 / 180;
  // Baseline: one 6.667 m tube of the Table 5.1 laminate, clamped at both ends in bending,
  // torsion held at the input.
  parametric::Design base;
  material::ShaftMaterial fmc;
  fmc.name = "FMC";
  fmc.layup = material::reference::FmcLayup();
  base.driveline.materials.push_back(fmc);
  model::SegmentSpec tube;
  tube.name = "shaft";
  tube.length_m = 6.667;
  tube.num_elements = 24;
  base.driveline.structure.segments.push_back(tube);
  base.driveline.walls.push_back({0, 0.1143, 0.0});
  using model::Dof;
  base.driveline.structure.constraints = {
      {{0, 0.0},
       {Dof::kAxial, Dof::kLateralY, Dof::kLateralZ, Dof::kTorsion, Dof::kRotationY,
        Dof::kRotationZ}},
      {{0, 6.667}, {Dof::kLateralY, Dof::kLateralZ, Dof::kRotationY, Dof::kRotationZ}}};

  parametric::DesignProblem problem;
  problem.baseline = base;
  problem.variables = {
      {"theta", parametric::VariableKind::kPlyAngle, "FMC", {0, 1}, 15 * kDeg, 75 * kDeg},
      {"t_hoop", parametric::VariableKind::kPlyThickness, "FMC", {2, 3}, 0.3e-3, 1.2e-3}};
  problem.objective = {"shaft_mass_kg", optimize::Sense::kMinimize, 10.0};
  problem.constraints = {
      {"torsional_buckling_safety_factor", optimize::Bound::kGreaterEqual, 2.0, 1.0},
      {"first_torsion_frequency_Hz", optimize::Bound::kGreaterEqual, 90.0, 10.0}};

  optimize::OptimizeOptions options;
  options.driver.max_evaluations = 200;
  options.multistart.num_starts = 2;
  options.parallelism = parallel::Parallelism{2};
  const parametric::DesignSolution s =
      parametric::SolveDesignProblem(problem, parametric::BuiltinEvaluators(), options);

  std::printf("%s\n", s.result.BriefReport().c_str());
  if (s.best_values.empty()) return 1;
  std::printf("theta = %.2f deg, hoop plies %.3f mm\n", s.best_values[0] / kDeg,
              s.best_values[1] * 1e3);
  for (std::size_t k = 0; k < s.at_best.size(); ++k) {
    std::printf("  %-34s baseline %10.4g   optimum %10.4g %s\n", s.at_best[k].name.c_str(),
                s.at_baseline[k].value.value, s.at_best[k].value.value, s.at_best[k].unit.c_str());
  }
  return s.result.feasible ? 0 : 2;
}
