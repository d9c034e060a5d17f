#include "design/material/damping.h"

#include <cmath>
#include <string>

#include "design/core/error.h"
#include "design/material/lamination.h"

namespace design::material {

WallLoadCase TubeBendingLoadCase(WallDeformation deformation) {
  WallLoadCase load;
  load.force_resultants_N_m = Eigen::Vector3d(1.0, 0.0, 0.0);
  load.deformation = deformation;
  return load;
}

WallLoadCase TubeTorsionLoadCase(WallDeformation deformation) {
  WallLoadCase load;
  load.force_resultants_N_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  load.deformation = deformation;
  return load;
}

LossFactorResult LaminateLossFactor(const Layup& layup, const WallLoadCase& load) {
  DESIGN_THROW_UNLESS(load.force_resultants_N_m.allFinite() && load.moment_resultants_N.allFinite(),
                      "load: resultants must be finite");
  DESIGN_THROW_UNLESS(
      load.force_resultants_N_m.norm() > 0.0 || load.moment_resultants_N.norm() > 0.0,
      "load: at least one force or moment resultant must be non-zero");
  const LaminateStiffness s = ComputeLaminateStiffness(layup);  // validates the layup

  Eigen::Vector3d eps0;
  Eigen::Vector3d kappa = Eigen::Vector3d::Zero();
  if (load.deformation == WallDeformation::kMembrane) {
    eps0 = s.A.llt().solve(load.force_resultants_N_m);
  } else {
    Eigen::Matrix<double, 6, 1> resultants;
    resultants << load.force_resultants_N_m, load.moment_resultants_N;
    const Eigen::Matrix<double, 6, 1> deformation = s.Abd().llt().solve(resultants);
    eps0 = deformation.head<3>();
    kappa = deformation.tail<3>();
  }

  // The energy densities are quadratic in z within a ply, so two-point Gauss–Legendre
  // integration over each ply is exact.
  const double gauss = 1.0 / std::sqrt(3.0);
  double u1 = 0.0, u2 = 0.0, u12 = 0.0, dissipated = 0.0;
  double z_lo = -0.5 * s.thickness_m;
  for (const Ply& ply : layup.plies) {
    const double half = 0.5 * ply.thickness_m;
    const double mid = z_lo + half;
    const Eigen::Matrix3d t = StrainToPlyAxes(ply.angle_rad);
    const Eigen::Matrix3d q = ReducedStiffness(ply.material);
    double p1 = 0.0, p2 = 0.0, p12 = 0.0;
    for (double xi : {-gauss, gauss}) {
      const double z = mid + xi * half;
      const Eigen::Vector3d e = t * (eps0 + z * kappa);  // (ε1, ε2, γ12)
      const Eigen::Vector3d sigma = q * e;               // (σ1, σ2, τ12)
      // Weight of each Gauss point: half the ply thickness; the ½ of the energy density.
      p1 += 0.5 * sigma(0) * e(0) * half;
      p2 += 0.5 * sigma(1) * e(1) * half;
      p12 += 0.5 * sigma(2) * e(2) * half;
    }
    u1 += p1;
    u2 += p2;
    u12 += p12;
    dissipated += ply.material.longitudinal_loss_factor * p1 +
                  ply.material.transverse_loss_factor * p2 + ply.material.shear_loss_factor * p12;
    z_lo += ply.thickness_m;
  }
  const double total = u1 + u2 + u12;
  DESIGN_DEMAND(total > 0.0);  // positive-definite ABD and a non-zero load
  LossFactorResult r;
  r.loss_factor = dissipated / total;
  r.longitudinal_energy_fraction = u1 / total;
  r.transverse_energy_fraction = u2 / total;
  r.shear_energy_fraction = u12 / total;
  return r;
}

double StiffnessProportionalDamping(double loss_factor, double circular_frequency_rad_s) {
  DESIGN_THROW_UNLESS(std::isfinite(circular_frequency_rad_s) && circular_frequency_rad_s > 0.0,
                      "circular_frequency_rad_s must be positive");
  DESIGN_THROW_UNLESS(std::isfinite(loss_factor) && loss_factor >= 0.0,
                      "loss_factor must be non-negative");
  return loss_factor / circular_frequency_rad_s;
}

}  // namespace design::material
