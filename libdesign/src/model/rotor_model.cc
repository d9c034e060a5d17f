#include "design/model/rotor_model.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "design/core/error.h"

namespace design::model {
namespace {

std::string Where(const char* list, std::size_t i) {
  std::ostringstream os;
  os << list << "[" << i << "]";
  return os.str();
}

// Disjoint-set forest over full DOFs, for rigid and pinned ties.
struct DofUnion {
  std::vector<int> parent;
  explicit DofUnion(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Stamps k * (e_a - e_b)(e_a - e_b)^T; b < 0 means ground.
void AddSpring(int a, int b, double k, Eigen::MatrixXd* m) {
  (*m)(a, a) += k;
  if (b >= 0) {
    (*m)(b, b) += k;
    (*m)(a, b) -= k;
    (*m)(b, a) -= k;
  }
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d s;
  s << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return s;
}

}  // namespace

bool BuildOptions::IsValid(std::string* error) const {
  if (!(station_tolerance > 0.0 && station_tolerance < 1e-3)) {
    if (error) *error = "station_tolerance must be in (0, 1e-3)";
    return false;
  }
  return true;
}

bool IsValid(const BeamSection& s, BeamTheory theory, std::string* error) {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(s.youngs_modulus_Pa > 0)) return fail("youngs_modulus_Pa must be > 0");
  if (!(s.shear_modulus_Pa > 0)) return fail("shear_modulus_Pa must be > 0");
  if (!(s.density_kg_m3 >= 0)) return fail("density_kg_m3 must be >= 0");
  if (!(s.area_m2 > 0)) return fail("area_m2 must be > 0");
  if (!(s.area_moment_m4 > 0)) return fail("area_moment_m4 must be > 0");
  if (!(s.polar_moment_m4 > 0)) return fail("polar_moment_m4 must be > 0");
  if (theory == BeamTheory::kTimoshenko && !(s.shear_coefficient > 0)) {
    return fail("shear_coefficient must be > 0 for a Timoshenko element");
  }
  if (!(s.structural_damping_s >= 0)) return fail("structural_damping_s must be >= 0");
  if (!(s.area_moment_y_m4 >= 0))
    return fail("area_moment_y_m4 must be >= 0 (0: = area_moment_m4)");
  if (!(s.torsion_constant_m4 >= 0)) {
    return fail("torsion_constant_m4 must be >= 0 (0: = polar_moment_m4)");
  }
  return true;
}

int RotorModel::FindNode(const Station& st) const {
  DESIGN_THROW_UNLESS(
      st.segment >= 0 && st.segment < static_cast<int>(segment_lengths_.size()),
      "station names segment " + std::to_string(st.segment) + ", which does not exist");
  const double tol = station_tolerance_ * segment_lengths_[st.segment];
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    if (nodes_[n].segment == st.segment && std::abs(nodes_[n].x_m - st.x_m) <= tol) {
      return static_cast<int>(n);
    }
  }
  std::ostringstream os;
  os << "no node at x_m = " << st.x_m << " on segment " << st.segment
     << " (list the station in RotorSpec::extra_stations)";
  throw InputError(os.str());
}

Eigen::RowVectorXd RotorModel::DofRow(int node, Dof dof) const {
  DESIGN_THROW_UNLESS(node >= 0 && node < static_cast<int>(nodes_.size()), "node out of range");
  return constraint_map_.row(FullDofIndex(node, dof));
}

int RotorModel::FirstNode(int segment) const {
  DESIGN_THROW_UNLESS(segment >= 0 && segment < static_cast<int>(first_node_.size()),
                      "segment " + std::to_string(segment) + " does not exist");
  return first_node_[segment];
}

int RotorModel::LastNode(int segment) const {
  DESIGN_THROW_UNLESS(segment >= 0 && segment < static_cast<int>(last_node_.size()),
                      "segment " + std::to_string(segment) + " does not exist");
  return last_node_[segment];
}

ShaftElementMatrices RotorModel::ElementMatrices(int element) const {
  DESIGN_THROW_UNLESS(element >= 0 && element < static_cast<int>(elements_.size()),
                      "element " + std::to_string(element) + " does not exist");
  const ElementInfo& e = elements_[element];
  return ComputeShaftElementMatrices(segments_[e.segment].section, e.length_m, element_options_);
}

Eigen::VectorXd RotorModel::ReduceLoad(const Eigen::VectorXd& full_load) const {
  DESIGN_THROW_UNLESS(full_load.size() == num_full_dofs(),
                      "ReduceLoad: the load has " + std::to_string(full_load.size()) +
                          " entries, the model " + std::to_string(num_full_dofs()) + " full DOFs");
  return constraint_map_.transpose() * full_load;
}

SystemMatrices RotorModel::MatricesAt(double speed_rad_s) const {
  SystemMatrices m;
  m.mass = mass_;
  m.damping = damping_ + speed_rad_s * gyroscopic_;
  m.stiffness = stiffness_ + load_stiffness_ + speed_rad_s * rotating_damping_;
  return m;
}

RotorModel BuildRotorModel(const RotorSpec& spec, const BuildOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "BuildOptions." + error);
  const int num_segments = static_cast<int>(spec.segments.size());
  DESIGN_THROW_UNLESS(num_segments > 0, "RotorSpec.segments is empty");
  for (int i = 0; i < num_segments; ++i) {
    const SegmentSpec& s = spec.segments[i];
    const std::string w = Where("segments", i);
    DESIGN_THROW_UNLESS(s.length_m > 0, w + ".length_m must be > 0");
    DESIGN_THROW_UNLESS(s.num_elements >= 1, w + ".num_elements must be >= 1");
    DESIGN_THROW_UNLESS(IsValid(s.section, options.element.theory, &error),
                        w + ".section." + error);
    DESIGN_THROW_UNLESS(!s.rotating || s.section.area_moment_y_m4 == 0.0 ||
                            s.section.area_moment_y_m4 == s.section.area_moment_m4,
                        w + ".section.area_moment_y_m4 differs from area_moment_m4 on a rotating "
                            "segment (only a non-rotating foundation beam may be asymmetric)");
  }

