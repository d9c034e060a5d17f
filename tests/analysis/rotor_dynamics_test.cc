// Rotordynamics against closed forms: Jeffcott rotor whirl eigenvalues and its internal-damping
// instability threshold, gyroscopic splitting of an overhung disk on a massless shaft, the
// Campbell diagram's tracking and critical speeds, unbalance response and API 684 amplification
// factor.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>

#include "design/analysis/campbell.h"
#include "design/analysis/modes.h"
#include "design/analysis/unbalance.h"
#include "model/beam_fixtures.h"

namespace design::analysis {
namespace {

using model::BeamTheory;
using model::Dof;
using testing::kPi;
using testing::SolidSteel;
using cd = std::complex<double>;

// Massless shafts have zero density: the eigen-solvers condense (undamped) or QZ-deflate
// (damped) the massless DOFs exactly, so the closed forms hold to round-off and eigen-solver
// accuracy.
constexpr double kMasslessFactor = 0.0;
constexpr double kMasslessModelTol = 1e-8;

// Jeffcott rotor: pinned-pinned shaft of length L with a disk of mass m at midspan
// (k = 48 EI / L^3), internal (structural) damping xi K, external damper c_e at the disk.
struct Jeffcott {
  double L = 1.0, m = 20.0, xi = 0.0, c_e = 0.0;
  model::BeamSection Section() const {
    model::BeamSection s = SolidSteel(0.05, xi);
    s.density_kg_m3 *= kMasslessFactor;
    return s;
  }
  double k() const {
    const model::BeamSection s = Section();
    return 48 * s.youngs_modulus_Pa * s.area_moment_m4 / std::pow(L, 3);
  }
  model::RotorModel Build() const {
    model::RotorSpec spec;
    model::SegmentSpec seg;
    seg.length_m = L;
    seg.section = Section();
    seg.num_elements = 4;
    spec.segments.push_back(seg);
    model::DiskSpec d;
    d.at = {0, L / 2};
    d.mass_kg = m;
    spec.disks.push_back(d);
    if (c_e > 0) {
      model::DamperSpec dm;
      dm.at = {0, L / 2};
      dm.damping_N_s_m = c_e;
      spec.dampers.push_back(dm);
    }
    spec.constraints.push_back(
        {{0, 0.0}, {Dof::kLateralY, Dof::kLateralZ, Dof::kAxial, Dof::kTorsion}});
    spec.constraints.push_back({{0, L}, {Dof::kLateralY, Dof::kLateralZ}});
    model::BuildOptions o;
    o.element.theory = BeamTheory::kEulerBernoulli;
    return model::BuildRotorModel(spec, o);
  }
};

// The lowest forward and backward lateral modes.
std::pair<DampedMode, DampedMode> LowestForwardBackward(const DampedModesResult& r) {
  DampedMode f, b;
  bool hf = false, hb = false;
  for (const DampedMode& m : r.modes) {
    // Skip the overdamped Kelvin-Voigt relaxation modes of the shaft (lambda ~ -1/xi + i Omega).
    if (m.damping_ratio > 0.5) continue;
    if (!hf && m.whirl == Whirl::kForward) {
      f = m;
      hf = true;
    }
    if (!hb && m.whirl == Whirl::kBackward) {
      b = m;
      hb = true;
    }
  }
  EXPECT_TRUE(hf && hb);
  return {f, b};
}

TEST(Jeffcott, WhirlEigenvaluesMatchComplexQuadratic) {
  Jeffcott j;
  j.xi = 2e-4;
  j.c_e = 150;
  const model::RotorModel model = j.Build();
  const double c_i = j.xi * j.k();
  for (double speed : {0.0, 200.0, 900.0}) {
    // z = v + i w:  m z'' + (c_e + c_i) z' + (k - i c_i Omega) z = 0.
    const cd disc =
        std::sqrt(cd(std::pow(j.c_e + c_i, 2), 0) - 4.0 * j.m * cd(j.k(), -c_i * speed));
    const cd s1 = (-(j.c_e + c_i) + disc) / (2 * j.m), s2 = (-(j.c_e + c_i) - disc) / (2 * j.m);
    const cd s_fwd = s1.imag() > 0 ? s1 : s2;             // z ~ e^{i w t}, w > 0: forward
    const cd s_bwd = std::conj(s1.imag() > 0 ? s2 : s1);  // its real-motion partner
    const DampedModesResult r = DampedModes(model, speed);
    constexpr double kJeffcottTol = kMasslessModelTol;
    if (speed == 0) {  // degenerate pair: whirl undefined, both equal s_fwd
      int found = 0;
      for (const DampedMode& m : r.modes) {
        found += std::abs(m.eigenvalue - s_fwd) < kJeffcottTol * std::abs(s_fwd);
      }
      EXPECT_EQ(found, 2);
      continue;
    }
    const auto [f, b] = LowestForwardBackward(r);
    EXPECT_LT(std::abs(f.eigenvalue - s_fwd) / std::abs(s_fwd), kJeffcottTol)
        << speed << ": " << f.eigenvalue << " vs " << s_fwd;
    EXPECT_LT(std::abs(b.eigenvalue - s_bwd) / std::abs(s_bwd), kJeffcottTol)
        << speed << ": " << b.eigenvalue << " vs " << s_bwd;
    // log decrement and damping ratio are the definitions applied to the eigenvalue.
    EXPECT_NEAR(f.log_decrement, -2 * kPi * f.eigenvalue.real() / f.eigenvalue.imag(), 1e-12);
    EXPECT_NEAR(f.damping_ratio, -f.eigenvalue.real() / std::abs(f.eigenvalue), 1e-12);
  }
}

TEST(Jeffcott, InternalDampingInstabilityThreshold) {
  // Onset of forward-whirl instability: Omega = omega_n (1 + c_e / c_i) (Kimball; Crandall).
  Jeffcott j;
  j.xi = 2e-4;
  const double c_i = j.xi * j.k();
  j.c_e = 0.5 * c_i;
  const model::RotorModel model = j.Build();
  const double wn = std::sqrt(j.k() / j.m), expected = wn * (1 + j.c_e / c_i);
  auto growth = [&](double speed) {
    return LowestForwardBackward(DampedModes(model, speed)).first.eigenvalue.real();
  };
  double lo = wn, hi = 3 * wn;
  ASSERT_LT(growth(lo), 0.0);
  ASSERT_GT(growth(hi), 0.0);
  for (int it = 0; it < 50; ++it) {
    const double mid = (lo + hi) / 2;
    (growth(mid) < 0 ? lo : hi) = mid;
  }
  constexpr double kThresholdTol = kMasslessModelTol;
  EXPECT_NEAR(lo / expected, 1.0, kThresholdTol);
  // The backward mode stays stable well above the threshold.
  EXPECT_LT(LowestForwardBackward(DampedModes(model, 2 * expected)).second.eigenvalue.real(), 0);
}

// Overhung disk at the tip of a massless clamped shaft (Euler-Bernoulli, exact for one element).
struct Overhung {
  double L = 0.5, m = 10, Id = 0.05, Ip = 0.1;
  double torsion_spring = 0;  // extra torsional spring to ground at the disk [N m/rad]
  model::BeamSection Section() const {
    model::BeamSection s = SolidSteel(0.05);
    s.density_kg_m3 *= kMasslessFactor;
    return s;
  }
  model::RotorModel Build() const {
    model::RotorSpec spec;
    model::SegmentSpec seg;
    seg.length_m = L;
    seg.section = Section();
    seg.num_elements = 2;
    spec.segments.push_back(seg);
    model::DiskSpec d;
    d.at = {0, L};
    d.mass_kg = m;
    d.polar_inertia_kg_m2 = Ip;
    d.transverse_inertia_kg_m2 = Id;
    spec.disks.push_back(d);
    model::BearingSpec b;  // torsion only
    b.at = {0, L};
    b.torsional_stiffness_N_m_rad = torsion_spring;
    spec.bearings.push_back(b);
    std::vector<Dof> all(model::kAllDofs.begin(), model::kAllDofs.end());
    spec.constraints.push_back({{0, 0.0}, all});
    model::BuildOptions o;
    o.element.theory = BeamTheory::kEulerBernoulli;
    return model::BuildRotorModel(spec, o);
  }
  // Tip stiffness of the clamped beam in [v, psi]: EI/L^3 [[12, -6L], [-6L, 4L^2]].
  void Stiffness(double* k11, double* k12, double* k22) const {
    const model::BeamSection s = Section();
    const double EI = s.youngs_modulus_Pa * s.area_moment_m4;
    *k11 = 12 * EI / std::pow(L, 3);
    *k12 = -6 * EI / (L * L);
    *k22 = 4 * EI / L;
  }
  // Whirl frequencies w (> 0 forward, < 0 backward) at spin Omega: roots of
  // m Id w^4 - m Ip Om w^3 - (m k22 + k11 Id) w^2 + k11 Ip Om w + (k11 k22 - k12^2) = 0.
  std::vector<double> Whirl(double Om) const {
    double k11, k12, k22;
    Stiffness(&k11, &k12, &k22);
    const double a4 = m * Id;
    Eigen::Vector4d c;  // monic coefficients of w^3, w^2, w, 1
    c << -m * Ip * Om / a4, -(m * k22 + k11 * Id) / a4, k11 * Ip * Om / a4,
        (k11 * k22 - k12 * k12) / a4;
    Eigen::Matrix4d comp = Eigen::Matrix4d::Zero();
    comp.row(0) = -c.transpose();
    comp(1, 0) = comp(2, 1) = comp(3, 2) = 1;
    Eigen::EigenSolver<Eigen::Matrix4d> es(comp);
    std::vector<double> w;
    for (int i = 0; i < 4; ++i) w.push_back(es.eigenvalues()(i).real());
    std::sort(w.begin(), w.end());
    return w;  // [bwd2, bwd1, fwd1, fwd2] (negative ones ascending)
  }
};

TEST(Gyroscopic, SplittingOfOverhungDiskOnMasslessShaft) {
  const Overhung o;
  const model::RotorModel model = o.Build();
  constexpr double kGyroTol = kMasslessModelTol;
  for (double speed : {0.0, 500.0, 2000.0}) {
    const std::vector<double> w = o.Whirl(speed);
    const DampedModesResult r = DampedModes(model, speed);
    std::vector<double> fwd, bwd;
    for (const DampedMode& m : r.modes) {
      if (speed > 0 && m.whirl == Whirl::kForward) fwd.push_back(m.frequency_rad_s);
      if (speed > 0 && m.whirl == Whirl::kBackward) bwd.push_back(m.frequency_rad_s);
    }
    if (speed == 0) {
      // Degenerate pairs at rest: two lowest lateral frequencies equal the 1st root.
      EXPECT_NEAR(r.modes[0].frequency_rad_s / w[2], 1.0, kGyroTol);
      EXPECT_NEAR(r.modes[1].frequency_rad_s / w[2], 1.0, kGyroTol);
      continue;
    }
    ASSERT_GE(fwd.size(), 2u);
    ASSERT_GE(bwd.size(), 2u);
    EXPECT_NEAR(fwd[0] / w[2], 1.0, kGyroTol) << speed;
    EXPECT_NEAR(fwd[1] / w[3], 1.0, kGyroTol) << speed;
    EXPECT_NEAR(bwd[0] / -w[1], 1.0, kGyroTol) << speed;
    EXPECT_NEAR(bwd[1] / -w[0], 1.0, kGyroTol) << speed;
    EXPECT_GT(fwd[0], bwd[0]);  // gyroscopic stiffening of forward whirl
  }
}

TEST(Campbell, TracksThroughCrossingsAndFindsCriticalSpeeds) {
  Overhung o;
  const Eigen::VectorXd speeds = Eigen::VectorXd::LinSpaced(121, 10.0, 3000.0);
  // Tune the torsional mode into the middle of the second backward branch's range so that
  // the two cross (a sort-based tracker would swap them there).
  const model::BeamSection s = o.Section();
  const double gj_l = s.shear_modulus_Pa * s.polar_moment_m4 / o.L;
  const double wt = (-o.Whirl(speeds(0))[0] - o.Whirl(speeds(speeds.size() - 1))[0]) / 2;
  o.torsion_spring = o.Ip * wt * wt - gj_l;
  ASSERT_GT(o.torsion_spring, 0.0);
  const model::RotorModel model = o.Build();
  CampbellOptions opt;
  opt.num_branches = 5;  // 2 x 2 lateral + torsion
  const CampbellResult r = CampbellDiagram(model, speeds, opt);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  // Torsion of the disk: omega_t = sqrt((G J / L + k_spring) / Ip), speed independent.
  int torsion = -1;
  for (int b = 0; b < static_cast<int>(r.branches.size()); ++b) {
    if (r.branches[b].whirl[0] == Whirl::kNotLateral) torsion = b;
  }
  ASSERT_GE(torsion, 0);
  // Tracked, not sorted: the torsional branch keeps its frequency although the second backward
  // branch falls through it.
  EXPECT_LT((r.branches[torsion].frequency_rad_s.array() / wt - 1).abs().maxCoeff(),
            kMasslessModelTol);
  bool crossed = false;
  for (int b = 0; b < static_cast<int>(r.branches.size()); ++b) {
    if (b == torsion) continue;
    const Eigen::VectorXd& f = r.branches[b].frequency_rad_s;
    crossed |= (f(0) - wt) * (f(f.size() - 1) - wt) < 0;
    // Each lateral branch keeps one whirl direction and follows the closed form.
    for (int k = 0; k < speeds.size(); ++k)
      EXPECT_EQ(r.branches[b].whirl[k], r.branches[b].whirl[1]);
    const std::vector<double> w = o.Whirl(speeds(60));
    const double fv = f(60);
    const double nearest = std::min(
        {std::abs(fv - w[3]), std::abs(fv - w[2]), std::abs(fv + w[1]), std::abs(fv + w[0])});
    EXPECT_LT(nearest / fv, kMasslessModelTol);
  }
  EXPECT_TRUE(crossed) << "test setup: no branch crosses the torsional frequency";

  // Synchronous (1x) critical speeds from the closed form, w = +Omega (forward) or -Omega:
  // m (Id -/+ Ip) W^2 - (m k22 + k11 (Id -/+ Ip)) W + (k11 k22 - k12^2) = 0, W = Omega^2.
  double k11, k12, k22;
  o.Stiffness(&k11, &k12, &k22);
  auto roots = [&](double Ieff) {
    const double a = o.m * Ieff, b = -(o.m * k22 + k11 * Ieff), c = k11 * k22 - k12 * k12;
    const double d = std::sqrt(b * b - 4 * a * c);
    std::vector<double> W = {(-b - d) / (2 * a), (-b + d) / (2 * a)};
    std::vector<double> out;
    for (double x : W) {
      if (x > 0) out.push_back(std::sqrt(x));
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  const double fwd1 = roots(o.Id - o.Ip)[0], bwd1 = roots(o.Id + o.Ip)[0];
  double got_f = 0, got_b = 0;
  for (const CriticalSpeed& c : r.critical_speeds) {
    if (c.order != 1) continue;
    if (c.whirl == Whirl::kForward && got_f == 0) got_f = c.speed_rad_s;
    if (c.whirl == Whirl::kBackward && got_b == 0) got_b = c.speed_rad_s;
  }
  // Linear interpolation between grid points of spacing ~25 rad/s on curved branches.
  constexpr double kCrossingTol = 2e-3;
  EXPECT_NEAR(got_f / fwd1, 1.0, kCrossingTol);
  EXPECT_NEAR(got_b / bwd1, 1.0, kCrossingTol);
}

// The speeds' eigen-solves run in parallel and the tracking after them: the diagram (through
// the branch crossing above) is bit-identical for 1, 2 and 3 threads, an uneven split of 121
// speeds included.
TEST(Campbell, ResultIsBitIdenticalForAnyThreadCount) {
  Overhung o;
  const Eigen::VectorXd speeds = Eigen::VectorXd::LinSpaced(121, 10.0, 3000.0);
  const model::BeamSection s = o.Section();
  const double gj_l = s.shear_modulus_Pa * s.polar_moment_m4 / o.L;
  const double wt = (-o.Whirl(speeds(0))[0] - o.Whirl(speeds(speeds.size() - 1))[0]) / 2;
  o.torsion_spring = o.Ip * wt * wt - gj_l;
  const model::RotorModel model = o.Build();
  CampbellOptions opt;
  opt.num_branches = 5;
  const CampbellResult one = CampbellDiagram(model, speeds, opt, parallel::Parallelism{1});
  ASSERT_EQ(one.status, Status::kSuccess) << one.message;
  for (int threads : {2, 3}) {
    const CampbellResult many = CampbellDiagram(model, speeds, opt, parallel::Parallelism{threads});
    ASSERT_EQ(many.status, Status::kSuccess) << many.message;
    EXPECT_EQ(many.message, one.message);
    ASSERT_EQ(many.branches.size(), one.branches.size());
    for (std::size_t b = 0; b < one.branches.size(); ++b) {
      // Exact equality (==), not a tolerance: the same solves, the same order of tracking.
      EXPECT_TRUE(many.branches[b].frequency_rad_s == one.branches[b].frequency_rad_s) << b;
      EXPECT_TRUE(many.branches[b].damping_ratio == one.branches[b].damping_ratio) << b;
      EXPECT_TRUE(many.branches[b].forward_index == one.branches[b].forward_index) << b;
      EXPECT_TRUE(many.branches[b].min_mac == one.branches[b].min_mac) << b;
      EXPECT_EQ(many.branches[b].whirl, one.branches[b].whirl) << b;
    }
    ASSERT_EQ(many.critical_speeds.size(), one.critical_speeds.size());
    for (std::size_t c = 0; c < one.critical_speeds.size(); ++c) {
      EXPECT_EQ(many.critical_speeds[c].speed_rad_s, one.critical_speeds[c].speed_rad_s);
      EXPECT_EQ(many.critical_speeds[c].branch, one.critical_speeds[c].branch);
    }
  }
}

TEST(Unbalance, JeffcottResponseAndAmplificationFactor) {
  Jeffcott j;
  const double zeta = 0.02;
  j.c_e = 2 * zeta * std::sqrt(j.k() * j.m);
  const model::RotorModel model = j.Build();
  const double wn = std::sqrt(j.k() / j.m), me = 1e-4;  // 100 g mm
  PointUnbalance u;
  u.at = {0, j.L / 2};
  u.magnitude_kg_m = me;
  u.phase_rad = 0.3;
  const std::vector<ResponseOutput> out = {{{0, j.L / 2}, Dof::kLateralY},
                                           {{0, j.L / 2}, Dof::kLateralZ}};
  const Eigen::VectorXd speeds = Eigen::VectorXd::LinSpaced(2001, 0.5 * wn, 1.5 * wn);
  const UnbalanceResponseResult r = UnbalanceResponse(model, {u}, out, speeds);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  double worst = 0;
  for (int k = 0; k < speeds.size(); ++k) {
    const double w = speeds(k);
    const cd exact = me * w * w * std::exp(cd(0, u.phase_rad)) / cd(j.k() - j.m * w * w, j.c_e * w);
    worst = std::max(worst, std::abs(r.amplitude(0, k) - exact) / std::abs(exact));
    worst = std::max(worst, std::abs(r.amplitude(1, k) - cd(0, -1) * exact) / std::abs(exact));
  }
  constexpr double kResponseTol = 1e-5;
  EXPECT_LT(worst, kResponseTol);

  // Reference AF from the closed-form magnitude A(w) = me w^2 / |k - m w^2 + i c w|: peak by
  // golden section, half-power points by bisection.
  auto A = [&](double w) { return std::abs(me * w * w / cd(j.k() - j.m * w * w, j.c_e * w)); };
  double a = 0.8 * wn, b = 1.2 * wn;
  for (int it = 0; it < 200; ++it) {
    const double x1 = b - 0.618033988749895 * (b - a), x2 = a + 0.618033988749895 * (b - a);
    (A(x1) < A(x2) ? a : b) = (A(x1) < A(x2) ? x1 : x2);
  }
  const double nc = (a + b) / 2, level = A(nc) / std::sqrt(2.0);
  auto bisect = [&](double lo, double hi) {
    for (int it = 0; it < 200; ++it) {
      const double mid = (lo + hi) / 2;
      ((A(mid) - level) * (A(lo) - level) > 0 ? lo : hi) = mid;
    }
    return (lo + hi) / 2;
  };
  const double n1 = bisect(0.5 * wn, nc), n2 = bisect(nc, 1.5 * wn);
  const double af_ref = nc / (n2 - n1);
  const std::vector<ResponsePeak> peaks =
      FindResponsePeaks(speeds, r.amplitude.row(0).cwiseAbs().transpose());
  ASSERT_EQ(peaks.size(), 1u);
  ASSERT_TRUE(peaks[0].complete);
  constexpr double kAfTol = 1e-3;  // grid spacing 5e-4 wn against a half-power width 0.04 wn
  EXPECT_NEAR(peaks[0].amplification_factor / af_ref, 1.0, kAfTol);
  EXPECT_NEAR(peaks[0].speed_rad_s / nc, 1.0, 1e-5);
  // And the textbook approximation AF ~ 1 / (2 zeta) to O(zeta).
  EXPECT_NEAR(peaks[0].amplification_factor * 2 * zeta, 1.0, 2 * zeta);
  EXPECT_NEAR(SeparationMarginPercent(nc, 1.2 * nc, 1.5 * nc), 100 * 0.2 / 1.2, 1e-12);
  EXPECT_LT(SeparationMarginPercent(nc, 0.9 * nc, 1.5 * nc), 0);
}

}  // namespace
}  // namespace design::analysis
