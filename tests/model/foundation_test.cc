// Flexible foundation with different second moments about y and z (thesis Eq. A.8, A.10): the
// element's planes against the closed-form Hermite matrices, the torsion constant, and a shaft
// on anisotropic bearings carried by an asymmetric cantilever foundation against an
// independent hand assembly of the two planar models.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "design/analysis/modes.h"
#include "design/model/rotor_model.h"
#include "model/beam_fixtures.h"

namespace design::model {
namespace {

using testing::SolidSteel;

Eigen::Matrix4d HermiteStiffness(double EI, double L) {
  Eigen::Matrix4d k;
  k << 12, 6 * L, -12, 6 * L, 6 * L, 4 * L * L, -6 * L, 2 * L * L, -12, -6 * L, 12, -6 * L, 6 * L,
      2 * L * L, -6 * L, 4 * L * L;
  return EI / (L * L * L) * k;
}

Eigen::Matrix4d HermiteMass(double mu, double L) {
  Eigen::Matrix4d m;
  m << 156, 22 * L, 54, -13 * L, 22 * L, 4 * L * L, 13 * L, -3 * L * L, 54, 13 * L, 156, -22 * L,
      -13 * L, -3 * L * L, -22 * L, 4 * L * L;
  return mu * L / 420 * m;
}

BeamSection Boom() {
  BeamSection s = SolidSteel(0.2);
  s.area_moment_y_m4 = 3.0 * s.area_moment_m4;
  s.torsion_constant_m4 = 0.25 * s.polar_moment_m4;
  return s;
}

TEST(Foundation, AsymmetricElementPlanesAndTorsionConstant) {
  const BeamSection s = Boom();
  const double L = 0.7;
  ShaftElementOptions o;
  o.theory = BeamTheory::kEulerBernoulli;
  const ShaftElementMatrices e = ComputeShaftElementMatrices<double>(s, L, o);
  const int v[4] = {1, 5, 7, 11}, w[4] = {2, 4, 8, 10};
  const double ws[4] = {1, -1, 1, -1};
  const Eigen::Matrix4d kz = HermiteStiffness(s.youngs_modulus_Pa * s.area_moment_m4, L);
  const Eigen::Matrix4d ky = HermiteStiffness(s.youngs_modulus_Pa * s.area_moment_y_m4, L);
  const Eigen::Matrix4d mt = HermiteMass(s.density_kg_m3 * s.area_m2, L);
  double worst = 0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      worst = std::max(worst, std::abs(e.stiffness(v[i], v[j]) - kz(i, j)) / kz.norm());
      worst =
          std::max(worst, std::abs(e.stiffness(w[i], w[j]) - ws[i] * ws[j] * ky(i, j)) / ky.norm());
      worst = std::max(worst, std::abs(e.mass(w[i], w[j]) - ws[i] * ws[j] * mt(i, j)) / mt.norm());
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(e.stiffness(3, 3), s.shear_modulus_Pa * s.torsion_constant_m4 / L, 1e-6);
  EXPECT_NEAR(e.mass(3, 3), s.density_kg_m3 * s.polar_moment_m4 * L / 3, 1e-15);
  // A spinning asymmetric section is refused (it would be time-periodic in the fixed frame).
  RotorSpec spec;
  spec.segments.push_back({"shaft", 0.0, 1.0, s, 2, true, 0, 0});
  EXPECT_THROW(BuildRotorModel(spec), InputError);
}

// Hand assembly of one bending plane: foundation cantilever (nodes 1..nf, node 0 clamped) with
// a tip mass, a free-free shaft (nodes 0..ns) on two bearings to foundation nodes.
struct Plane {
  Eigen::MatrixXd K, M;
};

Plane HandPlane(double EIf, double muf, double Lf, int nf, double EIs, double mus, double Ls,
                int ns, double m_tip, double J_tip, double kb, int shaft_b1, int shaft_b2,
                int found_b1, int found_b2) {
  const int nfd = 2 * nf, n = nfd + 2 * (ns + 1);
  Plane p{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n)};
  const double hf = Lf / nf, hs = Ls / ns;
  // Foundation: element e joins nodes e and e+1; node 0 is clamped (dropped).
  for (int e = 0; e < nf; ++e) {
    const Eigen::Matrix4d k = HermiteStiffness(EIf, hf), m = HermiteMass(muf, hf);
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        const int ga = 2 * (e + a / 2) + a % 2 - 2, gb = 2 * (e + b / 2) + b % 2 - 2;
        if (ga < 0 || gb < 0) continue;
        p.K(ga, gb) += k(a, b);
        p.M(ga, gb) += m(a, b);
      }
    }
  }
  p.M(nfd - 2, nfd - 2) += m_tip;
  p.M(nfd - 1, nfd - 1) += J_tip;
  for (int e = 0; e < ns; ++e) {
    const Eigen::Matrix4d k = HermiteStiffness(EIs, hs), m = HermiteMass(mus, hs);
    const int o = nfd + 2 * e;
    p.K.block<4, 4>(o, o) += k;
    p.M.block<4, 4>(o, o) += m;
  }
  auto spring = [&](int shaft_node, int found_node) {
    const int a = nfd + 2 * shaft_node, b = 2 * found_node - 2;
    p.K(a, a) += kb;
    p.K(b, b) += kb;
    p.K(a, b) -= kb;
    p.K(b, a) -= kb;
  };
  spring(shaft_b1, found_b1);
  spring(shaft_b2, found_b2);
  return p;
}