  RotorModel model;
  model.station_tolerance_ = options.station_tolerance;
  model.segments_ = spec.segments;
  model.element_options_ = options.element;
  for (const auto& s : spec.segments) model.segment_lengths_.push_back(s.length_m);

  // --- Stations per segment: every attachment gets a node. ---
  std::vector<std::vector<double>> breaks(num_segments);
  auto add_station = [&](const Station& st, const std::string& who, bool want_rotating,
                         bool check_kind) {
    DESIGN_THROW_UNLESS(st.segment >= 0 && st.segment < num_segments,
                        who + ".segment = " + std::to_string(st.segment) + " does not exist");
    const SegmentSpec& s = spec.segments[st.segment];
    const double tol = options.station_tolerance * s.length_m;
    std::ostringstream os;
    os << who << ".x_m = " << st.x_m << " is outside segment " << st.segment << " [" << s.start_m
       << ", " << s.start_m + s.length_m << "]";
    DESIGN_THROW_UNLESS(st.x_m >= s.start_m - tol && st.x_m <= s.start_m + s.length_m + tol,
                        os.str());
    if (check_kind) {
      DESIGN_THROW_UNLESS(
          s.rotating == want_rotating,
          who + " must lie on a " + (want_rotating ? "rotating" : "non-rotating") + " segment");
    }
    breaks[st.segment].push_back(st.x_m);
  };
  for (std::size_t i = 0; i < spec.disks.size(); ++i) {
    add_station(spec.disks[i].at, Where("disks", i) + ".at", true, true);
  }
  for (std::size_t i = 0; i < spec.lumped_masses.size(); ++i) {
    add_station(spec.lumped_masses[i].at, Where("lumped_masses", i) + ".at", false, true);
  }
  for (std::size_t i = 0; i < spec.bearings.size(); ++i) {
    add_station(spec.bearings[i].at, Where("bearings", i) + ".at", true, false);
    if (!spec.bearings[i].mount.to_ground) {
      add_station(spec.bearings[i].mount.at, Where("bearings", i) + ".mount.at", false, true);
    }
  }
  for (std::size_t i = 0; i < spec.dampers.size(); ++i) {
    add_station(spec.dampers[i].at, Where("dampers", i) + ".at", true, false);
    if (!spec.dampers[i].mount.to_ground) {
      add_station(spec.dampers[i].mount.at, Where("dampers", i) + ".mount.at", false, true);
    }
  }
  for (std::size_t i = 0; i < spec.constraints.size(); ++i) {
    add_station(spec.constraints[i].at, Where("constraints", i) + ".at", true, false);
  }
  for (std::size_t i = 0; i < spec.extra_stations.size(); ++i) {
    add_station(spec.extra_stations[i], Where("extra_stations", i), true, false);
  }

