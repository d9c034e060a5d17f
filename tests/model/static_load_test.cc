// Static load vectors: the consistent uniform load of one element against the closed form
// [qL/2, qL^2/12, qL/2, -qL^2/12] (both planes, with the th_y sign), and the resultant force
// and moment of gravity (elements, disk, offset lumped mass) and of a partial ramp line load
// against hand-integrated values.

#include "design/model/static_load.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "model/beam_fixtures.h"

namespace design::model {
namespace {

using testing::SolidSteel;

// Resultant force and moment about the origin of a full-DOF load on a free model.
void Resultant(const RotorModel& m, const Eigen::VectorXd& f, Eigen::Vector3d* force,
               Eigen::Vector3d* moment) {
  force->setZero();
  moment->setZero();
  for (std::size_t n = 0; n < m.nodes().size(); ++n) {
    const Eigen::Vector3d F = f.segment<3>(kDofsPerNode * n);
    const Eigen::Vector3d M = f.segment<3>(kDofsPerNode * n + 3);
    *force += F;
    *moment += M + Eigen::Vector3d(m.nodes()[n].x_m, 0, 0).cross(F);
  }
}

TEST(StaticLoad, UniformLoadOnOneElementIsTheClosedForm) {
  for (BeamTheory theory : {BeamTheory::kEulerBernoulli, BeamTheory::kTimoshenko}) {
    RotorSpec spec;
    spec.segments.push_back({"e", 0.0, 0.8, SolidSteel(0.05), 1, true, 0, 0});
    BuildOptions o;
    o.element.theory = theory;
    const RotorModel m = BuildRotorModel(spec, o);
    StaticLoadCase c;
    const double qy = 300.0, qz = -120.0, L = 0.8;
    c.line_loads.push_back({0, 0.0, L, {0, qy, qz}, {0, qy, qz}});
    const Eigen::VectorXd f = StaticLoadVector(m, c);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(12);
    expected << 0, qy * L / 2, qz * L / 2, 0, -qz * L * L / 12, qy * L * L / 12,  //
        0, qy * L / 2, qz * L / 2, 0, qz * L * L / 12, -qy * L * L / 12;
    EXPECT_LT((f - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  }
}

TEST(StaticLoad, GravityAndRampLoadResultants) {
  const BeamSection s = SolidSteel(0.05);
  RotorSpec spec;
  spec.segments.push_back({"shaft", 0.0, 1.0, s, 5, true, 0, 0});
  spec.segments.push_back({"boom", 0.0, 1.2, s, 3, false, 0, 0});
  DiskSpec d;
  d.at = {0, 0.3};
  d.mass_kg = 4;
  spec.disks.push_back(d);
  LumpedMassSpec lm;
  lm.at = {1, 1.2};
  lm.mass_kg = 7;
  lm.offset_m = {0.2, 0.05, -0.1};
  spec.lumped_masses.push_back(lm);
  const RotorModel m = BuildRotorModel(spec);  // unconstrained: reduced = full DOFs
  ASSERT_EQ(m.num_dofs(), m.num_full_dofs());

  StaticLoadCase g;
  g.gravity_direction = {0.3, -1.0, 0.5};
  g.gravity_m_s2 = 9.81;
  const Eigen::Vector3d a = 9.81 * g.gravity_direction.normalized();
  Eigen::Vector3d F, M;
  Resultant(m, StaticLoadVector(m, g), &F, &M);
  const double mu = s.density_kg_m3 * s.area_m2;
  // Shaft mass mu * 1.0 with CoM at 0.5, boom mu * 1.2 at 0.6, disk at 0.3, lumped mass CoM at
  // (1.4, 0.05, -0.1).
  const double total = mu * 1.0 + mu * 1.2 + 4 + 7;
  Eigen::Vector3d first_moment = Eigen::Vector3d(mu * 0.5 + mu * 1.2 * 0.6 + 4 * 0.3, 0, 0) +
                                 7 * Eigen::Vector3d(1.4, 0.05, -0.1);
  EXPECT_LT((F - total * a).norm(), 1e-12 * total * 9.81);
  EXPECT_LT((M - first_moment.cross(a)).norm(), 1e-12 * total * 9.81);

  // Ramp from 100 N/m at x = 0.15 to 400 N/m at x = 0.85 along z on the shaft (partial
  // elements): resultant 175 N at the ramp's centroid.
  StaticLoadCase r;
  r.line_loads.push_back({0, 0.15, 0.85, {0, 0, 100}, {0, 0, 400}});
  Resultant(m, StaticLoadVector(m, r), &F, &M);
  const double len = 0.7, resultant = 0.5 * (100 + 400) * len;
  const double centroid = 0.15 + len * (100 + 2 * 400) / (3 * (100 + 400));
  EXPECT_NEAR(F.z(), resultant, 1e-10);
  EXPECT_NEAR(F.head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(M.y(), -centroid * resultant, 1e-10);  // x e_x cross F_z e_z = -x F_z e_y
  // Bad entries throw and name themselves.
  r.line_loads[0].end_m = 1.5;
  EXPECT_THROW(StaticLoadVector(m, r), InputError);
}

}  // namespace
}  // namespace design::model
