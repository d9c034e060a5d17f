#pragma once
// Exact kinematics of a chain of NCV couplings (U-joints, or the kinematically equivalent
// 4-bolt disk couplings), thesis Ch. 2.3–2.4, Eq. 2.1–2.14, Fig. 2.3–2.6.
//
// Chain: input shaft 0 → joint 0 (A) → shaft 1 → joint 1 (B) → … → joint N−1 → shaft N → load.
// The input is driven at the angle θ = Ω0 t. Sign conventions, frames and the reference of the
// phase ψ are drawn in docs/ncv-conventions.md; in short:
//  - n = [n1 n2 n3] inertial, n1 along the nominal driveline axis; shaft 0's static frame is n.
//  - joint P's static misalignment (θv, θw) = (δ3, δ2), (ξ3, ξ2), (γ3, γ2) for A, B, C: the
//    output shaft's static axis is the input shaft's static axis tilted towards its m2 by θv
//    (n1–n2 plane, a right-handed rotation about m3) and towards its m3 by θw (n1–n3 plane,
//    a rotation about m2 by −θw); exactly: static_{P+1} = static_P · Tilt(θv, θw).
//  - elastic slopes v' = dv/dx, w' = dw/dx of a shaft end are measured in that shaft's static
//    frame (v along m2, w along m3); the section frame is static · Tilt(v', w') · Spin(angle).
//  - joint P: the input cross-arm lies at α_in = φ_in + ψ_P from m2 of the input section frame
//    (φ_in = the input shaft's spin angle at the joint); the output cross-arm is ⊥ the input
//    cross-arm and ⊥ the output shaft axis; the output yoke's reference direction b2 = b3 × b1
//    (b3 the output cross-arm, b1 the output axis) lies at α_out = φ_out + ψ_P from m2 of the
//    output section frame. The same ψ_P on both sides makes an aligned joint transmit
//    φ_out = φ_in (Eq. 2.5–2.6). For a pure bend β in the n1–n2 plane this gives
//    tan α_out = tan α_in / cos β; in the n1–n3 plane tan α_out = cos β · tan α_in.
//  - twist τ_s of shaft s: spin angle at its downstream end minus spin angle at its upstream
//    end (τ_0: input yoke of A relative to the drive; τ_N: load relative to the last output
//    yoke; intermediate τ_i are the elastic windups of Eq. 2.14, φ̂_B, φ̂_C).

#include <string>
#include <vector>

#include "design/coupling/rotation.h"

namespace design::coupling {

/// One NCV coupling (U-joint or 4-bolt disk coupling) in the chain.
struct NcvJoint {
  /// θv: static misalignment in the n1–n2 plane (δ3, ξ3, γ3 of Eq. 2.9), rad; positive tilts
  /// the output shaft axis from the input shaft axis towards the input shaft's m2.
  double misalignment_v_rad{0.0};
  /// θw: static misalignment in the n1–n3 plane (δ2, ξ2, γ2 of Eq. 2.9), rad; positive tilts
  /// the output shaft axis towards the input shaft's m3.
  double misalignment_w_rad{0.0};
  /// ψ: phase angle of the joint's yokes (rad), measured in both adjacent shafts' section
  /// frames from m2 (input side: to the input cross-arm; output side: to b3 × b1).
  double phase_rad{0.0};
};

/// A chain of NCV joints from the driven input shaft to the load (joints in order A, B, C…).
struct NcvChain {
  /// The joints in order from the input. At least one.
  std::vector<NcvJoint> joints;

  /// Number of joints N.
  int num_joints() const { return static_cast<int>(joints.size()); }
  /// Number of shafts N + 1 (input, intermediates, output).
  int num_shafts() const { return num_joints() + 1; }
  /// Number of generalised coupling coordinates, 5N + 1 (see CouplingCoordinateIndex).
  int num_coordinates() const { return 5 * num_joints() + 1; }

