#pragma once
// Template implementation of design::model::ComputeShaftElementMatrices. Included by
// design/model/shaft_element.h only; not a public header on its own.

#include <array>

namespace design::model::internal {

/// Planar interpolation at one point: translation N, its first and second x-derivatives, the
/// section rotation Psi and its x-derivative, each a row over d = [d1, psi1, d2, psi2].
template <typename Scalar>
struct PlanarShape {
  Eigen::Matrix<Scalar, 1, 4> n, dn, ddn, psi, dpsi;
};

/// Static Timoshenko shape functions (Przemieniecki 1968; Nelson 1980) at xi = x / L. With
/// Phi = 0 they reduce to the cubic Hermite basis and Psi = N'.
template <typename Scalar>
PlanarShape<Scalar> EvaluatePlanarShape(const Scalar& xi, const Scalar& L, const Scalar& phi) {
  const Scalar c = Scalar(1) / (Scalar(1) + phi);
  const Scalar xi2 = xi * xi, xi3 = xi2 * xi;
  const Scalar h = phi / Scalar(2) * (xi - xi2);
  PlanarShape<Scalar> s;
  s.n << c * (Scalar(1) - Scalar(3) * xi2 + Scalar(2) * xi3 + phi * (Scalar(1) - xi)),
      c * L * (xi - Scalar(2) * xi2 + xi3 + h), c * (Scalar(3) * xi2 - Scalar(2) * xi3 + phi * xi),
      c * L * (-xi2 + xi3 - h);
  const Scalar dh = phi / Scalar(2) * (Scalar(1) - Scalar(2) * xi);
  s.dn << c / L * (-Scalar(6) * xi + Scalar(6) * xi2 - phi),
      c * (Scalar(1) - Scalar(4) * xi + Scalar(3) * xi2 + dh),
      c / L * (Scalar(6) * xi - Scalar(6) * xi2 + phi),
      c * (-Scalar(2) * xi + Scalar(3) * xi2 - dh);
  s.ddn << c / (L * L) * (Scalar(12) * xi - Scalar(6)), c / L * (Scalar(6) * xi - Scalar(4) - phi),
      c / (L * L) * (Scalar(6) - Scalar(12) * xi), c / L * (Scalar(6) * xi - Scalar(2) + phi);
  s.psi << c * Scalar(6) * (xi2 - xi) / L,
      c * (Scalar(1) - Scalar(4) * xi + Scalar(3) * xi2 + phi * (Scalar(1) - xi)),
      c * Scalar(6) * (xi - xi2) / L, c * (-Scalar(2) * xi + Scalar(3) * xi2 + phi * xi);
  // psi' equals v'' because the shear strain v' - psi is constant over the element.
  s.dpsi = s.ddn;
  return s;
}

/// Global DOF index of planar DOF k (0..3) of the v-plane or w-plane, and its sign.
struct PlanarMap {
  std::array<int, 4> index;
  std::array<double, 4> sign;
};
/// v-plane: [v1, th_z1, v2, th_z2].
inline PlanarMap VPlaneMap() { return {{1, 5, 7, 11}, {1.0, 1.0, 1.0, 1.0}}; }
/// w-plane: [w1, -th_y1, w2, -th_y2] (psi_w = -th_y = w' without shear).
inline PlanarMap WPlaneMap() { return {{2, 4, 8, 10}, {1.0, -1.0, 1.0, -1.0}}; }

/// out += T_a^T block T_b, where T_a, T_b map the 12 element DOFs onto planar DOFs.
template <typename Scalar>
void AddPlanarBlock(const Eigen::Matrix<Scalar, 4, 4>& block, const PlanarMap& a,
                    const PlanarMap& b, ElementMatrix<Scalar>* out) {
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      (*out)(a.index[i], b.index[j]) += Scalar(a.sign[i] * b.sign[j]) * block(i, j);
    }
  }
}

}  // namespace design::model::internal