  // --- Mesh: uniform elements, with the stations inserted as break points. ---
  struct Element {
    int segment, node_a, node_b;
    double length;
  };
  std::vector<Element> elements;
  std::vector<int> first_node(num_segments), last_node(num_segments);
  for (int i = 0; i < num_segments; ++i) {
    const SegmentSpec& s = spec.segments[i];
    const double tol = options.station_tolerance * s.length_m;
    std::vector<double> b = breaks[i];
    b.push_back(s.start_m);
    b.push_back(s.start_m + s.length_m);
    for (double& x : b) x = std::clamp(x, s.start_m, s.start_m + s.length_m);
    std::sort(b.begin(), b.end());
    std::vector<double> uniq;
    for (double x : b) {
      if (uniq.empty() || x - uniq.back() > tol) uniq.push_back(x);
    }
    uniq.back() = s.start_m + s.length_m;
    std::vector<double> xs = {uniq.front()};
    for (std::size_t k = 0; k + 1 < uniq.size(); ++k) {
      const double span = uniq[k + 1] - uniq[k];
      const int n = std::max(1, static_cast<int>(std::lround(s.num_elements * span / s.length_m)));
      for (int e = 1; e <= n; ++e) xs.push_back(e == n ? uniq[k + 1] : uniq[k] + span * e / n);
    }
    first_node[i] = static_cast<int>(model.nodes_.size());
    for (std::size_t k = 0; k < xs.size(); ++k) {
      model.nodes_.push_back({i, xs[k], s.rotating});
      if (k > 0) {
        const int nb = static_cast<int>(model.nodes_.size()) - 1;
        elements.push_back({i, nb - 1, nb, xs[k] - xs[k - 1]});
      }
    }
    last_node[i] = static_cast<int>(model.nodes_.size()) - 1;
  }
  model.first_node_ = first_node;
  model.last_node_ = last_node;
  for (const Element& e : elements) {
    model.elements_.push_back({e.segment, e.node_a, e.node_b, e.length});
  }

