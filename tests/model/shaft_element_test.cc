// Shaft element matrices against closed forms (Przemieniecki 1968 Hermite matrices), the exact
// static Timoshenko cantilever, symmetry / skew-symmetry / rigid-body invariants, and an
// independent quadrature of the energy expressions with finite-difference derivatives.

#include "design/model/shaft_element.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <functional>

#include "model/beam_fixtures.h"

namespace design::model {
namespace {

using testing::kPi;
using testing::SolidSteel;
using Mat12 = ElementMatrix<double>;

// Relative comparison reporting the worst entry.
::testing::AssertionResult MatrixNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                      double rel_tol) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Index i = 0, j = 0;
  const double worst = (a - b).cwiseAbs().maxCoeff(&i, &j) / scale;
  if (worst <= rel_tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "worst entry (" << i << "," << j << "): " << a(i, j) << " vs " << b(i, j)
         << ", relative " << worst << " > " << rel_tol;
}

ShaftElementMatrices Element(BeamTheory theory, double L, double xi = 0.0,
                             TorqueStiffnessForm form = TorqueStiffnessForm::kSymmetric) {
  ShaftElementOptions o;
  o.theory = theory;
  o.torque_form = form;
  return ComputeShaftElementMatrices<double>(SolidSteel(0.05, xi), L, o);
}

// Embeds a planar 4x4 block [d1, psi1, d2, psi2] into the v-plane or w-plane of a 12x12.
Mat12 EmbedPlane(const Eigen::Matrix4d& b, bool w_plane) {
  const int v_idx[4] = {1, 5, 7, 11}, w_idx[4] = {2, 4, 8, 10};
  const double w_sign[4] = {1, -1, 1, -1};
  Mat12 m = Mat12::Zero();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (w_plane) {
        m(w_idx[i], w_idx[j]) = w_sign[i] * w_sign[j] * b(i, j);
      } else {
        m(v_idx[i], v_idx[j]) = b(i, j);
      }
    }
  }
  return m;
}

constexpr double kClosedFormTol = 1e-12;  // exact quadrature vs closed form: round-off only

TEST(ShaftElement, EulerBernoulliAndRayleighMatchHermiteClosedForms) {
  const double L = 0.3;
  const BeamSection s = SolidSteel(0.05);
  const double E = s.youngs_modulus_Pa, I = s.area_moment_m4, A = s.area_m2, rho = s.density_kg_m3,
               J = s.polar_moment_m4, G = s.shear_modulus_Pa;
  Eigen::Matrix4d kb, mt, mr;
  kb << 12, 6 * L, -12, 6 * L, 6 * L, 4 * L * L, -6 * L, 2 * L * L, -12, -6 * L, 12, -6 * L, 6 * L,
      2 * L * L, -6 * L, 4 * L * L;
  kb *= E * I / (L * L * L);
  mt << 156, 22 * L, 54, -13 * L, 22 * L, 4 * L * L, 13 * L, -3 * L * L, 54, 13 * L, 156, -22 * L,
      -13 * L, -3 * L * L, -22 * L, 4 * L * L;
  mt *= rho * A * L / 420;
  mr << 36, 3 * L, -36, 3 * L, 3 * L, 4 * L * L, -3 * L, -L * L, -36, -3 * L, 36, -3 * L, 3 * L,
      -L * L, -3 * L, 4 * L * L;
  mr /= 30 * L;  // per unit rho*I; also the geometric stiffness per unit axial force

  Mat12 k_expect = EmbedPlane(kb, false) + EmbedPlane(kb, true);
  Mat12 m_eb = EmbedPlane(mt, false) + EmbedPlane(mt, true);
  const int u[2] = {0, 6}, f[2] = {3, 9};
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      const double sgn = a == b ? 1.0 : -1.0, mm = a == b ? 2.0 : 1.0;
      k_expect(u[a], u[b]) = sgn * E * A / L;
      k_expect(f[a], f[b]) = sgn * G * J / L;
      m_eb(u[a], u[b]) = mm * rho * A * L / 6;
      m_eb(f[a], f[b]) = mm * rho * J * L / 6;
    }
  }
  const Mat12 m_rot = rho * I * (EmbedPlane(mr, false) + EmbedPlane(mr, true));
  const Mat12 kp = EmbedPlane(mr, false) + EmbedPlane(mr, true);

  const ShaftElementMatrices eb = Element(BeamTheory::kEulerBernoulli, L);
  const ShaftElementMatrices ra = Element(BeamTheory::kRayleigh, L);
  EXPECT_TRUE(MatrixNear(eb.stiffness, k_expect, kClosedFormTol));
  EXPECT_TRUE(MatrixNear(ra.stiffness, k_expect, kClosedFormTol));
  EXPECT_TRUE(MatrixNear(eb.mass, m_eb, kClosedFormTol));
  EXPECT_TRUE(MatrixNear(ra.mass, m_eb + m_rot, kClosedFormTol));
  EXPECT_TRUE(MatrixNear(eb.axial_load, kp, kClosedFormTol));
  EXPECT_EQ(eb.gyroscopic.cwiseAbs().maxCoeff(), 0.0);  // EB drops section rotation energy
  // Rayleigh gyroscopic: planar [[0, R], [-R, 0]], R = rho J * (rotary block per unit).
  // th_z1 (v-plane psi1) row vs th_y1 column: G[psi_v, psi_w] = +R, psi_w = -th_y.
  EXPECT_NEAR(ra.gyroscopic(5, 4), -rho * J * 4 * L * L / (30 * L), 1e-12 * rho * J * L);
  EXPECT_NEAR(ra.gyroscopic(1, 2), rho * J * 36 / (30 * L), 1e-12 * rho * J / L);
}

