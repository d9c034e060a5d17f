#include "design/parametric/sensitivity.h"

#include <algorithm>
#include <cmath>

#include "design/core/error.h"

namespace design::parametric {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "stem:arg" split at the first colon ("" arg when there is none).
void Split(const std::string& name, std::string* stem, std::string* arg) {
  const std::size_t c = name.find(':');
  *stem = name.substr(0, c);
  *arg = c == std::string::npos ? std::string() : name.substr(c + 1);
}

double ValueOf(const std::vector<NamedValue>& values, const std::string& name) {
  for (const NamedValue& v : values) {
    if (v.name == name) return v.value.ok ? v.value.value : kNaN;
  }
  return kNaN;
}

// Whether every constraint of `problem` on `name` holds at `value`.
bool Met(const DesignProblem& problem, const std::string& name, double value, double tolerance,
         bool* constrained) {
  bool met = true;
  for (const DesignConstraint& c : problem.constraints) {
    if (c.evaluator != name) continue;
    *constrained = true;
    const double violation = c.type == optimize::Bound::kLessEqual ? (value - c.bound) / c.scale
                                                                   : (c.bound - value) / c.scale;
    met = met && std::isfinite(value) && violation <= tolerance;
  }
  return met;
}

}  // namespace

std::vector<std::string> ModelParameterNames() {
  return {"torsion_damping_ratio", "material_damping:<material>", "material_density:<material>",
          "amb_rotor_mass",        "amb_rotor_polar_inertia",     "amb_rotor_transverse_inertia",
          "amb_sensor_offset",     "joint_phase:<joint>"};
}

ModelParameter FindModelParameter(const Design& design, const std::string& name) {
  std::string stem, arg;
  Split(name, &stem, &arg);
  const Driveline& d = design.driveline;
  ModelParameter p;
  p.name = name;
  auto need_arg = [&](const char* what) {
    DESIGN_THROW_UNLESS(!arg.empty(), "model parameter '" + name + "': name the " + what + " as " +
                                          stem + ":<" + what + ">");
  };
  if (stem == "torsion_damping_ratio") {
    DESIGN_THROW_UNLESS(d.ncv.has_value(),
                        "model parameter '" + name + "': the driveline has no U-joint chain");
    p.unit = "";
    p.nominal = d.ncv->chain.torsion_damping_ratio;
    p.set = [](Design* x, double v) { x->driveline.ncv->chain.torsion_damping_ratio = v; };
  } else if (stem == "material_damping" || stem == "material_density") {
    need_arg("material");
    const int m = d.MaterialIndex(arg);
    DESIGN_THROW_UNLESS(m >= 0, "model parameter '" + name + "': no material called '" + arg + "'");
    DESIGN_THROW_UNLESS(!d.materials[static_cast<std::size_t>(m)].IsLaminate(),
                        "model parameter '" + name + "': '" + arg +
                            "' is a laminate (its constants come from the layup)");
    const material::ShaftMaterial& mat = d.materials[static_cast<std::size_t>(m)];
    const auto k = static_cast<std::size_t>(m);
    if (stem == "material_damping") {
      p.unit = "s";
      p.nominal = mat.stiffness_damping_s;
      p.set = [k](Design* x, double v) { x->driveline.materials[k].stiffness_damping_s = v; };
    } else {
      p.unit = "kg/m3";
      p.nominal = mat.density_kg_m3;
      p.set = [k](Design* x, double v) { x->driveline.materials[k].density_kg_m3 = v; };
    }
  } else if (stem == "amb_rotor_mass" || stem == "amb_rotor_polar_inertia" ||
             stem == "amb_rotor_transverse_inertia" || stem == "amb_sensor_offset") {
    DESIGN_THROW_UNLESS(!d.ambs.empty(),
                        "model parameter '" + name + "': the driveline has no AMBs");
    // Every AMB's value scaled by the same factor (nominal: the first AMB's; the others keep
    // their ratio to it).
    using Field = double control::AmbOptions::*;
    const Field f = stem == "amb_rotor_mass" ? &control::AmbOptions::rotor_mass_kg
                    : stem == "amb_rotor_polar_inertia"
                        ? &control::AmbOptions::rotor_polar_inertia_kg_m2
                    : stem == "amb_rotor_transverse_inertia"
                        ? &control::AmbOptions::rotor_transverse_inertia_kg_m2
                        : &control::AmbOptions::sensor_offset_m;
    p.unit = stem == "amb_rotor_mass" ? "kg" : stem == "amb_sensor_offset" ? "m" : "kg m2";
    p.nominal = d.ambs.front().amb.*f;
    std::vector<double> ratio;
    for (const robust::AmbSite& s : d.ambs) {
      ratio.push_back(p.nominal != 0 ? s.amb.*f / p.nominal : 1.0);
    }
    p.set = [f, ratio](Design* x, double v) {
      for (std::size_t i = 0; i < x->driveline.ambs.size(); ++i) {
        x->driveline.ambs[i].amb.*f = ratio[i] * v;
      }
    };
  } else if (stem == "joint_phase") {
    need_arg("joint");
    DESIGN_THROW_UNLESS(d.ncv.has_value(),
                        "model parameter '" + name + "': the driveline has no U-joint chain");
    const auto& joints = d.ncv->chain.joints;
    std::size_t j = joints.size();
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (joints[i].name == arg) j = i;
    }
    DESIGN_THROW_UNLESS(j < joints.size(),
                        "model parameter '" + name + "': no U-joint called '" + arg + "'");
    p.unit = "rad";
    p.relative = false;
    p.nominal = joints[j].phase_rad;
    p.set = [j](Design* x, double v) { x->driveline.ncv->chain.joints[j].phase_rad = v; };
  } else {
    std::string known;
    for (const std::string& n : ModelParameterNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown model parameter '" + name + "' (known: " + known + ")");
  }
  DESIGN_THROW_UNLESS(!p.relative || p.nominal != 0.0,
                      "model parameter '" + name +
                          "' is 0 in this design: a relative perturbation does not move it");
  return p;
}