  const int nfull = kDofsPerNode * static_cast<int>(model.nodes_.size());
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nfull, nfull);
  Eigen::MatrixXd G = M, K = M, C = M, Krd = M, Kload = M, Ktorque = M;
  auto dof = [](int node, Dof d) { return kDofsPerNode * node + DofOffset(d); };

  // --- Shaft and foundation elements. ---
  for (const Element& e : elements) {
    const SegmentSpec& s = spec.segments[e.segment];
    const ShaftElementMatrices em =
        ComputeShaftElementMatrices(s.section, e.length, options.element);
    const int a = kDofsPerNode * e.node_a, b = kDofsPerNode * e.node_b;
    auto stamp = [&](const ElementMatrix<double>& src, double scale, Eigen::MatrixXd* dst) {
      if (scale == 0.0) return;
      dst->block<6, 6>(a, a) += scale * src.block<6, 6>(0, 0);
      dst->block<6, 6>(a, b) += scale * src.block<6, 6>(0, 6);
      dst->block<6, 6>(b, a) += scale * src.block<6, 6>(6, 0);
      dst->block<6, 6>(b, b) += scale * src.block<6, 6>(6, 6);
    };
    stamp(em.mass, 1.0, &M);
    stamp(em.stiffness, 1.0, &K);
    stamp(em.structural_damping, 1.0, &C);
    stamp(em.axial_load, s.axial_force_N, &Kload);
    stamp(em.axial_torque, s.torque_N_m, &Kload);
    if (s.rotating) {
      stamp(em.gyroscopic, 1.0, &G);
      stamp(em.rotating_damping, 1.0, &Krd);
      stamp(em.axial_torque, 1.0, &Ktorque);
    }
  }

  // --- Disks (rotating rigid bodies, CoM on the axis). ---
  for (std::size_t i = 0; i < spec.disks.size(); ++i) {
    const DiskSpec& d = spec.disks[i];
    const std::string w = Where("disks", i);
    DESIGN_THROW_UNLESS(
        d.mass_kg >= 0 && d.polar_inertia_kg_m2 >= 0 && d.transverse_inertia_kg_m2 >= 0,
        w + ": mass_kg and inertias must be >= 0");
    const int n = model.FindNode(d.at);
    for (Dof t : {Dof::kAxial, Dof::kLateralY, Dof::kLateralZ})
      M(dof(n, t), dof(n, t)) += d.mass_kg;
    M(dof(n, Dof::kTorsion), dof(n, Dof::kTorsion)) += d.polar_inertia_kg_m2;
    M(dof(n, Dof::kRotationY), dof(n, Dof::kRotationY)) += d.transverse_inertia_kg_m2;
    M(dof(n, Dof::kRotationZ), dof(n, Dof::kRotationZ)) += d.transverse_inertia_kg_m2;
    // I_d th_y'' + I_p Omega th_z' = M_y, I_d th_z'' - I_p Omega th_y' = M_z (Euler's equations
    // about the spinning axis, small tilt).
    G(dof(n, Dof::kRotationY), dof(n, Dof::kRotationZ)) += d.polar_inertia_kg_m2;
    G(dof(n, Dof::kRotationZ), dof(n, Dof::kRotationY)) -= d.polar_inertia_kg_m2;
  }

  // --- Lumped rigid masses with a CoM offset (tail mass, Eq. 2.21). ---
  for (std::size_t i = 0; i < spec.lumped_masses.size(); ++i) {
    const LumpedMassSpec& lm = spec.lumped_masses[i];
    DESIGN_THROW_UNLESS(lm.mass_kg >= 0 && (lm.inertia_kg_m2.array() >= 0).all(),
                        Where("lumped_masses", i) + ": mass_kg and inertia_kg_m2 must be >= 0");
    const int n = model.FindNode(lm.at);
    // CoM velocity u_dot + th_dot x r = u_dot - [r]x th_dot, DOFs [u v w | phi th_y th_z].
    const Eigen::Matrix3d S = Skew(lm.offset_m);
    Eigen::Matrix<double, 6, 6> m6;
    m6.topLeftCorner<3, 3>() = lm.mass_kg * Eigen::Matrix3d::Identity();
    m6.topRightCorner<3, 3>() = -lm.mass_kg * S;
    m6.bottomLeftCorner<3, 3>() = lm.mass_kg * S;
    m6.bottomRightCorner<3, 3>() =
        Eigen::Matrix3d(lm.inertia_kg_m2.asDiagonal()) - lm.mass_kg * S * S;
    M.block<6, 6>(kDofsPerNode * n, kDofsPerNode * n) += m6;
  }

  // --- Bearings and dampers: lateral coupling to ground or to a foundation point. ---
  // The mount point displaces as (v_f - phi_f r_z, w_f + phi_f r_y): the relative displacement
  // is d = B q with B a 2 x nfull matrix (Eq. 2.29).
  auto relative_map = [&](int shaft_node, const Mount& mount) {
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2, nfull);
    B(0, dof(shaft_node, Dof::kLateralY)) = 1.0;
    B(1, dof(shaft_node, Dof::kLateralZ)) = 1.0;
    if (!mount.to_ground) {
      const int f = model.FindNode(mount.at);
      B(0, dof(f, Dof::kLateralY)) -= 1.0;
      B(1, dof(f, Dof::kLateralZ)) -= 1.0;
      B(0, dof(f, Dof::kTorsion)) += mount.offset_yz_m.y();
      B(1, dof(f, Dof::kTorsion)) -= mount.offset_yz_m.x();
    }
    return B;
  };
  for (std::size_t i = 0; i < spec.bearings.size(); ++i) {
    const BearingSpec& b = spec.bearings[i];
    const int n = model.FindNode(b.at);
    const Eigen::MatrixXd B = relative_map(n, b.mount);
    K += B.transpose() * b.stiffness_N_m * B;
    C += B.transpose() * b.damping_N_s_m * B;
    const int f = b.mount.to_ground ? -1 : model.FindNode(b.mount.at);
    AddSpring(dof(n, Dof::kAxial), f < 0 ? -1 : dof(f, Dof::kAxial), b.axial_stiffness_N_m, &K);
    AddSpring(dof(n, Dof::kTorsion), f < 0 ? -1 : dof(f, Dof::kTorsion),
              b.torsional_stiffness_N_m_rad, &K);
  }
  for (std::size_t i = 0; i < spec.dampers.size(); ++i) {
    const DamperSpec& d = spec.dampers[i];
    DESIGN_THROW_UNLESS(d.damping_N_s_m >= 0, Where("dampers", i) + ".damping_N_s_m must be >= 0");
    const Eigen::MatrixXd B = relative_map(model.FindNode(d.at), d.mount);
    C += d.damping_N_s_m * B.transpose() * B;
  }

  // --- Couplings: ties for rigid / pinned, springs for flexible (Eq. 2.30-2.32). ---
  DofUnion ties(nfull);
  for (std::size_t i = 0; i < spec.couplings.size(); ++i) {
    const CouplingSpec& c = spec.couplings[i];
    const std::string w = Where("couplings", i);
    DESIGN_THROW_UNLESS(c.from_segment >= 0 && c.from_segment < num_segments && c.to_segment >= 0 &&
                            c.to_segment < num_segments && c.from_segment != c.to_segment,
                        w + ": from_segment / to_segment must name two different segments");
    DESIGN_THROW_UNLESS(c.transverse_stiffness_N_m >= 0 && c.axial_stiffness_N_m >= 0 &&
                            c.angular_stiffness_N_m_rad >= 0 &&
                            c.torsional_stiffness_N_m_rad >= 0 && c.loss_coefficient_s >= 0,
                        w + ": stiffnesses and loss_coefficient_s must be >= 0");
    const int a = last_node[c.from_segment], b = first_node[c.to_segment];
    model.couplings_.push_back({a, b, c.kind});
    Eigen::MatrixXd Kc = Eigen::MatrixXd::Zero(nfull, nfull);
    auto spring = [&](Dof d, double k) { AddSpring(dof(a, d), dof(b, d), k, &Kc); };
    switch (c.kind) {
      case CouplingKind::kRigid:
        for (Dof d : kAllDofs) ties.Unite(dof(a, d), dof(b, d));
        break;
      case CouplingKind::kPinned:
        for (Dof d : {Dof::kAxial, Dof::kLateralY, Dof::kLateralZ, Dof::kTorsion}) {
          ties.Unite(dof(a, d), dof(b, d));
        }
        spring(Dof::kRotationY, c.angular_stiffness_N_m_rad);
        spring(Dof::kRotationZ, c.angular_stiffness_N_m_rad);
        break;
      case CouplingKind::kFlexible:
        spring(Dof::kLateralY, c.transverse_stiffness_N_m);
        spring(Dof::kLateralZ, c.transverse_stiffness_N_m);
        spring(Dof::kAxial, c.axial_stiffness_N_m);
        spring(Dof::kRotationY, c.angular_stiffness_N_m_rad);
        spring(Dof::kRotationZ, c.angular_stiffness_N_m_rad);
        spring(Dof::kTorsion, c.torsional_stiffness_N_m_rad);
        break;
    }
    K += Kc;
    C += c.loss_coefficient_s * Kc;
  }

  // --- Constraints by elimination: q_full = T q_r. ---
  std::vector<bool> fixed(nfull, false);
  for (std::size_t i = 0; i < spec.constraints.size(); ++i) {
    const int n = model.FindNode(spec.constraints[i].at);
    for (Dof d : spec.constraints[i].dofs) fixed[dof(n, d)] = true;
  }
  std::vector<bool> root_fixed(nfull, false);
  for (int i = 0; i < nfull; ++i) {
    if (fixed[i]) root_fixed[ties.Find(i)] = true;
  }
  std::vector<int> column(nfull, -1);
  int nred = 0;
  for (int i = 0; i < nfull; ++i) {
    const int r = ties.Find(i);
    if (r == i && !root_fixed[r]) column[r] = nred++;
  }
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(nfull, nred);
  for (int i = 0; i < nfull; ++i) {
    const int c = column[ties.Find(i)];
    if (c >= 0) T(i, c) = 1.0;
  }
  DESIGN_THROW_UNLESS(nred > 0, "every DOF is constrained");

  auto reduce = [&](const Eigen::MatrixXd& full) -> Eigen::MatrixXd {
    return T.transpose() * full * T;
  };
  model.mass_ = reduce(M);
  model.gyroscopic_ = reduce(G);
  model.stiffness_ = reduce(K);
  model.damping_ = reduce(C);
  model.rotating_damping_ = reduce(Krd);
  model.load_stiffness_ = reduce(Kload);
  model.unit_torque_stiffness_ = reduce(Ktorque);
  // Gravity (Eq. 2.60): M_full times the rigid translations along x, y, z.
  Eigen::MatrixXd rigid = Eigen::MatrixXd::Zero(nfull, 3);
  for (std::size_t n = 0; n < model.nodes_.size(); ++n) {
    for (int k = 0; k < 3; ++k) rigid(kDofsPerNode * static_cast<int>(n) + k, k) = 1.0;
  }
  model.unit_gravity_loads_ = T.transpose() * (M * rigid);
  model.constraint_map_ = std::move(T);
  return model;
}

}  // namespace design::model