TEST(ShaftElement, SymmetryAndSkewSymmetry) {
  for (BeamTheory t :
       {BeamTheory::kEulerBernoulli, BeamTheory::kRayleigh, BeamTheory::kTimoshenko}) {
    const ShaftElementMatrices e = Element(t, 0.07, 1e-4);
    EXPECT_TRUE(MatrixNear(e.mass, e.mass.transpose(), 1e-14));
    EXPECT_TRUE(MatrixNear(e.stiffness, e.stiffness.transpose(), 1e-14));
    EXPECT_TRUE(MatrixNear(e.axial_load, e.axial_load.transpose(), 1e-14));
    EXPECT_TRUE(MatrixNear(e.axial_torque, e.axial_torque.transpose(), 1e-14));
    EXPECT_TRUE(MatrixNear(e.structural_damping, 1e-4 * e.stiffness, 1e-14));
    if (t != BeamTheory::kEulerBernoulli) {
      EXPECT_TRUE(MatrixNear(e.gyroscopic, -e.gyroscopic.transpose(), 1e-14));
    }
    EXPECT_TRUE(MatrixNear(e.rotating_damping, -e.rotating_damping.transpose(), 1e-14));
    // Mass positive definite; stiffness has exactly the six rigid-body modes.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> km(e.mass), kk(e.stiffness);
    EXPECT_GT(km.eigenvalues().minCoeff(), 0.0);
    const double kmax = kk.eigenvalues().maxCoeff();
    int zero = 0;
    for (int i = 0; i < 12; ++i) zero += std::abs(kk.eigenvalues()(i)) < 1e-10 * kmax;
    EXPECT_EQ(zero, 6);
  }
}

TEST(ShaftElement, TorqueFormsDifferOnlyBySkewEndSlopeTerms) {
  const ShaftElementMatrices sym = Element(BeamTheory::kTimoshenko, 0.2);
  const ShaftElementMatrices vw =
      Element(BeamTheory::kTimoshenko, 0.2, 0.0, TorqueStiffnessForm::kVirtualWork);
  const Mat12 sym_part = (vw.axial_torque + vw.axial_torque.transpose()) / 2;
  EXPECT_TRUE(MatrixNear(sym_part, sym.axial_torque, 1e-13));
  // The skew part involves only the slope DOFs (th_y, th_z) at the two nodes: for a shear-free
  // element it is -1/2 [N'^T N']_0^L, i.e. +/-1/2 on (th_z, th_y) pairs.
  const ShaftElementMatrices vw_eb =
      Element(BeamTheory::kRayleigh, 0.2, 0.0, TorqueStiffnessForm::kVirtualWork);
  const Mat12 skew = (vw_eb.axial_torque - vw_eb.axial_torque.transpose()) / 2;
  Mat12 expect = Mat12::Zero();
  // -dW = T int(dv' w'' - dw' v'') vs the symmetric form: boundary 1/2 [v'w' - w'v'] terms.
  // Node 1 (x = 0) enters with a minus sign, node 2 with a plus sign.
  for (int node = 0; node < 2; ++node) {
    const double s = node == 0 ? -1.0 : 1.0;
    const int thy = 6 * node + 4, thz = 6 * node + 5;
    // v' = th_z, w' = -th_y:  (v'w' - w'v')-type skew on (th_z, th_y).
    expect(thz, thy) = s * 0.5;
    expect(thy, thz) = -s * 0.5;
  }
  EXPECT_TRUE(MatrixNear(skew, expect, 1e-12));
}

