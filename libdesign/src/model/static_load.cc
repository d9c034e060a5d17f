#include "design/model/static_load.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::model {
namespace {

using units::kPi;

// Gauss-Legendre nodes and weights on [0, 1] (Newton on the Legendre polynomial).
void GaussLegendre(int n, std::vector<double>* x, std::vector<double>* w) {
  x->assign(n, 0.0);
  w->assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double t = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1.0);
      const double dt = p1 / dp;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    (*x)[i] = 0.5 * (1.0 - t);
    (*w)[i] = 1.0 / ((1.0 - t * t) * dp * dp);
  }
}

// Shear parameter Phi of one bending plane of an element (0 without shear).
double ShearParameter(const BeamSection& s, double I, double L, BeamTheory theory) {
  if (theory != BeamTheory::kTimoshenko) return 0.0;
  return 12.0 * s.youngs_modulus_Pa * I /
         (s.shear_coefficient * s.shear_modulus_Pa * s.area_m2 * L * L);
}

template <typename Vec3, typename Fn>
Eigen::Matrix<typename Vec3::Scalar, Eigen::Dynamic, 1> IntegrateLineLoad(
    const RotorModel& model, int segment, double start_m, double end_m, const Fn& load,
    int points) {
  using S = typename Vec3::Scalar;
  DESIGN_THROW_UNLESS(segment >= 0 && segment < static_cast<int>(model.segments().size()),
                      "LineLoadVector: segment " + std::to_string(segment) + " does not exist");
  DESIGN_THROW_UNLESS(points >= 1 && points <= 8, "LineLoadVector: points_per_element in [1, 8]");
  const SegmentSpec& seg = model.segments()[segment];
  const double tol = 1e-9 * seg.length_m;
  std::ostringstream os;
  os << "LineLoadVector: [" << start_m << ", " << end_m << "] must be an interval inside segment "
     << segment << " [" << seg.start_m << ", " << seg.start_m + seg.length_m << "]";
  DESIGN_THROW_UNLESS(
      end_m > start_m && start_m >= seg.start_m - tol && end_m <= seg.start_m + seg.length_m + tol,
      os.str());
  std::vector<double> gx, gw;
  GaussLegendre(points, &gx, &gw);
  Eigen::Matrix<S, Eigen::Dynamic, 1> full =
      Eigen::Matrix<S, Eigen::Dynamic, 1>::Zero(model.num_full_dofs());
  for (int e = 0; e < static_cast<int>(model.elements().size()); ++e) {
    const ElementInfo& el = model.elements()[e];
    if (el.segment != segment) continue;
    const double xa = model.nodes()[el.node_a].x_m, xb = model.nodes()[el.node_b].x_m;
    const double a = std::max(xa, start_m), b = std::min(xb, end_m);
    if (b - a <= tol) continue;
    Eigen::Matrix<S, 12, 1> fe = Eigen::Matrix<S, 12, 1>::Zero();
    for (int g = 0; g < points; ++g) {
      const double x = a + gx[g] * (b - a);
      const Vec3 q = load(x);
      fe += (gw[g] * (b - a)) * (ElementTranslationShape(model, e, x).transpose().cast<S>() * q);
    }
    full.segment(kDofsPerNode * el.node_a, 6) += fe.head(6);
    full.segment(kDofsPerNode * el.node_b, 6) += fe.tail(6);
  }
  return model.constraint_map().transpose().cast<S>() * full;
}

}  // namespace

bool StaticLoadCase::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!gravity_direction.allFinite()) return fail("gravity_direction must be finite");
  if (!(gravity_m_s2 >= 0 && std::isfinite(gravity_m_s2))) return fail("gravity_m_s2 must be >= 0");
  for (std::size_t i = 0; i < point_loads.size(); ++i) {
    if (!point_loads[i].force_N.allFinite() || !point_loads[i].moment_N_m.allFinite()) {
      return fail("point_loads[" + std::to_string(i) + "]: force_N and moment_N_m must be finite");
    }
  }
  for (std::size_t i = 0; i < line_loads.size(); ++i) {
    const LineLoad& l = line_loads[i];
    if (!(l.end_m > l.start_m)) {
      return fail("line_loads[" + std::to_string(i) + "]: end_m must be > start_m");
    }
    if (!l.start_N_m.allFinite() || !l.end_N_m.allFinite()) {
      return fail("line_loads[" + std::to_string(i) + "]: start_N_m and end_N_m must be finite");
    }
  }
  return true;
}

