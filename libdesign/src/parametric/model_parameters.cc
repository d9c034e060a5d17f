#include "design/parametric/model_parameters.h"

#include "design/core/error.h"

namespace design::parametric {

namespace {

// "stem:arg" split at the first colon ("" arg when there is none).
void Split(const std::string& name, std::string* stem, std::string* arg) {
  const std::size_t c = name.find(':');
  *stem = name.substr(0, c);
  *arg = c == std::string::npos ? std::string() : name.substr(c + 1);
}

}  // namespace

std::vector<std::string> ModelParameterNames() {
  return {"torsion_damping_ratio",
          "material_damping:<material>",
          "material_density:<material>",
          "amb_rotor_mass",
          "amb_rotor_polar_inertia",
          "amb_rotor_transverse_inertia",
          "amb_sensor_offset",
          "amb_force_constant",
          "amb_bias_current",
          "amb_gap",
          "load_inertia",
          "joint_phase:<joint>"};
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
  if (stem == "torsion_damping_ratio" || stem == "load_inertia") {
    DESIGN_THROW_UNLESS(d.ncv.has_value(),
                        "model parameter '" + name + "': the driveline has no U-joint chain");
    if (stem == "torsion_damping_ratio") {
      p.unit = "";
      p.nominal = d.ncv->chain.torsion_damping_ratio;
      p.set = [](Design* x, double v) { x->driveline.ncv->chain.torsion_damping_ratio = v; };
    } else {
      p.unit = "kg m2";
      p.nominal = d.ncv->chain.load_inertia_kg_m2;
      p.set = [](Design* x, double v) { x->driveline.ncv->chain.load_inertia_kg_m2 = v; };
    }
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
             stem == "amb_rotor_transverse_inertia" || stem == "amb_sensor_offset" ||
             stem == "amb_force_constant" || stem == "amb_bias_current" || stem == "amb_gap") {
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
                    : stem == "amb_force_constant" ? &control::AmbOptions::force_constant_N_m2_A2
                    : stem == "amb_bias_current"   ? &control::AmbOptions::bias_current_A
                    : stem == "amb_gap"            ? &control::AmbOptions::gap_m
                                                   : &control::AmbOptions::sensor_offset_m;
    p.unit = stem == "amb_rotor_mass"                           ? "kg"
             : stem == "amb_force_constant"                     ? "N m2/A2"
             : stem == "amb_bias_current"                       ? "A"
             : stem == "amb_sensor_offset" || stem == "amb_gap" ? "m"
                                                                : "kg m2";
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

}  // namespace design::parametric
