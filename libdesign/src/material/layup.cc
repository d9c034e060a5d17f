#include "design/material/layup.h"

#include <cmath>

#include "design/core/error.h"

namespace design::material {

double Layup::Thickness() const {
  double t = 0.0;
  for (const Ply& p : plies) t += p.thickness_m;
  return t;
}

double Layup::Density() const {
  double mass = 0.0;
  for (const Ply& p : plies) mass += p.material.density_kg_m3 * p.thickness_m;
  return mass / Thickness();
}

bool Layup::IsValid(std::string* error) const {
  if (plies.empty()) {
    if (error != nullptr) *error = "plies must not be empty";
    return false;
  }
  for (std::size_t k = 0; k < plies.size(); ++k) {
    const std::string where = "plies[" + std::to_string(k) + "].";
    std::string why;
    if (!plies[k].material.IsValid(&why)) {
      if (error != nullptr) *error = where + "material." + why;
      return false;
    }
    if (!(std::isfinite(plies[k].thickness_m) && plies[k].thickness_m > 0.0)) {
      if (error != nullptr) *error = where + "thickness_m must be positive";
      return false;
    }
    if (!std::isfinite(plies[k].angle_rad)) {
      if (error != nullptr) *error = where + "angle_rad must be finite";
      return false;
    }
  }
  return true;
}

Layup MakeLayup(const OrthotropicPly& material, const std::vector<double>& angles_rad,
                double ply_thickness_m) {
  Layup layup;
  layup.plies.reserve(angles_rad.size());
  for (double angle : angles_rad) layup.plies.push_back(Ply{material, angle, ply_thickness_m});
  return layup;
}

}  // namespace design::material
