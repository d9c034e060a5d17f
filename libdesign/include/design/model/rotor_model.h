#pragma once
// The assembled structural model of a driveline: shaft segments meshed into shaft elements
// (design/model/shaft_element.h), joined by couplings, carrying rigid disks and lumped masses,
// supported by linear bearings and viscous dampers on ground or on a flexible foundation beam,
// with DOF constraints applied by elimination (thesis Ch. 2.5-2.7).
//
// Usage:
//   RotorSpec spec;
//   SegmentSpec& shaft = spec.segments.emplace_back();
//   shaft.length_m = 1.2;  shaft.section = section;  shaft.num_elements = 12;
//   BearingSpec& b = spec.bearings.emplace_back();
//   b.at = {0, 0.0};  b.stiffness_N_m = 1e7 * Eigen::Matrix2d::Identity();
//   const RotorModel model = BuildRotorModel(spec);     // throws InputError on bad input
//   const SystemMatrices m = model.MatricesAt(/*speed_rad_s=*/300.0);
//
// The model is an immutable value: everything that depends on the operating point (spin speed)
// is kept per unit of it and combined by RotorModel::MatricesAt.
//
// Dense matrices: the drivelines here have at most a few hundred DOFs. A model with thousands
// of DOFs (a solid FE foundation, say) would need the sparse path (SuiteSparse) for assembly,
// static solves and shift-invert eigen-solves; the API keeps that open (matrices are returned
// by const reference, analyses take the model).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "design/core/error.h"
#include "design/model/dof.h"
#include "design/model/shaft_element.h"