namespace design::model {

template <typename Scalar>
ShaftElementMatricesT<Scalar> ComputeShaftElementMatrices(const BeamSectionT<Scalar>& s,
                                                          const Scalar& L,
                                                          const ShaftElementOptions& options) {
  using Mat4 = Eigen::Matrix<Scalar, 4, 4>;
  const bool rotary = options.theory != BeamTheory::kEulerBernoulli;
  const bool shear = options.theory == BeamTheory::kTimoshenko;
  const Scalar E = s.youngs_modulus_Pa, G = s.shear_modulus_Pa, rho = s.density_kg_m3;
  const Scalar A = s.area_m2, J = s.polar_moment_m4;
  const Scalar kGA = s.shear_coefficient * G * A;
  // v-plane bends about z (I_z = area_moment_m4), w-plane about y (I_y, Eq. A.8 / A.10).
  const Scalar I_z = s.area_moment_m4;
  const Scalar I_y = s.area_moment_y_m4 > Scalar(0) ? s.area_moment_y_m4 : s.area_moment_m4;
  const bool axisymmetric = !(s.area_moment_y_m4 > Scalar(0)) || s.area_moment_y_m4 == I_z;

  // The planar integrals of one bending plane with second moment I (shear parameter
  // Phi = 12 E I / (kappa G A L^2) depends on I, so each plane has its own shape functions).
  struct PlaneIntegrals {
    Mat4 m_trans, m_rot, k_bend, k_shear, k_slope, p_torque;
  };
  auto integrate = [&](const Scalar& I) {
    const Scalar phi = shear ? Scalar(12) * E * I / (kGA * L * L) : Scalar(0);
    // 4-point Gauss-Legendre on [0, 1]: exact to degree 7, the integrands are degree <= 6.
    static constexpr std::array<double, 4> kXi = {0.0694318442029737, 0.3300094782075719,
                                                  0.6699905217924281, 0.9305681557970263};
    static constexpr std::array<double, 4> kW = {0.1739274225687269, 0.3260725774312731,
                                                 0.3260725774312731, 0.1739274225687269};
    PlaneIntegrals p;
    p.m_trans = p.m_rot = p.k_bend = p.k_shear = p.k_slope = p.p_torque = Mat4::Zero();
    for (int g = 0; g < 4; ++g) {
      const auto sh = internal::EvaluatePlanarShape<Scalar>(Scalar(kXi[g]), L, phi);
      const Scalar w = Scalar(kW[g]) * L;
      p.m_trans += w * sh.n.transpose() * sh.n;
      p.m_rot += w * sh.psi.transpose() * sh.psi;
      p.k_bend += w * sh.dpsi.transpose() * sh.dpsi;
      const Eigen::Matrix<Scalar, 1, 4> gamma = sh.dn - sh.psi;
      p.k_shear += w * gamma.transpose() * gamma;
      p.k_slope += w * sh.dn.transpose() * sh.dn;
      p.p_torque += w * sh.dn.transpose() * sh.ddn;  // P = int N'^T N''
    }
    return p;
  };
  const PlaneIntegrals pv = integrate(I_z);
  const PlaneIntegrals pw = axisymmetric ? pv : integrate(I_y);
  auto mass_of = [&](const PlaneIntegrals& p, const Scalar& I) {
    return Mat4(rho * A * p.m_trans + (rotary ? Mat4(rho * I * p.m_rot) : Mat4::Zero()));
  };
  auto stiff_of = [&](const PlaneIntegrals& p, const Scalar& I) {
    return Mat4(E * I * p.k_bend + (shear ? Mat4(kGA * p.k_shear) : Mat4::Zero()));
  };
  const Mat4 mass_v = mass_of(pv, I_z), mass_w = mass_of(pw, I_y);
  const Mat4 stiff_v = stiff_of(pv, I_z), stiff_w = stiff_of(pw, I_y);

  const internal::PlanarMap vp = internal::VPlaneMap(), wp = internal::WPlaneMap();
  ShaftElementMatricesT<Scalar> out;
  out.mass.setZero();
  out.gyroscopic.setZero();
  out.stiffness.setZero();
  out.rotating_damping.setZero();
  out.axial_load.setZero();
  out.axial_torque.setZero();

  // Lateral, symmetric: one block per plane.
  internal::AddPlanarBlock<Scalar>(mass_v, vp, vp, &out.mass);
  internal::AddPlanarBlock<Scalar>(mass_w, wp, wp, &out.mass);
  internal::AddPlanarBlock<Scalar>(stiff_v, vp, vp, &out.stiffness);
  internal::AddPlanarBlock<Scalar>(stiff_w, wp, wp, &out.stiffness);
  internal::AddPlanarBlock<Scalar>(pv.k_slope, vp, vp, &out.axial_load);
  internal::AddPlanarBlock<Scalar>(pw.k_slope, wp, wp, &out.axial_load);
  // The spin-dependent and torque terms below couple the planes; they are defined for an
  // axisymmetric section (a spinning shaft). For an asymmetric (foundation) section they are
  // formed from the v-plane shape functions and are never assembled (the builder refuses a
  // rotating asymmetric segment and a torque on a non-rotating one has no meaning here).
  const Mat4 gyro_lat = rotary ? Mat4(rho * J * pv.m_rot) : Mat4::Zero();
  const Mat4 q_skew = pv.p_torque.transpose() - pv.p_torque;  // int (N''^T N' - N'^T N'')
  // Gyroscopic: from -Omega rho J th_z_dot th_y, G = int rho J (N_thy^T N_thz - N_thz^T N_thy)
  // which in planar DOFs is [[0, R], [-R, 0]].
  internal::AddPlanarBlock<Scalar>(gyro_lat, vp, wp, &out.gyroscopic);
  internal::AddPlanarBlock<Scalar>(Mat4(-gyro_lat), wp, vp, &out.gyroscopic);
  // Rotating-frame damping: D = xi/2 [(eps_v_dot + Omega eps_w)^2 + (eps_w_dot - Omega eps_v)^2]
  // for every strain pair (curvature and shear), so dD/dq_dot = xi K q_dot + Omega K_rd q with
  // K_rd = xi [[0, K_lat], [-K_lat, 0]] in planar DOFs (Eq. 2.26, A.5).
  const Mat4 krd = s.structural_damping_s * stiff_v;
  internal::AddPlanarBlock<Scalar>(krd, vp, wp, &out.rotating_damping);
  internal::AddPlanarBlock<Scalar>(Mat4(-krd), wp, vp, &out.rotating_damping);
  // Axial torque.
  if (options.torque_form == TorqueStiffnessForm::kSymmetric) {
    // V_T = T/2 d_v^T Q d_w with Q = int (N''^T N' - N'^T N''), skew: K_T = 1/2 [[0, Q], [-Q, 0]].
    internal::AddPlanarBlock<Scalar>(Mat4(q_skew / Scalar(2)), vp, wp, &out.axial_torque);
    internal::AddPlanarBlock<Scalar>(Mat4(-q_skew / Scalar(2)), wp, vp, &out.axial_torque);
  } else {
    // -dW = T int (dv' w'' - dw' v'')... as written: K_T = [[0, -P], [P, 0]].
    internal::AddPlanarBlock<Scalar>(Mat4(-pv.p_torque), vp, wp, &out.axial_torque);
    internal::AddPlanarBlock<Scalar>(pv.p_torque, wp, vp, &out.axial_torque);
  }

  // Axial rod and torsion: linear interpolation, exact integrals.
  const int u1 = 0, u2 = 6, f1 = 3, f2 = 9;
  const Scalar ka = E * A / L, ma = rho * A * L / Scalar(6);
  const Scalar J_cs = s.torsion_constant_m4 > Scalar(0) ? s.torsion_constant_m4 : J;
  const Scalar kt = G * J_cs / L, mt = rho * J * L / Scalar(6);
  out.stiffness(u1, u1) += ka;
  out.stiffness(u2, u2) += ka;
  out.stiffness(u1, u2) -= ka;
  out.stiffness(u2, u1) -= ka;
  out.mass(u1, u1) += Scalar(2) * ma;
  out.mass(u2, u2) += Scalar(2) * ma;
  out.mass(u1, u2) += ma;
  out.mass(u2, u1) += ma;
  out.stiffness(f1, f1) += kt;
  out.stiffness(f2, f2) += kt;
  out.stiffness(f1, f2) -= kt;
  out.stiffness(f2, f1) -= kt;
  out.mass(f1, f1) += Scalar(2) * mt;
  out.mass(f2, f2) += Scalar(2) * mt;
  out.mass(f1, f2) += mt;
  out.mass(f2, f1) += mt;

  out.structural_damping = s.structural_damping_s * out.stiffness;
  return out;
}

}  // namespace design::model