Eigen::Matrix<double, 3, 12> ElementTranslationShape(const RotorModel& model, int element,
                                                     double x_m) {
  DESIGN_THROW_UNLESS(
      element >= 0 && element < static_cast<int>(model.elements().size()),
      "ElementTranslationShape: element " + std::to_string(element) + " does not exist");
  const ElementInfo& el = model.elements()[element];
  const BeamSection& s = model.segments()[el.segment].section;
  const double L = el.length_m, x0 = model.nodes()[el.node_a].x_m;
  const double xi = (x_m - x0) / L;
  DESIGN_THROW_UNLESS(xi >= -1e-9 && xi <= 1 + 1e-9,
                      "ElementTranslationShape: x_m is not on the element");
  const BeamTheory theory = model.element_options().theory;
  const double I_z = s.area_moment_m4;
  const double I_y = s.area_moment_y_m4 > 0 ? s.area_moment_y_m4 : s.area_moment_m4;
  const auto shape_v =
      internal::EvaluatePlanarShape<double>(xi, L, ShearParameter(s, I_z, L, theory));
  const auto shape_w =
      internal::EvaluatePlanarShape<double>(xi, L, ShearParameter(s, I_y, L, theory));
  Eigen::Matrix<double, 3, 12> N = Eigen::Matrix<double, 3, 12>::Zero();
  N(0, 0) = 1.0 - xi;
  N(0, 6) = xi;
  const internal::PlanarMap vp = internal::VPlaneMap(), wp = internal::WPlaneMap();
  for (int k = 0; k < 4; ++k) {
    N(1, vp.index[k]) = vp.sign[k] * shape_v.n(k);
    N(2, wp.index[k]) = wp.sign[k] * shape_w.n(k);
  }
  return N;
}

Eigen::VectorXd LineLoadVector(const RotorModel& model, int segment, double start_m, double end_m,
                               const LineLoadFunction& load, int points_per_element) {
  return IntegrateLineLoad<Eigen::Vector3d>(model, segment, start_m, end_m, load,
                                            points_per_element);
}

Eigen::VectorXcd LineLoadVector(const RotorModel& model, int segment, double start_m, double end_m,
                                const ComplexLineLoadFunction& load, int points_per_element) {
  return IntegrateLineLoad<Eigen::Vector3cd>(model, segment, start_m, end_m, load,
                                             points_per_element);
}

Eigen::VectorXd StaticLoadVector(const RotorModel& model, const StaticLoadCase& c) {
  std::string error;
  const std::string who = c.name.empty() ? std::string("StaticLoadCase") : c.name;
  DESIGN_THROW_UNLESS(c.IsValid(&error), who + "." + error);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(model.num_dofs());
  const double norm = c.gravity_direction.norm();
  if (norm > 0 && c.gravity_m_s2 > 0) {
    f += model.unit_gravity_loads() * (c.gravity_m_s2 / norm * c.gravity_direction);
  }
  static constexpr Dof kTranslations[3] = {Dof::kAxial, Dof::kLateralY, Dof::kLateralZ};
  static constexpr Dof kRotations[3] = {Dof::kTorsion, Dof::kRotationY, Dof::kRotationZ};
  for (std::size_t i = 0; i < c.point_loads.size(); ++i) {
    const PointLoad& p = c.point_loads[i];
    int node = -1;
    try {
      node = model.FindNode(p.at);
    } catch (const InputError& e) {
      throw InputError(who + ".point_loads[" + std::to_string(i) + "].at: " + e.what());
    }
    for (int k = 0; k < 3; ++k) {
      f += model.DofRow(node, kTranslations[k]).transpose() * p.force_N(k);
      f += model.DofRow(node, kRotations[k]).transpose() * p.moment_N_m(k);
    }
  }
  for (std::size_t i = 0; i < c.line_loads.size(); ++i) {
    const LineLoad& l = c.line_loads[i];
    const double span = l.end_m - l.start_m;
    try {
      // Linear in x times a cubic shape: degree 4, exact with 4 points.
      f += LineLoadVector(model, l.segment, l.start_m, l.end_m,
                          LineLoadFunction([&](double x) -> Eigen::Vector3d {
                            const double t = (x - l.start_m) / span;
                            return (1.0 - t) * l.start_N_m + t * l.end_N_m;
                          }),
                          4);
    } catch (const InputError& e) {
      throw InputError(who + ".line_loads[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return f;
}

}  // namespace design::model
