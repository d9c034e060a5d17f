// Frequency response functions: a two-mass system against its hand-inverted closed form
// (receptance, mobility, accelerance), a rotor at rest against the modal superposition of its
// undamped modes with stiffness-proportional damping, reciprocity, and a spinning rotor's
// gyroscopic cross FRF against the first-order (state-space) resolvent.

#include "design/analysis/frequency_response.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "design/analysis/modes.h"
#include "model/beam_fixtures.h"

namespace design::analysis {
namespace {

using cd = std::complex<double>;
using model::BeamTheory;
using model::Dof;
using testing::End;
using testing::SolidSteel;

void Report(const char* what, double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", value);
  ::testing::Test::RecordProperty(what, buf);
  std::printf("[ achieved ] %s = %s\n", what, buf);
}

TEST(FrequencyResponse, TwoMassSystemMatchesClosedForm) {
  // m1 -k1- ground, m1 -k2,c2- m2; force on m2, displacement of m1 and m2.
  const double m1 = 2.0, m2 = 0.5, k1 = 4e4, k2 = 1e4, c1 = 3.0, c2 = 8.0;
  Eigen::Matrix2d M, C, K;
  M << m1, 0, 0, m2;
  C << c1 + c2, -c2, -c2, c2;
  K << k1 + k2, -k2, -k2, k2;
  const Eigen::MatrixXd B = Eigen::Vector2d(0, 1);
  const Eigen::MatrixXd Out = Eigen::Matrix2d::Identity();
  std::vector<double> w;
  for (int k = 0; k <= 400; ++k) w.push_back(1.0 * k);
  const cd i(0, 1);
  for (ResponseQuantity q : {ResponseQuantity::kDisplacement, ResponseQuantity::kVelocity,
                             ResponseQuantity::kAcceleration}) {
    FrequencyResponseOptions o;
    o.quantity = q;
    const FrequencyResponse r = SecondOrderFrequencyResponse(M, C, K, B, Out, w, o);
    ASSERT_EQ(r.status, Status::kSuccess) << r.message;
    const int p = q == ResponseQuantity::kDisplacement ? 0
                  : q == ResponseQuantity::kVelocity   ? 1
                                                       : 2;
    double worst = 0;
    for (std::size_t k = 0; k < w.size(); ++k) {
      // Z = [[a, -b], [-b, d]], Z^-1 e2 = [b, a] / (a d - b^2).
      const cd a = k1 + k2 - m1 * w[k] * w[k] + i * w[k] * (c1 + c2);
      const cd b = k2 + i * w[k] * c2;
      const cd d = k2 - m2 * w[k] * w[k] + i * w[k] * c2;
      const cd det = a * d - b * b, f = std::pow(i * w[k], p);
      const cd h1 = f * b / det, h2 = f * a / det;
      worst = std::max({worst, std::abs(r.response[k](0, 0) - h1) / std::abs(h1),
                        std::abs(r.response[k](1, 0) - h2) / std::abs(h2)});
    }
    EXPECT_LT(worst, 1e-12);
    if (q == ResponseQuantity::kDisplacement) Report("two_mass_worst_rel_error", worst);
  }
  // Magnitude / phase accessors agree with the entries.
  const FrequencyResponse r = SecondOrderFrequencyResponse(M, C, K, B, Out, {150.0});
  EXPECT_DOUBLE_EQ(r.Magnitude(1, 0)(0), std::abs(r.response[0](1, 0)));
  EXPECT_DOUBLE_EQ(r.PhaseRad(1, 0)(0), std::arg(r.response[0](1, 0)));
  // Undamped resonance hit exactly fails; bad sizes throw.
  const Eigen::Matrix2d Z = Eigen::Matrix2d::Zero();
  const double wn = std::sqrt(k1 / m1);
  Eigen::Matrix2d Kd = Eigen::Matrix2d::Zero(), Md = Eigen::Matrix2d::Identity();
  Kd(0, 0) = k1;
  Kd(1, 1) = 1.0;
  Md(0, 0) = m1;
  EXPECT_EQ(SecondOrderFrequencyResponse(Md, Z, Kd, B, Out, {wn}).status, Status::kFailure);
  EXPECT_THROW(SecondOrderFrequencyResponse(M, C, K, Eigen::MatrixXd(3, 1), Out, w), InputError);
}

TEST(FrequencyResponse, RotorAtRestMatchesModalSuperposition) {
  // Pinned-pinned Rayleigh shaft with xi K damping: modal damping 2 zeta_r w_r = xi w_r^2,
  // H_jk = sum_r phi_jr phi_kr / (w_r^2 - w^2 + i xi w_r^2 w) over all modes (complete).
  const double xi = 2e-5;
  const model::RotorModel m = model::BuildRotorModel(
      testing::UniformBeam(SolidSteel(0.04, xi), 1.2, 10, End::kPinned, End::kPinned, false), [] {
        model::BuildOptions o;
        o.element.theory = BeamTheory::kRayleigh;
        return o;
      }());
  const std::vector<ForceInput> in = {{{0, 0.36}, Dof::kLateralY}, {{0, 0.84}, Dof::kRotationZ}};
  const std::vector<ResponseOutput> out = {
      {{0, 0.6}, Dof::kLateralY}, {{0, 0.36}, Dof::kLateralY}, {{0, 0.84}, Dof::kRotationZ}};
  std::vector<double> w;
  for (int k = 1; k <= 300; ++k) w.push_back(10.0 * k);
  const FrequencyResponse r = RotorFrequencyResponse(m, 0.0, in, out, w);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  const UndampedModesResult modes = UndampedModes(m);
  ASSERT_EQ(modes.status, Status::kSuccess);
  // The axial and torsion rigid-body modes are not excited by lateral inputs.
  Eigen::MatrixXd Bi(m.num_dofs(), 2), Co(3, m.num_dofs());
  for (int k = 0; k < 2; ++k) Bi.col(k) = m.DofRow(in[k].at, in[k].dof).transpose();
  for (int k = 0; k < 3; ++k) Co.row(k) = m.DofRow(out[k].at, out[k].dof);
  const Eigen::MatrixXd PhiB = modes.shapes.transpose() * Bi, CPhi = Co * modes.shapes;
  const cd i(0, 1);
  double worst = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    Eigen::MatrixXcd h = Eigen::MatrixXcd::Zero(3, 2);
    for (int mode = 0; mode < modes.frequencies_rad_s.size(); ++mode) {
      const double wr2 = std::pow(modes.frequencies_rad_s(mode), 2);
      h += CPhi.col(mode) * PhiB.row(mode) / (wr2 - w[k] * w[k] + i * xi * wr2 * w[k]);
    }
    worst = std::max(worst, (r.response[k] - h).cwiseAbs().maxCoeff() / h.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-8);
  Report("modal_superposition_worst_rel_error", worst);
  // Reciprocity at rest: force at 0.36 -> v(0.84)'s rotation equals moment at 0.84 -> v(0.36).
  const FrequencyResponse& rr = r;
  for (std::size_t k = 0; k < w.size(); k += 37) {
    EXPECT_NEAR(std::abs(rr.response[k](2, 0) - rr.response[k](1, 1)), 0.0,
                1e-10 * std::abs(rr.response[k](1, 1)));
  }
}

TEST(FrequencyResponse, SpinningRotorMatchesStateSpaceResolvent) {
  // Overhung disk on a clamped shaft spinning at 800 rad/s: gyroscopic coupling gives a cross
  // FRF v <- F_z. Reference: C_s (i w I - A)^-1 B_s of the first-order form.
  model::RotorSpec spec =
      testing::UniformBeam(SolidSteel(0.03, 1e-5), 0.6, 6, End::kClamped, End::kFree, false);
  spec.constraints.push_back({{0, 0.0}, {Dof::kAxial, Dof::kTorsion}});
  model::DiskSpec d;
  d.at = {0, 0.6};
  d.mass_kg = 5;
  d.polar_inertia_kg_m2 = 0.05;
  d.transverse_inertia_kg_m2 = 0.025;
  spec.disks.push_back(d);
  spec.dampers.push_back({{0, 0.6}, 40.0, {}});
  const model::RotorModel m = model::BuildRotorModel(spec);
  const double speed = 800.0;
  const std::vector<ForceInput> in = {{{0, 0.6}, Dof::kLateralZ}};
  const std::vector<ResponseOutput> out = {{{0, 0.6}, Dof::kLateralY}, {{0, 0.6}, Dof::kLateralZ}};
  std::vector<double> w;
  for (int k = 0; k < 200; ++k) w.push_back(5.0 + 15.0 * k);
  const FrequencyResponse r = RotorFrequencyResponse(m, speed, in, out, w);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  const model::SystemMatrices s = m.MatricesAt(speed);
  const int n = m.num_dofs();
  const Eigen::MatrixXd Minv = s.mass.inverse();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -Minv * s.stiffness;
  A.bottomRightCorner(n, n) = -Minv * s.damping;
  Eigen::MatrixXd Bs = Eigen::MatrixXd::Zero(2 * n, 1), Cs = Eigen::MatrixXd::Zero(2, 2 * n);
  Bs.bottomRows(n) = Minv * m.DofRow(in[0].at, in[0].dof).transpose();
  for (int k = 0; k < 2; ++k) Cs.row(k).head(n) = m.DofRow(out[k].at, out[k].dof);
  double worst = 0, cross = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Eigen::MatrixXcd R =
        cd(0, w[k]) * Eigen::MatrixXcd::Identity(2 * n, 2 * n) - A.cast<cd>();
    const Eigen::MatrixXcd h = Cs.cast<cd>() * R.partialPivLu().solve(Bs.cast<cd>());
    worst = std::max(worst, (r.response[k] - h).cwiseAbs().maxCoeff() / h.cwiseAbs().maxCoeff());
    cross = std::max(cross, std::abs(h(0, 0)) / std::abs(h(1, 0)));
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(cross, 1e-3);  // the cross FRF is not zero: gyroscopic coupling is present
  Report("spinning_state_space_worst_rel_error", worst);
}

}  // namespace
}  // namespace design::analysis
