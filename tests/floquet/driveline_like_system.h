#pragma once
// A synthetic second-order periodic system shaped like the AMB-driveline closed loops of the
// thesis (Eq. 4.9): a lumped chain of n/2 masses, two AMB stations with derivative gain
// c_amb = 6e4 N s/m on 6 kg (a pole near -1e4 1/s), light structural damping, and NCV-like
// periodic stiffness and inertia at 2 Omega and 4 Omega (orders 1 and 2 of w = 2 pi / T with
// T = pi / Omega), written in descriptor form E(t) = blockdiag(I, M(t)), A = [0 I; -K(t) -C].
// Used by tests and benchmarks only.

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "design/floquet/periodic_system.h"

namespace design::floquet::testing {

/// Builds the synthetic system with `num_states` (even) states at `speed_rpm`.
inline PeriodicSystem DrivelineLikeSystem(int num_states, double speed_rpm,
                                          double periodic_fraction = 0.02, unsigned seed = 12345) {
  const int m = num_states / 2;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd mass(m);
  for (int i = 0; i < m; ++i) mass(i) = 1.0 + 3.0 * u(rng);  // [kg]
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i + 1 < m; ++i) {
    const double ks = 2e5 + 8e5 * u(rng);  // [N/m]
    k(i, i) += ks;
    k(i + 1, i + 1) += ks;
    k(i, i + 1) -= ks;
    k(i + 1, i) -= ks;
  }
  Eigen::MatrixXd c = 1e-5 * k;  // light stiffness-proportional damping [N s/m]
  for (int i = 0; i < m; ++i) c(i, i) += 0.2 * mass(i);
  const int amb[2] = {std::min(2, m - 1), std::max(0, m - 3)};
  for (int s : amb) {
    mass(s) = 6.0;
    k(s, s) += 4e5;  // net AMB stiffness k_i k_p - k_x [N/m]
    c(s, s) += 6e4;  // k_i k_d [N s/m]
  }
  // Periodic stiffness: random symmetric, scaled to a fraction of the nominal stiffness.
  auto random_sym = [&](double scale) {
    Eigen::MatrixXd r(m, m);
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) r(i, j) = 2.0 * u(rng) - 1.0;
    Eigen::MatrixXd s = 0.5 * (r + r.transpose());
    return Eigen::MatrixXd(scale * s / s.norm() * k.norm());
  };
  const int n = 2 * m;
  auto embed_bottom_left = [&](const Eigen::MatrixXd& b) {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
    out.bottomLeftCorner(m, m) = -b;
    return out;
  };
  PeriodicSystem sys;
  const double omega = speed_rpm * 2.0 * M_PI / 60.0;
  sys.period_s = M_PI / omega;
  sys.A.mean = Eigen::MatrixXd::Zero(n, n);
  sys.A.mean.topRightCorner(m, m).setIdentity();
  sys.A.mean.bottomLeftCorner(m, m) = -k;
  sys.A.mean.bottomRightCorner(m, m) = -c;
  sys.A.harmonics.push_back({1, embed_bottom_left(random_sym(periodic_fraction)),
                             embed_bottom_left(random_sym(periodic_fraction))});
  sys.A.harmonics.push_back(
      {2, Eigen::MatrixXd(), embed_bottom_left(random_sym(periodic_fraction / 2))});
  FourierMatrix e;
  e.mean = Eigen::MatrixXd::Identity(n, n);
  e.mean.bottomRightCorner(m, m) = mass.asDiagonal();
  Eigen::MatrixXd dm = Eigen::MatrixXd::Zero(n, n);
  dm.bottomRightCorner(m, m) = (0.01 * mass).asDiagonal();
  e.harmonics.push_back({1, Eigen::MatrixXd(), dm});
  sys.E = e;
  return sys;
}

/// The same nominal chain with NCV-shaped periodic terms: the periodic stiffness and inertia act
/// only through `coupling_coordinates` coordinates q_c = S q (the joint angles of a Cardan chain
/// enter the thesis' Eq. 3.13-3.18 this way), S a fixed c x (n/2) map, so
/// dK(t) = S^T K_c(t) S and dM(t) = S^T M_c(t) S have rank <= c. K_c has orders 1 and 2 (2 Omega,
/// 4 Omega) and is scaled like the full system's (||dK_1|| = periodic_fraction ||K||), so the two
/// systems differ in structure, not in size; M_c modulates by 1% of the mean mass.
inline PeriodicSystem DrivelineLikeLowRankSystem(int num_states, double speed_rpm,
                                                 int coupling_coordinates = 16,
                                                 double periodic_fraction = 0.02,
                                                 unsigned seed = 12345) {
  PeriodicSystem sys = DrivelineLikeSystem(num_states, speed_rpm, 0.0, seed);
  const int m = num_states / 2, c = std::min(coupling_coordinates, m);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd map(c, m);  // S: each coupling coordinate sees a few neighbouring masses
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < c; ++i) map(i, j) = std::exp(-std::abs(i * double(m) / c - j)) * u(rng);
  const Eigen::MatrixXd k = -sys.A.mean.bottomLeftCorner(m, m);
  auto random_sym = [&](double scale) {
    Eigen::MatrixXd r(c, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < c; ++i) r(i, j) = 2.0 * u(rng) - 1.0;
    const Eigen::MatrixXd mapped = map.transpose() * (0.5 * (r + r.transpose())) * map;
    return Eigen::MatrixXd(scale * mapped / mapped.norm() * k.norm());
  };
  const int n = 2 * m;
  auto embed_bottom_left = [&](const Eigen::MatrixXd& b) {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
    out.bottomLeftCorner(m, m) = -b;
    return out;
  };
  sys.A.harmonics.clear();
  sys.A.harmonics.push_back({1, embed_bottom_left(random_sym(periodic_fraction)),
                             embed_bottom_left(random_sym(periodic_fraction))});
  sys.A.harmonics.push_back(
      {2, Eigen::MatrixXd(), embed_bottom_left(random_sym(periodic_fraction / 2))});
  const Eigen::MatrixXd mass = sys.E->mean.bottomRightCorner(m, m);
  const Eigen::MatrixXd dm = map.transpose() * map;
  sys.E->harmonics.front().cosine.bottomRightCorner(m, m) = 0.01 * mass.norm() / dm.norm() * dm;
  return sys;
}

/// The system in the coordinates z = D^-1 x, D diagonal: D^-1 E D z' = D^-1 A D z. The
/// multipliers are those of `system` and the monodromy is D^-1 Phi D (an exact invariance).
inline PeriodicSystem DiagonalSimilarity(PeriodicSystem system, const Eigen::VectorXd& d) {
  auto transform = [&](Eigen::MatrixXd& m) {
    if (m.size()) m = d.cwiseInverse().asDiagonal() * m * d.asDiagonal();
  };
  auto transform_series = [&](FourierMatrix& f) {
    transform(f.mean);
    for (auto& h : f.harmonics) {
      transform(h.sine);
      transform(h.cosine);
    }
  };
  transform_series(system.A);
  if (system.E) transform_series(*system.E);
  return system;
}

/// Decade scales 10^((7 i) mod 19 - 9), i.e. 1e-9 ... 1e9 spread over the states, as when metres,
/// velocities and controller states in A s mix in a closed AMB loop.
inline Eigen::VectorXd DecadeScales(int num_states) {
  Eigen::VectorXd d(num_states);
  for (int i = 0; i < num_states; ++i) d(i) = std::pow(10.0, (i * 7) % 19 - 9.0);
  return d;
}

}  // namespace design::floquet::testing