namespace design::model {

/// A station: an axial position on a segment. Nodes are addressed this way so that bearings,
/// AMBs and sensors can be placed by position; the mesh always puts a node at every station
/// that an attachment names.
struct Station {
  int segment{0};   ///< index into RotorSpec::segments
  double x_m{0.0};  ///< absolute axial position [m]; must lie on the segment
};

/// A uniform beam segment meshed into elements. Rotating segments (shafts) carry gyroscopic and
/// rotating-frame damping terms; non-rotating ones model the foundation beam (tail boom).
struct SegmentSpec {
  std::string name;           ///< for messages and reports
  double start_m{0.0};        ///< absolute axial position of the first end [m]
  double length_m{0.0};       ///< [m], > 0
  BeamSection section;        ///< material and section (uniform over the segment)
  int num_elements{4};        ///< elements over the segment (>= 1); stations add nodes
  bool rotating{true};        ///< true for a shaft spinning at the model speed
  double axial_force_N{0.0};  ///< static axial force, tension positive [N] (Eq. A.6)
  double torque_N_m{0.0};     ///< static transmitted torque about +x [N m] (Eq. A.7)
};

/// Rigid disk (or any rigid rotor part: AMB rotor, gear) at a station.
struct DiskSpec {
  Station at;                            ///< where
  double mass_kg{0.0};                   ///< [kg]
  double polar_inertia_kg_m2{0.0};       ///< about the spin axis x [kg m^2]
  double transverse_inertia_kg_m2{0.0};  ///< about a diameter, y and z [kg m^2]
};

/// Lumped rigid mass on a non-rotating structure (e.g. the tail mass on the tail boom,
/// Eq. 2.21), with its centre of mass offset from the node.
struct LumpedMassSpec {
  Station at;                              ///< where (the reference node)
  double mass_kg{0.0};                     ///< [kg]
  Eigen::Vector3d inertia_kg_m2{0, 0, 0};  ///< principal moments about x, y, z at the CoM
  Eigen::Vector3d offset_m{0, 0, 0};       ///< CoM position relative to the node [m]
};

/// Where the outer side of a bearing or damper attaches: ground, or a point of a non-rotating
/// segment offset from its neutral axis (shaft-foundation offset h_s, Eq. 2.29).
struct Mount {
  bool to_ground{true};               ///< true: fixed to ground, the rest is ignored
  Station at;                         ///< foundation station (a non-rotating segment)
  Eigen::Vector2d offset_yz_m{0, 0};  ///< mounting point relative to the foundation axis [m]
};

/// Linear bearing: lateral force f = -K d - C d_dot on the relative displacement d = (v, w)
/// of the shaft minus the mount point; anisotropic with cross terms (full 2x2 matrices).
struct BearingSpec {
  Station at;                                              ///< shaft station
  Eigen::Matrix2d stiffness_N_m{Eigen::Matrix2d::Zero()};  ///< [[kyy, kyz], [kzy, kzz]] [N/m]
  Eigen::Matrix2d damping_N_s_m{Eigen::Matrix2d::Zero()};  ///< [[cyy, cyz], [czy, czz]] [N s/m]
  double axial_stiffness_N_m{0.0};                         ///< thrust stiffness along x [N/m]
  double torsional_stiffness_N_m_rad{0.0};                 ///< [N m/rad], 0 for a free spin axis
  Mount mount;                                             ///< ground or foundation
};

/// Lateral isotropic viscous damper (squeeze film, dashpot) at a station.
struct DamperSpec {
  Station at;                 ///< shaft station
  double damping_N_s_m{0.0};  ///< in y and in z [N s/m]
  Mount mount;                ///< ground or foundation
};

/// Kinds of joint between the end of one segment and the start of the next (Eq. 2.30-2.32).
enum class CouplingKind {
  kRigid,     ///< all six DOFs tied (one physical node)
  kPinned,    ///< translations and torsion tied, lateral rotations free (a hinge / U-joint)
  kFlexible,  ///< two nodes joined by the springs and dashpots of CouplingSpec
};

/// A coupling between the last node of `from_segment` and the first node of `to_segment`.
struct CouplingSpec {
  int from_segment{0};                      ///< segment whose end is coupled
  int to_segment{1};                        ///< segment whose start is coupled
  CouplingKind kind{CouplingKind::kRigid};  ///< see CouplingKind
  double transverse_stiffness_N_m{0.0};     ///< kFlexible: lateral, y and z [N/m] (k_ct)
  double axial_stiffness_N_m{0.0};          ///< kFlexible: along x [N/m] (k_ca)
  double angular_stiffness_N_m_rad{0.0};    ///< kFlexible (and kPinned): bending [N m/rad]
  double torsional_stiffness_N_m_rad{0.0};  ///< kFlexible: about x [N m/rad]
  double loss_coefficient_s{0.0};           ///< C = xi K of the springs, Eq. 2.31 [s]
};

/// Boundary condition: the listed DOFs of the node at a station are fixed (eliminated).
struct ConstraintSpec {
  Station at;             ///< where
  std::vector<Dof> dofs;  ///< which DOFs are zero
};

/// The full description of a structural model.
struct RotorSpec {
  std::vector<SegmentSpec> segments;          ///< shafts and foundation beams
  std::vector<CouplingSpec> couplings;        ///< joints between segments
  std::vector<DiskSpec> disks;                ///< rigid disks on rotating segments
  std::vector<LumpedMassSpec> lumped_masses;  ///< rigid masses on non-rotating segments
  std::vector<BearingSpec> bearings;          ///< shaft supports
  std::vector<DamperSpec> dampers;            ///< lateral dampers
  std::vector<ConstraintSpec> constraints;    ///< boundary conditions
  std::vector<Station> extra_stations;        ///< more nodes wanted (AMB, sensor planes)
};

/// Options of the builder.
struct BuildOptions {
  ShaftElementOptions element;  ///< beam theory of every element
  /// Two stations closer than this (relative to the segment length) are the same node [-].
  double station_tolerance{1e-9};
  /// Checks the options; names the bad field.
  bool IsValid(std::string* error) const;
};

/// One structural node of the full (unconstrained) model.
struct Node {
  int segment{0};       ///< segment it belongs to
  double x_m{0.0};      ///< absolute axial position [m]
  bool rotating{true};  ///< copied from its segment
};

/// One two-node element of the mesh (a shaft or foundation element).
struct ElementInfo {
  int segment{0};        ///< segment it belongs to
  int node_a{0};         ///< first node (smaller x)
  int node_b{0};         ///< second node
  double length_m{0.0};  ///< [m]
};

/// The end nodes of a coupling in the full model (both nodes exist even for a rigid or pinned
/// coupling, whose tied DOFs share a reduced coordinate).
struct CouplingNodes {
  int from_node{0};                         ///< last node of CouplingSpec::from_segment
  int to_node{0};                           ///< first node of CouplingSpec::to_segment
  CouplingKind kind{CouplingKind::kRigid};  ///< copied from the spec
};

/// The matrices of the equations of motion at one spin speed, in reduced (constrained) DOFs:
///   mass q'' + damping q' + stiffness q = f.
struct SystemMatrices {
  Eigen::MatrixXd mass;       ///< M
  Eigen::MatrixXd damping;    ///< C + xi K + Omega G
  Eigen::MatrixXd stiffness;  ///< K + K_load + Omega K_rd
};

/// The assembled model (immutable). Matrices are in the reduced coordinates q_r of the DOFs
/// left after the constraints; the full nodal DOF vector is q = constraint_map() q_r.
class RotorModel {
 public:
  /// Number of reduced DOFs.
  int num_dofs() const { return static_cast<int>(mass_.rows()); }
  /// Number of full (unconstrained) DOFs: 6 per node.
  int num_full_dofs() const { return static_cast<int>(constraint_map_.rows()); }
  /// The nodes of the full model, segment by segment, in increasing x within a segment.
  const std::vector<Node>& nodes() const { return nodes_; }

