// Assembly: meshing with stations, couplings, disks, bearings, constraints, input validation.

#include "design/model/rotor_model.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "design/analysis/modes.h"
#include "model/beam_fixtures.h"

namespace design::model {
namespace {

using testing::End;
using testing::SolidSteel;
using testing::UniformBeam;

TEST(RotorModel, StationsBecomeNodesAndAreFoundByPosition) {
  RotorSpec spec = UniformBeam(SolidSteel(0.05), 1.0, 4, End::kFree, End::kFree, false);
  spec.extra_stations.push_back({0, 0.33});
  const RotorModel m = BuildRotorModel(spec);
  // 4 uniform elements split at 0.33: [0, 0.33] gets 1 element, [0.33, 1] gets 3.
  ASSERT_EQ(m.nodes().size(), 5u);
  EXPECT_NEAR(m.nodes()[m.FindNode({0, 0.33})].x_m, 0.33, 1e-15);
  EXPECT_EQ(m.num_dofs(), 30);
  EXPECT_THROW(m.FindNode({0, 0.5}), InputError);
  // The DOF row of a free DOF is a unit row.
  EXPECT_EQ(m.DofRow({0, 0.33}, Dof::kLateralZ).sum(), 1.0);
}

TEST(RotorModel, RigidCouplingEqualsOneSegment) {
  const BeamSection s = SolidSteel(0.05);
  const RotorModel one = BuildRotorModel(UniformBeam(s, 1.0, 8, End::kPinned, End::kPinned, false));
  RotorSpec two;
  SegmentSpec a;
  a.length_m = 0.5;
  a.section = s;
  a.num_elements = 4;
  two.segments = {a, a};
  two.segments[1].start_m = 0.5;
  CouplingSpec c;
  c.from_segment = 0;
  c.to_segment = 1;
  c.kind = CouplingKind::kRigid;
  two.couplings.push_back(c);
  two.constraints.push_back({{0, 0.0}, {Dof::kLateralY, Dof::kLateralZ}});
  two.constraints.push_back({{1, 1.0}, {Dof::kLateralY, Dof::kLateralZ}});
  const RotorModel m2 = BuildRotorModel(two);
  EXPECT_EQ(m2.num_dofs(), one.num_dofs());
  const auto f1 = analysis::UndampedModes(one).frequencies_rad_s;
  const auto f2 = analysis::UndampedModes(m2).frequencies_rad_s;
  ASSERT_EQ(f1.size(), f2.size());
  EXPECT_LT((f1 - f2).cwiseAbs().maxCoeff(), 1e-9 * f1.maxCoeff());
}

TEST(RotorModel, PinnedCouplingIsAHingeAndStiffSpringsApproachRigid) {
  // A clamped-clamped shaft with a hinge at midspan (Euler-Bernoulli elements).
  const BeamSection s = SolidSteel(0.05);
  auto hinged = [&](CouplingKind kind, double k_ang) {
    RotorSpec spec;
    SegmentSpec a;
    a.length_m = 0.5;
    a.section = s;
    a.num_elements = 20;
    spec.segments = {a, a};
    spec.segments[1].start_m = 0.5;
    CouplingSpec c;
    c.from_segment = 0;
    c.to_segment = 1;
    c.kind = kind;
    c.transverse_stiffness_N_m = 1e14;
    c.axial_stiffness_N_m = 1e14;
    c.torsional_stiffness_N_m_rad = 1e12;
    c.angular_stiffness_N_m_rad = k_ang;
    spec.couplings.push_back(c);
    std::vector<Dof> all(kAllDofs.begin(), kAllDofs.end());
    spec.constraints.push_back({{0, 0.0}, all});
    spec.constraints.push_back({{1, 1.0}, all});
    BuildOptions o;
    o.element.theory = BeamTheory::kEulerBernoulli;
    return BuildRotorModel(spec, o);
  };
  const double EI = s.youngs_modulus_Pa * s.area_moment_m4, mu = s.density_kg_m3 * s.area_m2;
  // Symmetric mode about the hinge: zero moment (hinge) and, by symmetry, zero shear at the
  // hinge, so each half is a clamped-free beam (beta L = 1.87510407).
  const double Lh = 0.5;
  const double w_cf = std::pow(1.87510407 / Lh, 2) * std::sqrt(EI / mu);
  const auto f = analysis::UndampedModes(hinged(CouplingKind::kPinned, 0.0)).frequencies_rad_s;
  constexpr double kMeshTol = 1e-5;  // 20 Hermite elements per half
  EXPECT_NEAR(f(0) / w_cf, 1.0, kMeshTol);
  EXPECT_NEAR(f(1) / w_cf, 1.0, kMeshTol);  // the same mode in the other plane
  // A flexible coupling with stiff springs approaches the rigid joint: clamped-clamped beam.
  const auto g = analysis::UndampedModes(hinged(CouplingKind::kFlexible, 1e12)).frequencies_rad_s;
  const double w_cc = std::pow(4.73004074, 2) * std::sqrt(EI / mu);  // L = 1
  EXPECT_NEAR(g(0) / w_cc, 1.0, kMeshTol);
}

TEST(RotorModel, BadInputNamesTheEntry) {
  RotorSpec spec = UniformBeam(SolidSteel(0.05), 1.0, 4, End::kFree, End::kFree, false);
  BearingSpec b;
  b.at = {0, 1.5};
  spec.bearings.push_back(b);
  try {
    BuildRotorModel(spec);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bearings[0].at"), std::string::npos) << e.what();
  }
  spec.bearings.clear();
  spec.segments[0].num_elements = 0;
  EXPECT_THROW(BuildRotorModel(spec), InputError);
}

TEST(RotorModel, DiskGyroscopicsAndBearingCrossTerms) {
  RotorSpec spec = UniformBeam(SolidSteel(0.05), 1.0, 2, End::kFree, End::kFree, false);
  DiskSpec d;
  d.at = {0, 0.5};
  d.mass_kg = 10;
  d.polar_inertia_kg_m2 = 0.2;
  d.transverse_inertia_kg_m2 = 0.1;
  spec.disks.push_back(d);
  BearingSpec b;
  b.at = {0, 0.0};
  b.stiffness_N_m << 1e6, 2e5, -3e5, 2e6;
  spec.bearings.push_back(b);
  const RotorModel m = BuildRotorModel(spec);
  const int n = m.FindNode({0, 0.5});
  const int thy = m.FullDofIndex(n, Dof::kRotationY), thz = m.FullDofIndex(n, Dof::kRotationZ);
  // No constraints: reduced = full.
  const RotorModel bare =
      BuildRotorModel(UniformBeam(SolidSteel(0.05), 1.0, 2, End::kFree, End::kFree, false));
  EXPECT_NEAR(m.gyroscopic()(thy, thz) - bare.gyroscopic()(thy, thz), 0.2, 1e-12);
  EXPECT_NEAR(m.gyroscopic()(thz, thy) - bare.gyroscopic()(thz, thy), -0.2, 1e-12);
  const int v0 = m.FullDofIndex(0, Dof::kLateralY), w0 = m.FullDofIndex(0, Dof::kLateralZ);
  EXPECT_NEAR(m.stiffness()(v0, w0) - bare.stiffness()(v0, w0), 2e5, 1e-6);
  EXPECT_NEAR(m.stiffness()(w0, v0) - bare.stiffness()(w0, v0), -3e5, 1e-6);
}

TEST(RotorModel, FoundationMountWithOffsetCouplesTorsion) {
  // Shaft on a bearing whose mount sits at an offset h above a foundation beam axis: the
  // relative displacement includes h * phi_foundation (Eq. 2.29).
  RotorSpec spec;
  SegmentSpec shaft;
  shaft.length_m = 1.0;
  shaft.section = SolidSteel(0.05);
  shaft.num_elements = 2;
  SegmentSpec boom = shaft;
  boom.rotating = false;
  spec.segments = {shaft, boom};
  BearingSpec b;
  b.at = {0, 0.5};
  b.stiffness_N_m = 1e6 * Eigen::Matrix2d::Identity();
  b.mount.to_ground = false;
  b.mount.at = {1, 0.5};
  b.mount.offset_yz_m = Eigen::Vector2d(0.0, 0.1);  // h along +z
  spec.bearings.push_back(b);
  LumpedMassSpec tail;
  tail.at = {1, 1.0};
  tail.mass_kg = 5;
  tail.offset_m = Eigen::Vector3d(0.2, 0, 0);
  spec.lumped_masses.push_back(tail);
  const RotorModel with = BuildRotorModel(spec);
  spec.bearings.clear();
  spec.lumped_masses.clear();
  const RotorModel without = BuildRotorModel(spec);
  const Eigen::MatrixXd dk = with.stiffness() - without.stiffness();
  const int vs = with.FullDofIndex(with.FindNode({0, 0.5}), Dof::kLateralY);
  const int ff = with.FullDofIndex(with.FindNode({1, 0.5}), Dof::kTorsion);
  // d_v = v_s - (v_f - phi_f r_z): K[v_s, phi_f] = k * r_z.
  EXPECT_NEAR(dk(vs, ff), 1e6 * 0.1, 1e-6);
  EXPECT_NEAR(dk(ff, ff), 1e6 * 0.01, 1e-6);
  // Tail mass offset along x: rotation th_z moves the CoM along +y by 0.2 th_z.
  const Eigen::MatrixXd dm = with.mass() - without.mass();
  const int nt = with.FindNode({1, 1.0});
  const int vt = with.FullDofIndex(nt, Dof::kLateralY), tz = with.FullDofIndex(nt, Dof::kRotationZ);
  EXPECT_NEAR(dm(vt, tz), 5 * 0.2, 1e-12);
  EXPECT_NEAR(dm(tz, tz), 5 * 0.04, 1e-12);
  // No gyroscopic terms on the non-rotating foundation.
  EXPECT_EQ(with.gyroscopic().block(12 + 6 * 0, 18, 18, 18).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace design::model