TEST(Foundation, ShaftOnAsymmetricFoundationMatchesHandAssembly) {
  const BeamSection boom = Boom();
  const BeamSection shaft = SolidSteel(0.05);
  const double Lf = 2.0, Ls = 2.0, m_tip = 30.0, J_tip = 0.8, kyy = 1e6, kzz = 2.5e6;
  const int nf = 4, ns = 4;
  RotorSpec spec;
  spec.segments.push_back({"boom", 0.0, Lf, boom, nf, false, 0, 0});
  spec.segments.push_back({"shaft", 0.0, Ls, shaft, ns, true, 0, 0});
  spec.constraints.push_back({{0, 0.0}, std::vector<Dof>(kAllDofs.begin(), kAllDofs.end())});
  for (int k = 0; k <= nf; ++k) {
    spec.constraints.push_back({{0, Lf * k / nf}, {Dof::kAxial, Dof::kTorsion}});
    spec.constraints.push_back({{1, Ls * k / ns}, {Dof::kAxial, Dof::kTorsion}});
  }
  LumpedMassSpec tip;
  tip.at = {0, Lf};
  tip.mass_kg = m_tip;
  tip.inertia_kg_m2 = {0.1, J_tip, J_tip};
  spec.lumped_masses.push_back(tip);
  for (double x : {0.5, 1.5}) {
    BearingSpec b;
    b.at = {1, x};
    b.stiffness_N_m << kyy, 0, 0, kzz;
    b.mount.to_ground = false;
    b.mount.at = {0, x};
    spec.bearings.push_back(b);
  }
  BuildOptions o;
  o.element.theory = BeamTheory::kEulerBernoulli;
  const RotorModel m = BuildRotorModel(spec, o);
  const auto fe = analysis::UndampedModes(m);
  ASSERT_EQ(fe.status, analysis::Status::kSuccess) << fe.message;

  const double E = boom.youngs_modulus_Pa, muf = boom.density_kg_m3 * boom.area_m2;
  const double EIs = shaft.youngs_modulus_Pa * shaft.area_moment_m4;
  const double mus = shaft.density_kg_m3 * shaft.area_m2;
  const Plane pv = HandPlane(E * boom.area_moment_m4, muf, Lf, nf, EIs, mus, Ls, ns, m_tip, J_tip,
                             kyy, 1, 3, 1, 3);
  const Plane pw = HandPlane(E * boom.area_moment_y_m4, muf, Lf, nf, EIs, mus, Ls, ns, m_tip, J_tip,
                             kzz, 1, 3, 1, 3);
  std::vector<double> hand;
  for (const Plane* p : {&pv, &pw}) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(p->K, p->M);
    for (int k = 0; k < es.eigenvalues().size(); ++k)
      hand.push_back(std::sqrt(es.eigenvalues()(k)));
  }
  std::sort(hand.begin(), hand.end());
  ASSERT_EQ(static_cast<int>(hand.size()), fe.frequencies_rad_s.size());
  double worst = 0;
  for (std::size_t k = 0; k < hand.size(); ++k) {
    worst =
        std::max(worst, std::abs(fe.frequencies_rad_s(static_cast<int>(k)) - hand[k]) / hand[k]);
  }
  EXPECT_LT(worst, 1e-9);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", worst);
  RecordProperty("worst_rel_error", buf);
  std::printf("[ achieved ] foundation_hand_assembly_worst_rel_error = %s (%zu frequencies)\n", buf,
              hand.size());
}

}  // namespace
}  // namespace design::model