  /// Node at a station; throws InputError if no node lies there.
  int FindNode(const Station& station) const;
  /// Index of a DOF in the full DOF vector.
  int FullDofIndex(int node, Dof dof) const { return kDofsPerNode * node + DofOffset(dof); }
  /// Row of constraint_map() for that DOF: the DOF's value as a function of q_r (the
  /// observation / input vector of that DOF; zero for a fixed DOF).
  Eigen::RowVectorXd DofRow(int node, Dof dof) const;
  /// DofRow for the node at a station.
  Eigen::RowVectorXd DofRow(const Station& station, Dof dof) const {
    return DofRow(FindNode(station), dof);
  }

  /// Mass matrix M (Eq. A.1, disks, lumped masses).
  const Eigen::MatrixXd& mass() const { return mass_; }
  /// Gyroscopic matrix per unit spin speed, skew (Eq. A.2 and disk polar inertia) [kg m^2].
  const Eigen::MatrixXd& gyroscopic() const { return gyroscopic_; }
  /// Elastic stiffness: elements (A.4), bearings, couplings.
  const Eigen::MatrixXd& stiffness() const { return stiffness_; }
  /// Speed-independent damping: structural xi K (A.3), bearings, dampers, couplings.
  const Eigen::MatrixXd& damping() const { return damping_; }
  /// Rotating-frame damping stiffness per unit spin speed, skew (A.5) [N s/m].
  const Eigen::MatrixXd& rotating_damping() const { return rotating_damping_; }
  /// Stiffness of the static segment loads: sum of P K_P + T K_T (A.6, A.7).
  const Eigen::MatrixXd& load_stiffness() const { return load_stiffness_; }
  /// Axial-torque stiffness per N m applied uniformly to every rotating segment (A.7), for
  /// operating points that vary the load torque [1/m].
  const Eigen::MatrixXd& unit_torque_stiffness() const { return unit_torque_stiffness_; }
  /// Map from reduced to full DOFs (num_full_dofs x num_dofs, entries 0/1).
  const Eigen::MatrixXd& constraint_map() const { return constraint_map_; }

  /// The segments as specified (sections, lengths, static loads).
  const std::vector<SegmentSpec>& segments() const { return segments_; }
  /// The mesh: elements in segment order, increasing x within a segment.
  const std::vector<ElementInfo>& elements() const { return elements_; }
  /// The couplings, in RotorSpec::couplings order.
  const std::vector<CouplingNodes>& couplings() const { return couplings_; }
  /// The element options the model was built with.
  const ShaftElementOptions& element_options() const { return element_options_; }
  /// First node of a segment (at its start).
  int FirstNode(int segment) const;
  /// Last node of a segment (at its end).
  int LastNode(int segment) const;
  /// The matrices of element `element` (recomputed from its segment's section; cheap).
  ShaftElementMatrices ElementMatrices(int element) const;
  /// Consistent gravity loads per unit acceleration along x, y and z (num_dofs x 3, [kg]):
  /// column k is T^T M_full r_k with r_k the rigid translation along axis k (Eq. 2.60). It
  /// includes the element masses (consistent: a rigid translation is in the span of the shape
  /// functions), disks, and lumped masses with their CoM offset (force m g and moment r x m g).
  const Eigen::MatrixXd& unit_gravity_loads() const { return unit_gravity_loads_; }
  /// Generalised force in reduced DOFs of a force vector over the full DOFs: T^T f_full
  /// (a force on a fixed DOF goes into the reaction and is dropped).
  Eigen::VectorXd ReduceLoad(const Eigen::VectorXd& full_load) const;

  /// M, C(Omega), K(Omega) at a spin speed [rad/s]:
  /// C = damping + Omega G, K = stiffness + load_stiffness + Omega K_rd.
  SystemMatrices MatricesAt(double speed_rad_s) const;

 private:
  friend RotorModel BuildRotorModel(const RotorSpec& spec, const BuildOptions& options);
  std::vector<Node> nodes_;
  std::vector<double> segment_lengths_;
  std::vector<SegmentSpec> segments_;
  std::vector<ElementInfo> elements_;
  std::vector<CouplingNodes> couplings_;
  std::vector<int> first_node_, last_node_;
  ShaftElementOptions element_options_;
  double station_tolerance_{1e-9};
  Eigen::MatrixXd mass_, gyroscopic_, stiffness_, damping_, rotating_damping_, load_stiffness_,
      unit_torque_stiffness_, constraint_map_, unit_gravity_loads_;
};

/// Meshes and assembles a model (thesis Ch. 2.7). Throws design::InputError naming the bad
/// entry of `spec` (e.g. "bearings[2].at: x_m = 1.3 is outside segment 0 [0, 1.2]").
RotorModel BuildRotorModel(const RotorSpec& spec, const BuildOptions& options = {});

}  // namespace design::model
