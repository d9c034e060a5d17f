#pragma once
// Two-node beam-rod-torsion shaft element, 6 DOF per node (design/model/dof.h), thesis Ch. 2.7
// and Appendix A (Eq. A.1-A.7), with the Euler-Bernoulli, Rayleigh and Timoshenko theories
// written once: every matrix is the exact Gauss quadrature of an energy, kinetic-energy or
// dissipation integrand over the element, interpolated with the static (shear-exact) Timoshenko
// shape functions of Przemieniecki / Nelson (1980),
//
//   v(x) = N(x) d_v,   psi_v(x) = Psi(x) d_v,   d_v = [v1, th_z1, v2, th_z2],
//   w(x) = N(x) d_w,   psi_w(x) = Psi(x) d_w,   d_w = [w1, -th_y1, w2, -th_y2],
//
// where psi is the section rotation in the plane (psi_v = th_z, psi_w = -th_y) and the shear
// parameter Phi = 12 E I / (kappa G A L^2) is zero for Euler-Bernoulli and Rayleigh (then
// Psi = N' and N is the cubic Hermite basis). Per unit length, with the section of
// design/model/beam_section.h:
//
//   kinetic      T = 1/2 rho A (v_dot^2 + w_dot^2) + 1/2 rho I (psi_v_dot^2 + psi_w_dot^2)
//                    + 1/2 rho J (Omega^2 - 2 Omega th_z_dot th_y) + 1/2 rho A u_dot^2
//                    + 1/2 rho J phi_dot^2                                      (A.1, A.2)
//   strain       V = 1/2 E I (psi_v'^2 + psi_w'^2) + 1/2 kappa G A (gamma_v^2 + gamma_w^2)
//                    + 1/2 E A u'^2 + 1/2 G J phi'^2,  gamma = v' - psi           (A.4)
//   dissipation  D = xi/2 [rotating-frame strain rates]^2, which in fixed coordinates gives
//                    C_s = xi K (A.3) and K_rd = Omega xi (K_vw - K_wv) (A.5, Eq. 2.26)
//   axial load   V_P = 1/2 P (v'^2 + w'^2), P > 0 in tension                  (A.6, Eq. 2.45)
//   axial torque V_T = 1/2 T (v'' w' - w'' v')                                  (A.7, Eq. 2.46)
//
// The equations of motion of the assembled rotor read
//   M q'' + (C + xi K + Omega G) q' + (K + P K_P + T K_T + Omega K_rd) q = f.
//
// The axial-torque matrix is the Zorzi & Nelson (1980) "axial torque" matrix in its
// follower-free symmetric form: the quadratic form of V_T. Forms obtained by integrating the
// virtual work of Eq. 2.46 by parts differ from it only by skew terms on the end slopes of a
// shaft (they cancel at every interior node), i.e. by the kind of end moment (axial,
// semi-tangential, U-joint secondary couple). Those end effects belong to the coupling models,
// so no follower matrix is added here (see TorqueStiffnessForm for the alternative).

#include <Eigen/Core>
#include <string>

#include "design/model/dof.h"

