#include "design/robust/static_alignment.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "design/control/amb.h"
#include "design/core/error.h"
#include "design/core/units.h"

namespace design::robust {

std::vector<StatorPosition> MisalignedStators(const std::vector<AmbSite>& sites, double angle_rad,
                                              double offset_m) {
  std::vector<StatorPosition> out;
  for (const AmbSite& s : sites) {
    out.push_back(
        {Eigen::Vector2d(offset_m + angle_rad * s.at.x_m, 0.0), Eigen::Vector2d(angle_rad, 0.0)});
  }
  return out;
}

namespace {

// Outer radius of a circular tube from its area and second moment: r_o² + r_i² = 4I/A and
// r_o² − r_i² = A/π.
double OuterRadius(const model::BeamSection& s) {
  return std::sqrt(0.5 * (4 * s.area_moment_m4 / s.area_m2 + s.area_m2 / units::kPi));
}

}  // namespace

StaticAlignment SolveStaticAlignment(const model::RotorModel& model,
                                     const std::vector<AmbSite>& sites,
                                     const std::vector<control::AmbPlacement>& placements,
                                     const std::vector<StatorPosition>& stators) {
  DESIGN_THROW_UNLESS(
      !sites.empty() && sites.size() == placements.size() && sites.size() == stators.size(),
      "SolveStaticAlignment: one placement and one stator position per AMB site");
  const int n = model.num_dofs(), m = 2 * static_cast<int>(sites.size());
  // [K − Σ k_x AᵀA, −k_i Aᵀ; S, 0] [q; i] = [−Σ k_x Aᵀ δ; δ]
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + m, n + m);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + m);
  a.topLeftCorner(n, n) = model.stiffness();
  for (std::size_t j = 0; j < sites.size(); ++j) {
    const control::AmbPlacement& p = placements[j];
    DESIGN_THROW_UNLESS(p.IsValid(n, nullptr), "SolveStaticAlignment: placement of " +
                                                   sites[j].name + " does not fit the model");
    const control::AmbLinearization g = p.Gains();
    const int r = n + 2 * static_cast<int>(j);
    a.topLeftCorner(n, n) -=
        g.position_stiffness_N_m * p.actuator_rows.transpose() * p.actuator_rows;
    a.block(0, r, n, 2) = -g.current_gain_N_A * p.actuator_rows.transpose();
    a.block(r, 0, 2, n) = p.sensor_rows;
    b.head(n) -= g.position_stiffness_N_m * p.actuator_rows.transpose() * stators[j].offset_m;
    b.segment(r, 2) = stators[j].offset_m + stators[j].slope * p.amb.sensor_offset_m;
  }
  // Stiffnesses (~1e8 N/m), current gains (~1e2 N/A) and unit sensor rows: equilibrate rows,
  // then columns, so that the rank decision compares like with like.
  Eigen::VectorXd dr = a.rowwise().lpNorm<Eigen::Infinity>().cwiseInverse();
  const Eigen::MatrixXd ar = dr.asDiagonal() * a;
  Eigen::VectorXd dc = ar.colwise().lpNorm<Eigen::Infinity>().transpose().cwiseInverse();
  DESIGN_THROW_UNLESS(dr.allFinite() && dc.allFinite(),
                      "SolveStaticAlignment: a DOF or AMB axis enters no equation");
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(ar * dc.asDiagonal());
  DESIGN_THROW_UNLESS(lu.isInvertible(),
                      "SolveStaticAlignment: no static equilibrium (the structure with its AMBs "
                      "holding their sensor planes is a mechanism)");
  const Eigen::VectorXd x = dc.asDiagonal() * lu.solve(dr.asDiagonal() * b);
  StaticAlignment out;
  out.displacement = x.head(n);
  const Eigen::VectorXd& q = out.displacement;

  // Bending moments at element ends from the element stiffness (exact for nodal loads), the
  // curvature M / EI per plane.
  const Eigen::VectorXd full = model.constraint_map() * q;
  std::vector<double> node_curvature(model.nodes().size(), 0.0);
  out.segment_max_curvature_per_m.assign(model.segments().size(), 0.0);
  for (int e = 0; e < static_cast<int>(model.elements().size()); ++e) {
    const model::ElementInfo& info = model.elements()[e];
    const model::SegmentSpec& seg = model.segments()[info.segment];
    if (!seg.rotating) continue;
    const model::BeamSection& s = seg.section;
    Eigen::Matrix<double, 12, 1> ue;
    ue.head<6>() = full.segment(model::kDofsPerNode * info.node_a, 6);
    ue.tail<6>() = full.segment(model::kDofsPerNode * info.node_b, 6);
    const Eigen::Matrix<double, 12, 1> fe = model.ElementMatrices(e).stiffness * ue;
    const double ei_z = s.youngs_modulus_Pa * s.area_moment_m4;
    const double ei_y =
        s.youngs_modulus_Pa * (s.area_moment_y_m4 > 0 ? s.area_moment_y_m4 : s.area_moment_m4);
    const int ty = model::DofOffset(model::Dof::kRotationY),
              tz = model::DofOffset(model::Dof::kRotationZ);
    const double r_o = OuterRadius(s);
    for (int end = 0; end < 2; ++end) {
      const int o = 6 * end;
      const double k = std::hypot(fe(o + tz) / ei_z, fe(o + ty) / ei_y);
      const int node = end == 0 ? info.node_a : info.node_b;
      node_curvature[static_cast<std::size_t>(node)] =
          std::max(node_curvature[static_cast<std::size_t>(node)], k);
      if (k > out.max_curvature_per_m) out.max_curvature_per_m = k;
      double& in_segment = out.segment_max_curvature_per_m[static_cast<std::size_t>(info.segment)];
      in_segment = std::max(in_segment, k);
      if (k * r_o > out.max_surface_strain) {
        out.max_surface_strain = k * r_o;
        out.max_strain_x_m = model.nodes()[static_cast<std::size_t>(node)].x_m;
      }
    }
  }
  for (std::size_t j = 0; j < sites.size(); ++j) {
    const control::AmbPlacement& p = placements[j];
    const control::AmbLinearization g = p.Gains();
    AmbStaticState st;
    const Eigen::Vector2d i_model = x.segment(n + 2 * static_cast<int>(j), 2);
    st.control_current_A = control::ControlAxisRotation(p.amb.control_axis_angle_rad) * i_model;
    st.coil_plane_offset_m = p.actuator_rows * q - stators[j].offset_m;
    st.force_N = g.current_gain_N_A * i_model + g.position_stiffness_N_m * st.coil_plane_offset_m;
    st.curvature_per_m = node_curvature[static_cast<std::size_t>(model.FindNode(sites[j].at))];
    out.ambs.push_back(st);
  }
  return out;
}

}  // namespace design::robust