TEST(ShaftElement, TimoshenkoCantileverTipIsExact) {
  // One element clamped at node 1, tip force P along y and along z: the static Timoshenko
  // shape functions make the element exact: v = PL^3/3EI + PL/(kappa G A), th = PL^2/2EI.
  const double L = 0.12, P = 1000.0;
  const BeamSection s = SolidSteel(0.05);
  const ShaftElementMatrices e = Element(BeamTheory::kTimoshenko, L);
  const Eigen::Matrix<double, 6, 6> k22 = e.stiffness.block<6, 6>(6, 6);
  const double EI = s.youngs_modulus_Pa * s.area_moment_m4;
  const double kGA = s.shear_coefficient * s.shear_modulus_Pa * s.area_m2;
  const double v_exact = P * L * L * L / (3 * EI) + P * L / kGA, th_exact = P * L * L / (2 * EI);
  Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
  f(1) = P;
  f(2) = P;
  const Eigen::Matrix<double, 6, 1> q = k22.ldlt().solve(f);
  EXPECT_NEAR(q(1) / v_exact, 1.0, 1e-12);
  EXPECT_NEAR(q(2) / v_exact, 1.0, 1e-12);
  EXPECT_NEAR(q(5) / th_exact, 1.0, 1e-12);   // th_z = +v'
  EXPECT_NEAR(q(4) / -th_exact, 1.0, 1e-12);  // th_y = -w'
}

// ---- Independent energy quadrature ----------------------------------------------------------
// Fields are rebuilt from nodal values by solving the static element problem in monomials
// (v cubic, psi quadratic, constant shear strain, E I psi'' + kappa G A gamma = 0), integrated
// with composite Simpson and differentiated by central differences.
struct Field {
  std::function<double(double)> u, v, w, phi, psi_v, psi_w;
};

std::function<double(double)> Planar(const Eigen::Vector4d& d, double L, double flex,
                                     bool want_psi) {
  // Unknowns [a0 a1 a2 a3 b0 b1 b2]; flex = E I / (kappa G A) (0 for no shear).
  Eigen::Matrix<double, 7, 7> A = Eigen::Matrix<double, 7, 7>::Zero();
  Eigen::Matrix<double, 7, 1> r = Eigen::Matrix<double, 7, 1>::Zero();
  A(0, 2) = 2;
  A(0, 5) = -1;
  A(1, 3) = 3;
  A(1, 6) = -1;
  A(2, 6) = 2 * flex;
  A(2, 1) = 1;
  A(2, 4) = -1;
  A(3, 0) = 1;
  r(3) = d(0);
  A(4, 4) = 1;
  r(4) = d(1);
  for (int k = 0; k < 4; ++k) A(5, k) = std::pow(L, k);
  r(5) = d(2);
  for (int k = 0; k < 3; ++k) A(6, 4 + k) = std::pow(L, k);
  r(6) = d(3);
  const Eigen::Matrix<double, 7, 1> c = A.fullPivLu().solve(r);
  if (want_psi) return [c](double x) { return c(4) + c(5) * x + c(6) * x * x; };
  return [c](double x) { return c(0) + c(1) * x + c(2) * x * x + c(3) * x * x * x; };
}

Field MakeField(const Eigen::Matrix<double, 12, 1>& q, double L, double flex) {
  Field f;
  const Eigen::Vector4d dv(q(1), q(5), q(7), q(11)), dw(q(2), -q(4), q(8), -q(10));
  f.u = [=](double x) { return q(0) + (q(6) - q(0)) * x / L; };
  f.phi = [=](double x) { return q(3) + (q(9) - q(3)) * x / L; };
  f.v = Planar(dv, L, flex, false);
  f.w = Planar(dw, L, flex, false);
  f.psi_v = Planar(dv, L, flex, true);
  f.psi_w = Planar(dw, L, flex, true);
  return f;
}

double D1(const std::function<double(double)>& g, double x, double h) {
  return (g(x + h) - g(x - h)) / (2 * h);
}
double D2(const std::function<double(double)>& g, double x, double h) {
  return (g(x + h) - 2 * g(x) + g(x - h)) / (h * h);
}
double Simpson(const std::function<double(double)>& g, double L) {
  const int n = 200;
  double s = g(0) + g(L);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4 : 2) * g(L * k / n);
  return s * L / (3 * n);
}

