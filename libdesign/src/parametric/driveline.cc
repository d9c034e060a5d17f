#include "design/parametric/driveline.h"

#include <algorithm>
#include <cmath>

#include "design/core/error.h"
#include "design/core/validation.h"

namespace design::parametric {
namespace {
template <class T>
int IndexByName(const std::vector<T>& items, const std::string& name) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  return -1;
}
}  // namespace

int Driveline::MaterialIndex(const std::string& name) const { return IndexByName(materials, name); }
int Driveline::SegmentIndex(const std::string& name) const {
  return IndexByName(structure.segments, name);
}
int Driveline::AmbIndex(const std::string& name) const { return IndexByName(ambs, name); }

bool Driveline::IsValid(std::string* error) const {
  if (walls.size() != structure.segments.size()) {
    return Fail(error, "walls: " + std::to_string(walls.size()) + " entries for " +
                           std::to_string(structure.segments.size()) + " segments");
  }
  std::string why;
  for (const material::ShaftMaterial& m : materials) {
    if (!m.IsValid(&why)) return Fail(error, "materials: " + why);
  }
  for (std::size_t s = 0; s < walls.size(); ++s) {
    const SegmentWall& w = walls[s];
    const std::string where =
        "segments[" + std::to_string(s) + "] (" + structure.segments[s].name + "): ";
    if (w.material < 0) continue;
    if (w.material >= static_cast<int>(materials.size())) {
      return Fail(error, where + "material index " + std::to_string(w.material) + " out of range");
    }
    const section::TubeSection tube = SegmentTube(*this, static_cast<int>(s));
    if (!tube.IsValid(&why)) return Fail(error, where + why);
  }
  const model::RotorSpec spec = structure;
  for (const robust::AmbSite& a : ambs) {
    if (!a.IsValid(spec, &why)) return Fail(error, "ambs: " + why);
    if (!spec.segments[static_cast<std::size_t>(a.at.segment)].rotating) {
      return Fail(error, "ambs: " + a.name + " is on a foundation beam, not on a shaft");
    }
  }
  if (ncv) {
    const robust::NcvAmbDrivelineSpec& c = ncv->chain;
    if (!c.rotor.segments.empty() || !c.ambs.empty()) {
      return Fail(error,
                  "ncv: the chain must leave rotor and ambs empty (the driveline's own "
                  "are used)");
    }
    if (c.bending_stiffness_per_K != 0 || c.torsion_stiffness_per_K != 0 || c.damping_per_K != 0) {
      return Fail(error,
                  "ncv: per-kelvin sensitivities must be 0 (the materials' temperature "
                  "law applies)");
    }
    if (c.joints.empty()) return Fail(error, "ncv: no joints");
    const int n = static_cast<int>(structure.segments.size());
    for (const robust::NcvJointSite& j : c.joints) {
      for (const auto& end : {j.input_end, j.output_end}) {
        if (end && (end->segment < 0 || end->segment >= n)) {
          return Fail(error, "ncv: joint " + j.name + " names segment index " +
                                 std::to_string(end->segment) + " of " + std::to_string(n));
        }
      }
    }
  }
  return true;
}

section::TubeSection SegmentTube(const Driveline& driveline, int segment) {
  DESIGN_THROW_UNLESS(segment >= 0 && segment < static_cast<int>(driveline.walls.size()),
                      "segment index " + std::to_string(segment) + " out of range");
  const SegmentWall& w = driveline.walls[static_cast<std::size_t>(segment)];
  DESIGN_THROW_UNLESS(w.material >= 0 && w.material < static_cast<int>(driveline.materials.size()),
                      "segment " +
                          driveline.structure.segments[static_cast<std::size_t>(segment)].name +
                          " names no material");
  const material::ShaftMaterial& m = driveline.materials[static_cast<std::size_t>(w.material)];
  return section::TubeSection{w.outer_diameter_m,
                              m.IsLaminate() ? m.layup.Thickness() : w.wall_thickness_m};
}

model::BeamSection TubeBeamSection(const material::ShaftMaterialState& state,
                                   const section::TubeSection& tube) {
  const section::TubeProperties p = section::ComputeTubeProperties(tube);
  model::BeamSection s;
  s.youngs_modulus_Pa = state.youngs_modulus_Pa;
  s.shear_modulus_Pa = state.shear_modulus_Pa;
  s.density_kg_m3 = state.density_kg_m3;
  s.area_m2 = p.area_m2;
  s.area_moment_m4 = p.second_moment_m4;
  s.polar_moment_m4 = p.polar_moment_m4;
  // Cowper's coefficient takes an isotropic Poisson ratio. E/(2G) - 1 is one for an isotropic
  // material (the reader checks it), but a laminate's E*/(2G*) - 1 can leave (-1, 0.5] (a +/-30
  // degree wall at -100 degF: 0.52). The shear coefficient of a laminated tube needs the
  // transverse shear modulus, which membrane CLT does not give, so it is approximate anyway
  // (0.50-0.53 for thin tubes over that whole range); the ratio is held inside the formula's
  // domain instead of refusing the design. The Rayleigh element of the shipped FMC files has no
  // shear term at all.
  const double nu = std::min(0.5, std::max(-0.99, state.BeamPoissonRatio()));
  s.shear_coefficient = section::TimoshenkoShearCoefficient(tube, nu);
  s.structural_damping_s = state.stiffness_damping_s;
  return s;
}

