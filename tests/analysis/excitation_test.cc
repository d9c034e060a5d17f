// Synchronous excitation beyond point unbalances: ISO 21940-11 balance grades against hand
// values, the bowed Jeffcott rotor on flexible bearings against its closed form (Nicholas et
// al. 1976), sensor runout as a pure output disturbance, and distributed eccentricity (uniform,
// first-order sine of Eq. 4.5, relative phase between segments) against the continuous
// Euler-Bernoulli solution, consistent vs lumped integration.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>

#include "design/analysis/synchronous_excitation.h"
#include "model/beam_fixtures.h"

namespace design::analysis {
namespace {

using cd = std::complex<double>;
using model::BeamTheory;
using model::Dof;
using testing::End;
using testing::kPi;
using testing::SolidSteel;

void Report(const char* what, double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", value);
  ::testing::Test::RecordProperty(what, buf);
  std::printf("[ achieved ] %s = %s\n", what, buf);
}

TEST(BalanceGrade, Iso21940HandExamples) {
  // G 6.3, 100 kg, 3000 rpm: U = 1000 * 6.3 * 100 / 314.159 = 2005.35 g mm, e = 20.05 um.
  const double omega = 3000 * 2 * kPi / 60;
  EXPECT_NEAR(PermissibleResidualUnbalanceKgM(6.3, 100, omega) / kGramMillimetre, 2005.35, 0.01);
  EXPECT_NEAR(PermissibleEccentricityM(6.3, omega) * 1e6, 20.0535, 1e-4);
  // G 2.5, 5 kg, 10000 rpm: U = 1000 * 2.5 * 5 / 1047.20 = 11.937 g mm.
  const double omega2 = 10000 * 2 * kPi / 60;
  const double u = PermissibleResidualUnbalanceKgM(2.5, 5, omega2);
  EXPECT_NEAR(u / kGramMillimetre, 11.937, 1e-3);
  EXPECT_NEAR(BalanceGradeMmS(u, 5, omega2), 2.5, 1e-12);
  EXPECT_THROW(PermissibleEccentricityM(1.0, 0.0), InputError);
}

// Jeffcott rotor on flexible bearings: massless pinned shaft (k_s = 48 EI / L^3), disk m at
// midspan with an external damper c, bearings k_b at both ends, internal damping xi K in the
// shaft. Closed form (forward synchronous, bearings massless):
//   (k_eff - m W^2 + i c W) Z = k_eff delta e^{i beta} + m e W^2 e^{i alpha},
//   k_eff = k_s k_B / (k_s + k_B), k_B = 2 k_b;
// internal damping drops out of a forward synchronous orbit, with or without bow.
struct BowedJeffcott {
  double L = 1.0, m = 25.0, c = 300.0, kb = 2e6;
  model::BeamSection section = [] {
    model::BeamSection s = SolidSteel(0.04, 1e-3);
    s.density_kg_m3 = 0;
    return s;
  }();
  double ks() const {
    return 48 * section.youngs_modulus_Pa * section.area_moment_m4 / (L * L * L);
  }
  double keff() const { return ks() * 2 * kb / (ks() + 2 * kb); }
  model::RotorModel Build() const {
    model::RotorSpec spec;
    spec.segments.push_back({"shaft", 0.0, L, section, 6, true, 0, 0});
    model::DiskSpec d;
    d.at = {0, L / 2};
    d.mass_kg = m;
    spec.disks.push_back(d);
    spec.dampers.push_back({{0, L / 2}, c, {}});
    for (double x : {0.0, L}) {
      model::BearingSpec b;
      b.at = {0, x};
      b.stiffness_N_m = kb * Eigen::Matrix2d::Identity();
      spec.bearings.push_back(b);
    }
    spec.constraints.push_back({{0, 0.0}, {Dof::kAxial, Dof::kTorsion}});
    model::BuildOptions o;
    o.element.theory = BeamTheory::kEulerBernoulli;
    return model::BuildRotorModel(spec, o);
  }
};

TEST(ShaftBow, BowedJeffcottMatchesClosedFormAndDiffersFromUnbalance) {
  const BowedJeffcott j;
  const model::RotorModel model = j.Build();
  const double delta = 50e-6, beta = 0.7, e = 20e-6, alpha = -1.1;
  const double wn = std::sqrt(j.keff() / j.m);
  Eigen::VectorXd speeds = Eigen::VectorXd::LinSpaced(401, 1e-3 * wn, 4 * wn);
  const std::vector<ResponseOutput> out = {{{0, j.L / 2}, Dof::kLateralY},
                                           {{0, j.L / 2}, Dof::kLateralZ}};
  SynchronousExcitation bow, unbalance;
  bow.bows.push_back({0, delta, beta});
  unbalance.point_unbalances.push_back({{0, j.L / 2}, j.m * e, alpha});
  const auto rb = SynchronousResponse(model, bow, out, speeds);
  const auto ru = SynchronousResponse(model, unbalance, out, speeds);
  ASSERT_EQ(rb.status, Status::kSuccess) << rb.message;
  ASSERT_EQ(ru.status, Status::kSuccess) << ru.message;
  const cd i(0, 1);
  double worst = 0;
  for (int s = 0; s < speeds.size(); ++s) {
    const double w = speeds(s);
    const cd den = j.keff() - j.m * w * w + i * j.c * w;
    const cd zb = j.keff() * delta * std::exp(i * beta) / den;
    const cd zu = j.m * e * w * w * std::exp(i * alpha) / den;
    worst = std::max({worst, std::abs(rb.displacement(0, s) - zb) / delta,
                      std::abs(rb.displacement(1, s) + i * zb) / delta,
                      std::abs(ru.displacement(0, s) - zu) / e,
                      std::abs(ru.displacement(1, s) + i * zu) / e});
  }
  constexpr double kClosedFormTol = 1e-8;  // massless shaft condensed exactly: round-off
  EXPECT_LT(worst, kClosedFormTol);
  Report("bowed_jeffcott_worst_error_over_amplitude", worst);
  // Low speed: the bow response is the bow, the unbalance response vanishes; high speed: the
  // unbalance response tends to -e (rotation about the mass centre), the bow response to 0.
  // (The lowest speed is 1e-3 w_n: the damping phase lag there is 2 zeta 1e-3.)
  EXPECT_NEAR(std::abs(rb.displacement(0, 0)) / delta, 1.0, 1e-5);
  EXPECT_NEAR(std::arg(rb.displacement(0, 0)), beta, 1e-3);
  EXPECT_LT(std::abs(ru.displacement(0, 0)) / e, 1e-5);
  const int last = static_cast<int>(speeds.size()) - 1;
  EXPECT_LT(std::abs(rb.displacement(0, last)) / delta, 0.1);
  EXPECT_NEAR(std::abs(ru.displacement(0, last)) / e, 1.0, 0.1);
}

TEST(SensorRunout, AddsToTheMeasurementOnly) {
  const BowedJeffcott j;
  const model::RotorModel model = j.Build();
  const double r = 8e-6, phase = 0.3;
  SynchronousExcitation x;
  x.point_unbalances.push_back({{0, j.L / 2}, 1e-4, 0.0});
  SynchronousExcitation with_runout = x;
  with_runout.runouts.push_back({{0, j.L / 2}, r, phase});
  const std::vector<ResponseOutput> out = {
      {{0, j.L / 2}, Dof::kLateralY}, {{0, j.L / 2}, Dof::kLateralZ}, {{0, 0.0}, Dof::kLateralY}};
  const Eigen::VectorXd speeds = Eigen::VectorXd::LinSpaced(5, 100, 900);
  const auto a = SynchronousResponse(model, x, out, speeds);
  const auto b = SynchronousResponse(model, with_runout, out, speeds);
  ASSERT_EQ(b.status, Status::kSuccess);
  const cd i(0, 1), ro = r * std::exp(i * phase);
  EXPECT_EQ((a.displacement - b.displacement).cwiseAbs().maxCoeff(), 0.0);  // no force
  for (int s = 0; s < speeds.size(); ++s) {
    EXPECT_NEAR(std::abs(b.measured(0, s) - b.displacement(0, s) - ro), 0.0, 1e-18);
    EXPECT_NEAR(std::abs(b.measured(1, s) - b.displacement(1, s) + i * ro), 0.0, 1e-18);
    EXPECT_EQ(b.measured(2, s), b.displacement(2, s));  // another station: no runout
  }
}

// Pinned-pinned Euler-Bernoulli shaft, undamped, forward synchronous response to distributed
// eccentricity: EI V'''' - mu W^2 V = mu e(x) W^2.
struct EbShaft {
  double L = 1.0;
  model::BeamSection s = SolidSteel(0.05);
  double EI() const { return s.youngs_modulus_Pa * s.area_moment_m4; }
  double mu() const { return s.density_kg_m3 * s.area_m2; }
  double w1() const { return std::pow(kPi / L, 2) * std::sqrt(EI() / mu()); }
  model::RotorModel Build(int n, int segments = 1) const {
    model::RotorSpec spec;
    for (int k = 0; k < segments; ++k) {
      spec.segments.push_back({"s" + std::to_string(k), k * L, L, s, n, true, 0, 0});
      if (k > 0) spec.couplings.push_back({k - 1, k, model::CouplingKind::kRigid});
    }
    spec.constraints.push_back(
        {{0, 0.0}, {Dof::kLateralY, Dof::kLateralZ, Dof::kAxial, Dof::kTorsion}});
    spec.constraints.push_back({{segments - 1, segments * L}, {Dof::kLateralY, Dof::kLateralZ}});
    model::BuildOptions o;
    o.element.theory = BeamTheory::kEulerBernoulli;
    return model::BuildRotorModel(spec, o);
  }
};

cd MidspanResponse(const model::RotorModel& m, const SynchronousExcitation& x, double x_m,
                   int segment, double speed, cd* w_out = nullptr) {
  const std::vector<ResponseOutput> out = {{{segment, x_m}, Dof::kLateralY},
                                           {{segment, x_m}, Dof::kLateralZ}};
  const auto r = SynchronousResponse(m, x, out, Eigen::VectorXd::Constant(1, speed));
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  if (w_out) *w_out = r.displacement(1, 0);
  return r.displacement(0, 0);
}

TEST(DistributedEccentricity, SineBendConsistentConvergesFasterThanLumped) {
  const EbShaft b;
  const double e = 1e-4, speed = 0.5 * b.w1(), k = kPi / b.L;
  const double exact =
      b.mu() * e * speed * speed / (b.EI() * std::pow(k, 4) - b.mu() * speed * speed);
  std::vector<double> err_c, err_l;
  for (int n : {2, 4, 8, 16}) {
    const model::RotorModel m = b.Build(n);
    SynchronousExcitation x;
    x.eccentricity.push_back({0, DistributionShape::kFirstOrderSine, e, 0.0});
    cd w;
    const cd vc = MidspanResponse(m, x, b.L / 2, 0, speed, &w);
    EXPECT_NEAR(std::abs(w + cd(0, 1) * vc), 0.0, 1e-10 * std::abs(vc));  // forward
    x.integration = EccentricityIntegration::kLumped;
    const cd vl = MidspanResponse(m, x, b.L / 2, 0, speed);
    err_c.push_back(std::abs(vc - exact) / exact);
    err_l.push_back(std::abs(vl - exact) / exact);
  }
  for (std::size_t k2 = 0; k2 < err_c.size(); ++k2) EXPECT_LT(err_c[k2], err_l[k2]);
  const double rate_c = std::log2(err_c[2] / err_c[3]), rate_l = std::log2(err_l[2] / err_l[3]);
  EXPECT_NEAR(rate_c, 4.0, 0.3);  // consistent: the FE's own O(h^4) frequency error
  EXPECT_NEAR(rate_l, 2.0, 0.3);  // lumped: O(h^2) load error
  EXPECT_LT(err_c[3], 1e-5);
  Report("sine_consistent_rel_error_16el", err_c[3]);
  Report("sine_lumped_rel_error_16el", err_l[3]);
  Report("sine_consistent_rate", rate_c);
  Report("sine_lumped_rate", rate_l);
}

TEST(DistributedEccentricity, UniformAndRelativePhaseMatchContinuousSolutions) {
  const EbShaft b;
  const double e = 1e-4, speed = 0.6 * b.w1();
  // Uniform e: V(mid) = -e + e / (2 cos(bL/2)) + e / (2 cosh(bL/2)), b^4 = mu W^2 / EI.
  const double beta = std::pow(b.mu() * speed * speed / b.EI(), 0.25);
  const double exact_uniform =
      -e + e / (2 * std::cos(beta * b.L / 2)) + e / (2 * std::cosh(beta * b.L / 2));
  SynchronousExcitation u;
  u.eccentricity.push_back({0, DistributionShape::kUniform, e, 0.0});
  const cd vu = MidspanResponse(b.Build(16), u, b.L / 2, 0, speed);
  const double err_u = std::abs(vu - exact_uniform) / std::abs(exact_uniform);
  EXPECT_LT(err_u, 1e-5);
  Report("uniform_consistent_rel_error_16el", err_u);

  // Two rigidly joined segments (a 2L pinned-pinned beam) with sine bends of opposite phase:
  // e(x) = e sin(pi x / L) over [0, 2L], the beam's second mode, V = A sin(pi x / L).
  const double w2 = 0.5 * b.w1();  // second mode of the 2L beam is at b.w1()
  const double A = b.mu() * e * w2 * w2 / (b.EI() * std::pow(kPi / b.L, 4) - b.mu() * w2 * w2);
  SynchronousExcitation p;
  p.eccentricity.push_back({0, DistributionShape::kFirstOrderSine, e, 0.0});
  p.eccentricity.push_back({1, DistributionShape::kFirstOrderSine, e, kPi});
  const model::RotorModel m2 = b.Build(16, 2);
  const cd v1 = MidspanResponse(m2, p, b.L / 2, 0, w2);
  const cd v2 = MidspanResponse(m2, p, 1.5 * b.L, 1, w2);
  const double err_p = std::max(std::abs(v1 - A), std::abs(v2 + A)) / A;
  EXPECT_LT(err_p, 1e-5);
  Report("relative_phase_rel_error_16el", err_p);
  // Lumped point unbalances carry the whole eccentric mass: sum = mu e 2L / pi per segment.
  const auto points =
      LumpedPointUnbalances(b.Build(8), {{0, DistributionShape::kFirstOrderSine, e, 0.3}});
  double total = 0;
  for (const auto& pu : points) {
    total += pu.magnitude_kg_m;
    EXPECT_EQ(pu.phase_rad, 0.3);
  }
  EXPECT_NEAR(total, b.mu() * e * 2 * b.L / kPi, 1e-12 * total);
}

}  // namespace
}  // namespace design::analysis