namespace design::model {

/// Which beam theory the lateral matrices follow.
enum class BeamTheory {
  /// No rotary inertia, no shear. The section's rotational kinetic energy is dropped entirely,
  /// including the distributed gyroscopic term.
  kEulerBernoulli,
  /// Rotary inertia and gyroscopics, no shear: the thesis's element (reproduce its results).
  kRayleigh,
  /// Rotary inertia, gyroscopics and shear deformation with the section's shear coefficient.
  kTimoshenko,
};

/// How the axial-torque stiffness (Eq. A.7) is formed.
enum class TorqueStiffnessForm {
  /// Symmetric quadratic form of V_T = T/2 (v''w' - w''v') (default; follower-free).
  kSymmetric,
  /// The virtual work -T (dv' w'' - dw' v'') integrated as written (non-symmetric). Differs
  /// from kSymmetric only by skew end-slope terms at the ends of each shaft.
  kVirtualWork,
};

/// Material and cross-section of a uniform element, as plain numbers (SI). The scalar type is a
/// template parameter so that derivatives with respect to section properties can be taken with
/// an automatic-differentiation scalar. design::section / design::material fill this in.
template <typename Scalar>
struct BeamSectionT {
  Scalar youngs_modulus_Pa{0};  ///< E [Pa]
  Scalar shear_modulus_Pa{0};   ///< G [Pa]
  Scalar density_kg_m3{0};      ///< rho [kg/m^3]
  Scalar area_m2{0};            ///< A [m^2]
  /// I, second moment of area about a diameter [m^4]. With `area_moment_y_m4` set, this is
  /// I_z only: bending in the x-y plane (displacement v; thesis I_f3 of Eq. A.8, A.10).
  Scalar area_moment_m4{0};
  Scalar polar_moment_m4{0};  ///< J, polar second moment (torsional inertia rho J) [m^4]
  /// I_y, second moment about y: bending in the x-z plane (displacement w; thesis I_f2 of
  /// Eq. A.8, A.10) [m^4]. 0 means axisymmetric (= area_moment_m4). Only a non-rotating segment
  /// (a foundation beam) may have I_y != I_z: a spinning asymmetric shaft is time-periodic in
  /// the fixed frame and is not modelled here.
  Scalar area_moment_y_m4{0};
  /// Saint-Venant torsion constant J_cs of Eq. A.10 [m^4]; 0 means polar_moment_m4 (exact for
  /// a circular tube). A non-circular foundation section has J_cs < J.
  Scalar torsion_constant_m4{0};
  Scalar shear_coefficient{0};     ///< kappa, Timoshenko shear coefficient [-] (thin tube ~0.5)
  Scalar structural_damping_s{0};  ///< xi, material viscous damping coefficient, C_s = xi K [s]
};

/// The double-precision section used by the model builder.
using BeamSection = BeamSectionT<double>;

/// Checks a section for the given theory: E, rho, A, I, J > 0 (rho may be 0: massless shaft),
/// G > 0, kappa > 0 for Timoshenko, xi >= 0, I_y and J_cs >= 0. Names the bad field in `error`.
bool IsValid(const BeamSection& section, BeamTheory theory, std::string* error);

/// Options of the shaft element.
struct ShaftElementOptions {
  BeamTheory theory{BeamTheory::kTimoshenko};                        ///< lateral beam theory
  TorqueStiffnessForm torque_form{TorqueStiffnessForm::kSymmetric};  ///< see the enum
};

/// 12x12 element matrix in the node-major DOF order of design/model/dof.h.
template <typename Scalar>
using ElementMatrix = Eigen::Matrix<Scalar, 2 * kDofsPerNode, 2 * kDofsPerNode>;

/// The element matrices, each per unit of its multiplier so one element serves every operating
/// point: M q'' + (xi K + Omega G) q' + (K + P K_P + T K_T + Omega K_rd) q.
template <typename Scalar>
struct ShaftElementMatricesT {
  ElementMatrix<Scalar> mass;                ///< M, symmetric (A.1) [kg, kg m, kg m^2]
  ElementMatrix<Scalar> gyroscopic;          ///< G per unit spin speed, skew (A.2) [kg m^2]
  ElementMatrix<Scalar> stiffness;           ///< K, symmetric (A.4) [N/m, N, N m]
  ElementMatrix<Scalar> structural_damping;  ///< C_s = xi K, symmetric (A.3)
  ElementMatrix<Scalar> rotating_damping;    ///< K_rd per unit spin speed, skew (A.5)
  ElementMatrix<Scalar> axial_load;          ///< K_P per newton of tension, symmetric (A.6) [1/m]
  ElementMatrix<Scalar> axial_torque;        ///< K_T per N m of torque (A.7) [1/m]
};

/// Double-precision element matrices.
using ShaftElementMatrices = ShaftElementMatricesT<double>;

/// Element matrices of a uniform element of length `length_m` (thesis Appendix A, see the
/// header comment for the integrands). Exact: 4-point Gauss quadrature of polynomials of
/// degree <= 6. The torque matrix has the sign convention of a torque vector T e_x transmitted
/// through the element (positive along +x, the same sense as the spin).
template <typename Scalar>
ShaftElementMatricesT<Scalar> ComputeShaftElementMatrices(const BeamSectionT<Scalar>& section,
                                                          const Scalar& length_m,
                                                          const ShaftElementOptions& options);

}  // namespace design::model

#include "design/model/internal/shaft_element_impl.h"
