#include "design/analysis/mesh_convergence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "design/core/error.h"

namespace design::analysis {
namespace {

// Order p with (f1 - f2) / (f2 - f3) = (h1^p - h2^p) / (h2^p - h3^p), h = 1 / n (bisection).
double ObservedOrder(double f1, double f2, double f3, double n1, double n2, double n3) {
  const double d12 = f1 - f2, d23 = f2 - f3;
  if (d12 == 0 || d23 == 0 || (d12 > 0) != (d23 > 0)) return std::nan("");
  const double target = d12 / d23;
  auto ratio = [&](double p) {
    const double h1 = std::pow(1 / n1, p), h2 = std::pow(1 / n2, p), h3 = std::pow(1 / n3, p);
    return (h1 - h2) / (h2 - h3);
  };
  double lo = 0.25, hi = 12.0;  // ratio(p) increases with p
  if (target <= ratio(lo) || target >= ratio(hi)) return std::nan("");
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ratio(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

bool MeshConvergenceOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (elements_per_segment.size() < 2) return fail("elements_per_segment needs >= 2 levels");
  for (std::size_t i = 0; i < elements_per_segment.size(); ++i) {
    if (elements_per_segment[i] < 1) return fail("elements_per_segment entries must be >= 1");
    if (i > 0 && elements_per_segment[i] <= elements_per_segment[i - 1]) {
      return fail("elements_per_segment must be strictly increasing");
    }
  }
  if (num_modes < 1) return fail("num_modes must be >= 1");
  if (!(rigid_body_frequency_rad_s >= 0)) return fail("rigid_body_frequency_rad_s must be >= 0");
  if (!(tolerance > 0 && tolerance < 1)) return fail("tolerance must be in (0, 1)");
  return true;
}

std::string MeshConvergenceResult::BriefReport() const {
  std::ostringstream os;
  os << "mesh convergence of " << frequencies_rad_s.cols() << " modes: " << message << "\n";
  for (std::size_t k = 0;
       k < elements_per_segment.size() && static_cast<Eigen::Index>(k) < relative_error.rows();
       ++k) {
    os << "  " << elements_per_segment[k] << " elements/segment, " << num_dofs[k]
       << " DOFs: worst relative error " << relative_error.row(k).maxCoeff()
       << (static_cast<int>(k) == recommended_level ? "  <- recommended" : "") << "\n";
  }
  os << "  observed orders:";
  for (Eigen::Index m = 0; m < observed_order.size(); ++m) os << " " << observed_order(m);
  os << "\n";
  return os.str();
}

MeshConvergenceResult MeshConvergence(const model::RotorSpec& spec,
                                      const model::BuildOptions& build,
                                      const MeshConvergenceOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "MeshConvergenceOptions." + error);
  DESIGN_THROW_UNLESS(!spec.segments.empty(), "MeshConvergence: spec has no segments");
  double longest = 0;
  for (const auto& s : spec.segments) longest = std::max(longest, s.length_m);

  MeshConvergenceResult r;
  r.elements_per_segment = options.elements_per_segment;
  const int levels = static_cast<int>(options.elements_per_segment.size());
  const int nm = options.num_modes;
  r.frequencies_rad_s.resize(levels, nm);
  for (int k = 0; k < levels; ++k) {
    model::RotorSpec refined = spec;
    const int n = options.elements_per_segment[k];
    for (auto& s : refined.segments) {
      s.num_elements = options.proportional_to_length
                           ? std::max(1, static_cast<int>(std::lround(n * s.length_m / longest)))
                           : n;
    }
    const model::RotorModel m = model::BuildRotorModel(refined, build);
    r.num_dofs.push_back(m.num_dofs());
    const UndampedModesResult modes = UndampedModes(m);
    if (modes.status != Status::kSuccess) {
      r.message = "level " + std::to_string(n) + ": " + modes.message;
      return r;
    }
    int col = 0;
    for (Eigen::Index i = 0; i < modes.frequencies_rad_s.size() && col < nm; ++i) {
      if (modes.frequencies_rad_s(i) > options.rigid_body_frequency_rad_s) {
        r.frequencies_rad_s(k, col++) = modes.frequencies_rad_s(i);
      }
    }
    if (col < nm) {
      r.message = "level " + std::to_string(n) + " has only " + std::to_string(col) +
                  " flexible modes; lower num_modes or refine the coarsest level";
      return r;
    }
  }
  r.reference_rad_s = r.frequencies_rad_s.row(levels - 1).transpose();
  r.observed_order = Eigen::VectorXd::Constant(nm, std::numeric_limits<double>::quiet_NaN());
  if (levels >= 3) {
    const double n1 = options.elements_per_segment[levels - 3];
    const double n2 = options.elements_per_segment[levels - 2];
    const double n3 = options.elements_per_segment[levels - 1];
    for (int m = 0; m < nm; ++m) {
      const double f1 = r.frequencies_rad_s(levels - 3, m), f2 = r.frequencies_rad_s(levels - 2, m),
                   f3 = r.frequencies_rad_s(levels - 1, m);
      const double p = ObservedOrder(f1, f2, f3, n1, n2, n3);
      r.observed_order(m) = p;
      if (std::isfinite(p)) {
        // f(h) = f_ref + a h^p through the last two levels.
        r.reference_rad_s(m) = f3 + (f3 - f2) / (std::pow(n3 / n2, p) - 1.0);
      }
    }
  }
  r.relative_error.resize(levels, nm);
  for (int k = 0; k < levels; ++k) {
    for (int m = 0; m < nm; ++m) {
      r.relative_error(k, m) =
          std::abs(r.frequencies_rad_s(k, m) - r.reference_rad_s(m)) / r.reference_rad_s(m);
    }
  }
  for (int k = 0; k < levels; ++k) {
    if (r.relative_error.row(k).maxCoeff() <= options.tolerance) {
      r.recommended_level = k;
      break;
    }
  }
  r.status = Status::kSuccess;
  std::ostringstream os;
  if (r.recommended_level >= 0) {
    os << options.elements_per_segment[r.recommended_level] << " elements per segment keep the "
       << nm << " modes within " << options.tolerance << " of the reference";
  } else {
    os << "no level meets the tolerance " << options.tolerance;
  }
  r.message = os.str();
  return r;
}

}  // namespace design::analysis