TEST(ShaftElement, MatricesMatchQuadratureOfEnergyExpressions) {
  const double L = 0.15, xi = 2e-4;
  const BeamSection s = SolidSteel(0.05, xi);
  const double E = s.youngs_modulus_Pa, G = s.shear_modulus_Pa, rho = s.density_kg_m3;
  const double A = s.area_m2, I = s.area_moment_m4, J = s.polar_moment_m4;
  const double kGA = s.shear_coefficient * G * A;
  constexpr double kEnergyTol = 1e-6;  // finite differences (h = 1e-4 L) and Simpson (n = 200)
  const double h = 1e-4 * L;
  for (BeamTheory t :
       {BeamTheory::kEulerBernoulli, BeamTheory::kRayleigh, BeamTheory::kTimoshenko}) {
    const bool shear = t == BeamTheory::kTimoshenko, rotary = t != BeamTheory::kEulerBernoulli;
    const double flex = shear ? E * I / kGA : 0.0;
    const ShaftElementMatrices e = Element(t, L, xi);
    std::vector<Field> unit;
    for (int i = 0; i < 12; ++i) {
      unit.push_back(MakeField(Eigen::Matrix<double, 12, 1>::Unit(i), L, flex));
    }
    Mat12 K, M, Gy, Krd, Kp, Kt;
    for (int i = 0; i < 12; ++i) {
      for (int j = 0; j < 12; ++j) {
        const Field &a = unit[i], &b = unit[j];
        auto gv = [&](const Field& f, double x) { return D1(f.v, x, h) - f.psi_v(x); };
        auto gw = [&](const Field& f, double x) { return D1(f.w, x, h) - f.psi_w(x); };
        auto kv = [&](const Field& f, double x) { return D1(f.psi_v, x, h); };
        auto kw = [&](const Field& f, double x) { return D1(f.psi_w, x, h); };
        K(i, j) = Simpson(
            [&](double x) {
              return E * A * D1(a.u, x, h) * D1(b.u, x, h) +
                     G * J * D1(a.phi, x, h) * D1(b.phi, x, h) +
                     E * I * (kv(a, x) * kv(b, x) + kw(a, x) * kw(b, x)) +
                     (shear ? kGA * (gv(a, x) * gv(b, x) + gw(a, x) * gw(b, x)) : 0.0);
            },
            L);
        M(i, j) = Simpson(
            [&](double x) {
              return rho * A * (a.u(x) * b.u(x) + a.v(x) * b.v(x) + a.w(x) * b.w(x)) +
                     rho * J * a.phi(x) * b.phi(x) +
                     (rotary ? rho * I * (a.psi_v(x) * b.psi_v(x) + a.psi_w(x) * b.psi_w(x)) : 0.0);
            },
            L);
        // Kinetic energy term -Omega rho J th_z_dot th_y with th_y = -psi_w, th_z = psi_v:
        // G_ij = int rho J (th_y_i th_z_j - th_z_i th_y_j).
        Gy(i, j) =
            rotary ? Simpson(
                         [&](double x) {
                           return rho * J * (-a.psi_w(x) * b.psi_v(x) + a.psi_v(x) * b.psi_w(x));
                         },
                         L)
                   : 0.0;
        // Dissipation xi/2 [(eps_v_dot + Omega eps_w)^2 + (eps_w_dot - Omega eps_v)^2].
        Krd(i, j) =
            xi * Simpson(
                     [&](double x) {
                       return E * I * (kv(a, x) * kw(b, x) - kw(a, x) * kv(b, x)) +
                              (shear ? kGA * (gv(a, x) * gw(b, x) - gw(a, x) * gv(b, x)) : 0.0);
                     },
                     L);
        Kp(i, j) = Simpson(
            [&](double x) { return D1(a.v, x, h) * D1(b.v, x, h) + D1(a.w, x, h) * D1(b.w, x, h); },
            L);
        // Hessian of V_T = 1/2 int (v'' w' - w'' v').
        Kt(i, j) = 0.5 * Simpson(
                             [&](double x) {
                               return D2(a.v, x, h) * D1(b.w, x, h) +
                                      D2(b.v, x, h) * D1(a.w, x, h) -
                                      D2(a.w, x, h) * D1(b.v, x, h) - D2(b.w, x, h) * D1(a.v, x, h);
                             },
                             L);
      }
    }
    SCOPED_TRACE(static_cast<int>(t));
    EXPECT_TRUE(MatrixNear(e.stiffness, K, kEnergyTol));
    EXPECT_TRUE(MatrixNear(e.mass, M, kEnergyTol));
    if (rotary) {
      EXPECT_TRUE(MatrixNear(e.gyroscopic, Gy, kEnergyTol));
    }
    EXPECT_TRUE(MatrixNear(e.rotating_damping, Krd, kEnergyTol));
    EXPECT_TRUE(MatrixNear(e.axial_load, Kp, kEnergyTol));
    EXPECT_TRUE(MatrixNear(e.axial_torque, Kt, kEnergyTol));
  }
}

TEST(ShaftElement, SectionValidationNamesTheField) {
  BeamSection s = SolidSteel(0.05);
  std::string err;
  EXPECT_TRUE(IsValid(s, BeamTheory::kTimoshenko, &err));
  s.shear_coefficient = 0;
  EXPECT_TRUE(IsValid(s, BeamTheory::kRayleigh, &err));
  EXPECT_FALSE(IsValid(s, BeamTheory::kTimoshenko, &err));
  EXPECT_NE(err.find("shear_coefficient"), std::string::npos);
}

}  // namespace
}  // namespace design::model