  /// True if the chain is usable; otherwise names the bad field in *error. Requires at least
  /// one joint, finite angles and a total static bend below 80° per joint.
  bool IsValid(std::string* error) const;
};

/// Which shaft end of a joint a slope belongs to.
enum class JointSide {
  kInput,   ///< the end of the shaft upstream of the joint
  kOutput,  ///< the end of the shaft downstream of the joint
};

/// Which lateral plane a slope lies in.
enum class SlopePlane {
  kV,  ///< v' = dv/dx, v along m2 (n1–n2 plane)
  kW,  ///< w' = dw/dx, w along m3 (n1–n3 plane)
};

/// Index of shaft s's twist τ_s in the coupling coordinate vector (s = 0 … N).
///
/// The coupling coordinates q_c (size 5N + 1) are ordered along the chain:
///   [τ_0, v'_in,A, w'_in,A, v'_out,A, w'_out,A, τ_1, v'_in,B, …, τ_{N−1}, …, w'_out,N−1, τ_N].
/// A model maps into them with a matrix: q_c = S q (FE DOFs) or q_c = S Φ η (modal).
inline int TwistIndex(int shaft) { return 5 * shaft; }

/// Index of the slope of joint `joint` (0 = A) on `side` in `plane` in the coupling coordinates.
inline int SlopeIndex(int joint, JointSide side, SlopePlane plane) {
  return 5 * joint + 1 + (side == JointSide::kOutput ? 2 : 0) + (plane == SlopePlane::kW ? 1 : 0);
}

/// Sets the joints' static misalignments from overall driveline misalignments θv, θw and the
/// influence coefficients of Eq. 2.9 (Table 4.3): joint P gets (c_v[P] θv, c_w[P] θw).
/// Throws InputError if the coefficient lists do not have one entry per joint.
void SetMisalignmentFromInfluenceCoefficients(double overall_v_rad, double overall_w_rad,
                                              const std::vector<double>& c_v,
                                              const std::vector<double>& c_w, NcvChain* chain);

/// Static frames of the N + 1 shafts: static_0 = I, static_{P+1} = static_P · Tilt(θv_P, θw_P).
std::vector<Mat3<double>> StaticShaftFrames(const NcvChain& chain);

/// Exact single-joint law: the output yoke angle minus the input yoke angle, α_out − α_in
/// (rad, in (−π/2, π/2) for bends below 90°), given the input and output section frames
/// before spin and the input yoke angle α_in = φ_in + ψ.
///
/// The output yoke reference b2 is the input cross-arm a2 = input·Spin(α_in)·e2 projected on
/// the output section plane (b3 ⊥ a2 and ⊥ b1 puts b2 in the plane of a2 and b1), so with
/// u = outputᵀ a2: tan α_out = u3 / u2. Returned as atan2 relative to α_in, which is smooth.
template <typename T>
T JointAngleIncrement(const Mat3<T>& input_frame, const Mat3<T>& output_frame,
                      const T& input_yoke_angle) {
  using std::atan2;
  using std::cos;
  using std::sin;
  const T c = cos(input_yoke_angle);
  const T s = sin(input_yoke_angle);
  // a2 = input · (0, c, s)
  T a[3];
  for (int i = 0; i < 3; ++i) a[i] = input_frame(i, 1) * c + input_frame(i, 2) * s;
  // u2, u3 = components of a2 along the output frame's m2, m3.
  T u2 = output_frame(0, 1) * a[0];
  u2 = u2 + output_frame(1, 1) * a[1];
  u2 = u2 + output_frame(2, 1) * a[2];
  T u3 = output_frame(0, 2) * a[0];
  u3 = u3 + output_frame(1, 2) * a[1];
  u3 = u3 + output_frame(2, 2) * a[2];
  // Angle of (u2, u3) relative to the direction α_in: rotate (u2, u3) by −α_in.
  return atan2(u3 * c - u2 * s, u2 * c + u3 * s);
}

/// The spin angles along the chain for one input angle.
template <typename T>
struct NcvChainAngles {
  /// Spin angle of shaft P at joint P (the input yoke angle less ψ_P), rad; one per joint.
  std::vector<T> input_yoke_angle;
  /// Spin angle of shaft P+1 at joint P (the output yoke angle less ψ_P), rad; one per joint.
  std::vector<T> output_yoke_angle;
  /// Load (output shaft) angle φ_L, rad.
  T load_angle{};
  /// f = φ_L − θ, accumulated from the increments (no cancellation against θ), rad.
  T load_angle_deviation{};
};

/// Exact chain kinematics (successive application of the single-joint law, Eq. 2.1–2.4, 2.7):
/// spin angles of every yoke and of the load for the input angle θ and coupling coordinates q
/// (size chain.num_coordinates(), layout of TwistIndex / SlopeIndex). `static_frames` are
/// StaticShaftFrames(chain) (passed in so repeated calls do not recompute them).
template <typename T>
NcvChainAngles<T> ComputeChainAngles(const NcvChain& chain,
                                     const std::vector<Mat3<double>>& static_frames,
                                     const T& input_angle, const std::vector<T>& q) {
  const int n_joints = chain.num_joints();
  NcvChainAngles<T> out;
  out.input_yoke_angle.resize(static_cast<std::size_t>(n_joints));
  out.output_yoke_angle.resize(static_cast<std::size_t>(n_joints));
  auto at = [&q](int i) -> const T& { return q[static_cast<std::size_t>(i)]; };
  T deviation = at(TwistIndex(0));
  T angle = input_angle + deviation;
  for (int p = 0; p < n_joints; ++p) {
    const NcvJoint& joint = chain.joints[static_cast<std::size_t>(p)];
    const Mat3<T> input_frame = Mat3<T>::From(static_frames[static_cast<std::size_t>(p)]) *
                                Tilt(at(SlopeIndex(p, JointSide::kInput, SlopePlane::kV)),
                                     at(SlopeIndex(p, JointSide::kInput, SlopePlane::kW)));
    const Mat3<T> output_frame = Mat3<T>::From(static_frames[static_cast<std::size_t>(p + 1)]) *
                                 Tilt(at(SlopeIndex(p, JointSide::kOutput, SlopePlane::kV)),
                                      at(SlopeIndex(p, JointSide::kOutput, SlopePlane::kW)));
    out.input_yoke_angle[static_cast<std::size_t>(p)] = angle;
    const T increment = JointAngleIncrement(input_frame, output_frame, angle + joint.phase_rad);
    deviation = deviation + increment;
    out.output_yoke_angle[static_cast<std::size_t>(p)] = input_angle + deviation;
    deviation = deviation + at(TwistIndex(p + 1));
    angle = input_angle + deviation;
  }
  out.load_angle = angle;
  out.load_angle_deviation = deviation;
  return out;
}

/// f(θ, q) = φ_L − θ: the load angle's deviation from the input angle (rad), exact.
template <typename T>
T LoadAngleDeviation(const NcvChain& chain, const std::vector<Mat3<double>>& static_frames,
                     const T& input_angle, const std::vector<T>& q) {
  return ComputeChainAngles(chain, static_frames, input_angle, q).load_angle_deviation;
}

}  // namespace design::coupling
