#pragma once
// Degree-of-freedom conventions of every structural node in design::model.
//
// Axes are right-handed: x along the shaft axis (positive from the drive end towards the tail),
// y and z lateral. The shaft spins at +Omega about +x, so *forward* whirl is the lateral motion
// that turns from +y towards +z. Every node carries six DOFs in this order:
//
//   0 u      axial translation along x                      [m]
//   1 v      lateral translation along y                    [m]
//   2 w      lateral translation along z                    [m]
//   3 phi    rotation about x (torsion)                     [rad]
//   4 th_y   rotation about y                               [rad]
//   5 th_z   rotation about z                               [rad]
//
// With small rotations of a cross-section in bending without shear, th_z = dv/dx and
// th_y = -dw/dx (right-hand rule). The thesis (Eq. 2.48) uses the same quantities.

#include <array>

namespace design::model {

/// The six nodal degrees of freedom, in storage order (see the header comment for signs).
enum class Dof : int {
  kAxial = 0,      ///< u, translation along x [m]
  kLateralY = 1,   ///< v, translation along y [m]
  kLateralZ = 2,   ///< w, translation along z [m]
  kTorsion = 3,    ///< phi, rotation about x [rad]
  kRotationY = 4,  ///< th_y, rotation about y [rad]; th_y = -dw/dx for a shear-free beam
  kRotationZ = 5,  ///< th_z, rotation about z [rad]; th_z = +dv/dx for a shear-free beam
};

/// Number of DOFs per node.
inline constexpr int kDofsPerNode = 6;

/// Index of a DOF inside its node's block of six.
constexpr int DofOffset(Dof dof) { return static_cast<int>(dof); }

/// All six DOFs, in storage order (handy for clamping a node).
inline constexpr std::array<Dof, 6> kAllDofs = {Dof::kAxial,   Dof::kLateralY,  Dof::kLateralZ,
                                                Dof::kTorsion, Dof::kRotationY, Dof::kRotationZ};

}  // namespace design::model
