#include "design/robust/amb_sites.h"

#include <cmath>

#include "design/core/error.h"

namespace design::robust {
namespace {

bool OnSegment(const model::RotorSpec& spec, const model::Station& s, double tolerance) {
  if (s.segment < 0 || s.segment >= static_cast<int>(spec.segments.size())) return false;
  const model::SegmentSpec& seg = spec.segments[s.segment];
  return s.x_m >= seg.start_m - tolerance && s.x_m <= seg.start_m + seg.length_m + tolerance;
}

}  // namespace

bool AmbSite::IsValid(const model::RotorSpec& spec, std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = "AMB '" + name + "': " + message;
    return false;
  };
  std::string amb_error;
  if (!amb.IsValid(&amb_error)) return fail(amb_error);
  if (at.segment < 0 || at.segment >= static_cast<int>(spec.segments.size())) {
    return fail("at.segment = " + std::to_string(at.segment) + " is not a segment index");
  }
  const model::SegmentSpec& seg = spec.segments[at.segment];
  if (!seg.rotating)
    return fail("segment '" + seg.name + "' does not rotate (an AMB is on a shaft)");
  const double tol = 1e-9 * seg.length_m;
  if (!OnSegment(spec, at, tol)) {
    return fail("at.x_m = " + std::to_string(at.x_m) + " m is outside segment '" + seg.name +
                "' [" + std::to_string(seg.start_m) + ", " +
                std::to_string(seg.start_m + seg.length_m) + "] m");
  }
  if (!OnSegment(spec, SensorStation(), tol)) {
    return fail("the sensor plane at x = " + std::to_string(SensorStation().x_m) +
                " m (actuator plane + sensor_offset_m) is outside segment '" + seg.name + "'");
  }
  return true;
}

void AddAmbsToSpec(const std::vector<AmbSite>& sites, model::RotorSpec* spec) {
  DESIGN_DEMAND(spec != nullptr);
  for (const AmbSite& site : sites) {
    std::string error;
    DESIGN_THROW_UNLESS(site.IsValid(*spec, &error), error);
    spec->extra_stations.push_back(site.at);
    spec->extra_stations.push_back(site.SensorStation());
    if (site.amb.rotor_mass_kg > 0.0 || site.amb.rotor_polar_inertia_kg_m2 > 0.0 ||
        site.amb.rotor_transverse_inertia_kg_m2 > 0.0) {
      model::DiskSpec disk;
      disk.at = site.at;
      disk.mass_kg = site.amb.rotor_mass_kg;
      disk.polar_inertia_kg_m2 = site.amb.rotor_polar_inertia_kg_m2;
      disk.transverse_inertia_kg_m2 = site.amb.rotor_transverse_inertia_kg_m2;
      spec->disks.push_back(disk);
    }
  }
}

std::vector<control::AmbPlacement> PlaceAmbs(const model::RotorModel& model,
                                             const std::vector<AmbSite>& sites,
                                             const Eigen::MatrixXd& basis) {
  DESIGN_THROW_UNLESS(basis.size() == 0 || basis.rows() == model.num_dofs(),
                      "PlaceAmbs: the basis has " + std::to_string(basis.rows()) +
                          " rows, the model " + std::to_string(model.num_dofs()) + " DOFs");
  std::vector<control::AmbPlacement> out;
  out.reserve(sites.size());
  for (const AmbSite& site : sites) {
    auto rows = [&](const model::Station& s) {
      Eigen::MatrixXd r(2, model.num_dofs());
      r.row(0) = model.DofRow(s, model::Dof::kLateralY);
      r.row(1) = model.DofRow(s, model::Dof::kLateralZ);
      if (basis.size() > 0) return Eigen::MatrixXd(r * basis);
      return r;
    };
    control::AmbPlacement p;
    p.amb = site.amb;
    p.actuator_rows = rows(site.at);
    p.sensor_rows = rows(site.SensorStation());
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace design::robust