bool SensitivityOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(relative_step > 0 && relative_step <= 0.9))
    return fail("relative_step must be in (0, 0.9]");
  if (!(absolute_step > 0 && std::isfinite(absolute_step))) {
    return fail("absolute_step must be finite and > 0");
  }
  if (!(constraint_tolerance >= 0 && std::isfinite(constraint_tolerance))) {
    return fail("constraint_tolerance must be finite and >= 0");
  }
  return parallelism.IsValid(error);
}

SensitivityResult EvaluateSensitivity(const Design& design, const DesignProblem& problem,
                                      const std::vector<ModelParameter>& parameters,
                                      const EvaluatorRegistry& registry,
                                      const SensitivityOptions& options,
                                      const std::atomic<bool>* cancel) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "SensitivityOptions: " + error);
  const std::vector<std::string> names = EvaluatorNames(problem);
  for (const std::string& n : names) registry.Get(n);
  // Design 0 the nominal, then per parameter p − h, p + h, p − h/2, p + h/2.
  constexpr double kFactors[4] = {-1.0, 1.0, -0.5, 0.5};
  std::vector<Design> designs = {design};
  std::vector<double> steps;
  for (const ModelParameter& p : parameters) {
    DESIGN_THROW_UNLESS(static_cast<bool>(p.set), "ModelParameter '" + p.name + "' has no setter");
    const double h = p.relative ? options.relative_step * p.nominal : options.absolute_step;
    steps.push_back(h);
    for (double f : kFactors) {
      Design x = design;
      p.set(&x, p.nominal + f * h);
      designs.push_back(std::move(x));
    }
  }
  std::vector<std::vector<NamedValue>> values(designs.size());
  const parallel::ParallelForSummary done = parallel::ParallelForIndex(
      options.parallelism, designs.size(),
      [&](std::size_t k, int) {
        values[k] = EvaluateAll(designs[k], names, registry, problem.settings);
      },
      cancel);
  SensitivityResult out;
  out.complete = !done.cancelled;
  out.evaluations = done.completed;
  if (!out.complete) return out;
  out.nominal = values[0];
  const double tol = options.constraint_tolerance;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    ParameterSensitivity ps;
    ps.parameter = parameters[i];
    ps.step = steps[i];
    const double h = steps[i];
    for (const std::string& n : names) {
      if (std::any_of(ps.values.begin(), ps.values.end(),
                      [&](const SensitivityValue& v) { return v.evaluator == n; })) {
        continue;  // an evaluator named twice (objective and constraint) once
      }
      SensitivityValue v;
      v.evaluator = n;
      v.nominal = ValueOf(values[0], n);
      v.minus = ValueOf(values[1 + 4 * i], n);
      v.plus = ValueOf(values[2 + 4 * i], n);
      v.minus_half = ValueOf(values[3 + 4 * i], n);
      v.plus_half = ValueOf(values[4 + 4 * i], n);
      v.derivative = (v.plus - v.minus) / (2 * h);
      v.derivative_half = (v.plus_half - v.minus_half) / h;
      const double scale = std::max(std::abs(v.derivative), std::abs(v.derivative_half));
      v.step_agreement = scale == 0 ? 0.0 : std::abs(v.derivative - v.derivative_half) / scale;
      const double p0 = ps.parameter.nominal;
      v.elasticity = (v.nominal != 0 && p0 != 0) ? v.derivative_half * p0 / v.nominal : kNaN;
      v.met_nominal = Met(problem, n, v.nominal, tol, &v.constrained);
      v.met_minus = Met(problem, n, v.minus, tol, &v.constrained);
      v.met_plus = Met(problem, n, v.plus, tol, &v.constrained);
      ps.values.push_back(v);
    }
    out.parameters.push_back(std::move(ps));
  }
  return out;
}

}  // namespace design::parametric
