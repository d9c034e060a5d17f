#include "design/section/tube.h"

#include <cmath>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::section {

bool TubeSection::IsValid(std::string* error) const {
  if (!(std::isfinite(outer_diameter_m) && outer_diameter_m > 0.0)) {
    if (error != nullptr) *error = "outer_diameter_m must be positive";
    return false;
  }
  if (!(std::isfinite(wall_thickness_m) && wall_thickness_m > 0.0)) {
    if (error != nullptr) *error = "wall_thickness_m must be positive";
    return false;
  }
  if (wall_thickness_m > 0.5 * outer_diameter_m) {
    if (error != nullptr) {
      *error = "wall_thickness_m = " + std::to_string(wall_thickness_m) +
               " exceeds the outer radius " + std::to_string(0.5 * outer_diameter_m) +
               " (use t = Do/2 for a solid shaft)";
    }
    return false;
  }
  return true;
}

bool TubeSection::IsHollow() const { return wall_thickness_m < 0.5 * outer_diameter_m; }

TubeProperties ComputeTubeProperties(const TubeSection& section) {
  std::string why;
  DESIGN_THROW_UNLESS(section.IsValid(&why), "invalid TubeSection: " + why);
  constexpr double kPi = units::kPi;
  TubeProperties p;
  p.outer_radius_m = 0.5 * section.outer_diameter_m;
  p.inner_radius_m = section.IsHollow() ? p.outer_radius_m - section.wall_thickness_m : 0.0;
  p.mean_radius_m = p.outer_radius_m - 0.5 * section.wall_thickness_m;
  const double ro2 = p.outer_radius_m * p.outer_radius_m;
  const double ri2 = p.inner_radius_m * p.inner_radius_m;
  p.area_m2 = kPi * (ro2 - ri2);
  // Ro⁴ − Ri⁴ = (Ro² − Ri²)(Ro² + Ri²): no cancellation for thin walls.
  p.second_moment_m4 = 0.25 * kPi * (ro2 - ri2) * (ro2 + ri2);
  p.polar_moment_m4 = 2.0 * p.second_moment_m4;
  p.radius_ratio = p.inner_radius_m / p.outer_radius_m;
  return p;
}

double MassPerLength(const TubeSection& section, double density_kg_m3) {
  DESIGN_THROW_UNLESS(std::isfinite(density_kg_m3) && density_kg_m3 > 0.0,
                      "density_kg_m3 must be positive");
  return density_kg_m3 * ComputeTubeProperties(section).area_m2;
}

double TimoshenkoShearCoefficient(const TubeSection& section, double poisson_ratio) {
  DESIGN_THROW_UNLESS(std::isfinite(poisson_ratio) && poisson_ratio > -1.0 && poisson_ratio <= 0.5,
                      "poisson_ratio must lie in (-1, 0.5]");
  const double m = ComputeTubeProperties(section).radius_ratio;
  const double nu = poisson_ratio;
  const double a = (1.0 + m * m) * (1.0 + m * m);
  return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m * m);
}

}  // namespace design::section