model::RotorSpec StructureAt(const Driveline& driveline, double temperature_deviation_K,
                             bool with_ambs) {
  std::string why;
  DESIGN_THROW_UNLESS(driveline.IsValid(&why), "invalid parametric driveline: " + why);
  model::RotorSpec spec = driveline.structure;
  // One evaluation per material (CLT is cheap, but a driveline may have many segments).
  std::vector<material::ShaftMaterialState> states;
  states.reserve(driveline.materials.size());
  for (const material::ShaftMaterial& m : driveline.materials) {
    states.push_back(material::EvaluateShaftMaterial(m, temperature_deviation_K));
  }
  for (std::size_t s = 0; s < spec.segments.size(); ++s) {
    const SegmentWall& w = driveline.walls[s];
    if (w.material < 0) continue;
    spec.segments[s].section = TubeBeamSection(states[static_cast<std::size_t>(w.material)],
                                               SegmentTube(driveline, static_cast<int>(s)));
  }
  if (with_ambs) robust::AddAmbsToSpec(driveline.ambs, &spec);
  return spec;
}

robust::NcvAmbDrivelineSpec NcvSpecAt(const Driveline& driveline, double temperature_deviation_K) {
  DESIGN_THROW_UNLESS(driveline.ncv.has_value(),
                      "the driveline has no NCV (U-joint) couplings: give its [ncv] joints");
  robust::NcvAmbDrivelineSpec spec = driveline.ncv->chain;
  spec.rotor = StructureAt(driveline, temperature_deviation_K, false);
  spec.build = driveline.build;
  spec.ambs = driveline.ambs;
  std::string why;
  DESIGN_THROW_UNLESS(spec.IsValid(&why), "invalid AMB-NCV driveline: " + why);
  return spec;
}

std::vector<control::AxisControllerOptions> AmbControllers(const Driveline& driveline) {
  if (driveline.amb_controllers.empty()) {
    return std::vector<control::AxisControllerOptions>(driveline.ambs.size(), driveline.controller);
  }
  DESIGN_THROW_UNLESS(driveline.amb_controllers.size() == driveline.ambs.size(),
                      "Driveline: amb_controllers has " +
                          std::to_string(driveline.amb_controllers.size()) + " chains for " +
                          std::to_string(driveline.ambs.size()) + " AMBs");
  return driveline.amb_controllers;
}

control::AmbFeedback DrivelineFeedback(const Driveline& driveline,
                                       const std::vector<control::AmbPlacement>& placements) {
  if (driveline.amb_controllers.empty()) {
    return control::UniformFeedback(placements, driveline.controller);
  }
  const std::vector<control::AxisControllerOptions> chains = AmbControllers(driveline);
  DESIGN_THROW_UNLESS(placements.size() == chains.size(),
                      "DrivelineFeedback: one placement per AMB expected");
  control::AmbFeedback feedback;
  feedback.ambs = placements;
  for (const control::AxisControllerOptions& c : chains) {
    const control::AxisController axis = control::MakeAxisController(c);
    feedback.axes.push_back(axis);  // both axes of the AMB
    feedback.axes.push_back(axis);
  }
  return feedback;
}

Driveline DrivelineFromNcvSpec(const robust::NcvAmbDrivelineSpec& spec,
                               const control::AxisControllerOptions& controller) {
  Driveline d;
  d.structure = spec.rotor;
  d.build = spec.build;
  d.walls.assign(spec.rotor.segments.size(), SegmentWall{});
  d.ambs = spec.ambs;
  d.controller = controller;
  NcvCouplings c;
  c.chain = spec;
  c.chain.rotor = {};
  c.chain.ambs = {};
  d.ncv = c;
  return d;
}

double ShaftMass(const Driveline& driveline) {
  const model::RotorSpec spec = StructureAt(driveline, 0.0, false);
  double mass = 0;
  for (const model::SegmentSpec& s : spec.segments) {
    if (s.rotating) mass += s.section.density_kg_m3 * s.section.area_m2 * s.length_m;
  }
  return mass;
}

}  // namespace design::parametric
