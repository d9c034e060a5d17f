#pragma once
// Synchronous (1x running speed) excitation beyond point unbalances, each kept distinct
// because each enters the equations differently:
//
//  - mass eccentricity e(x) of a segment (the centre of mass off the elastic centre line):
//    a centrifugal force per length rho A e(x) Omega^2, rotating with the shaft. Distributions:
//    uniform, or the first-order sinusoidal bend of thesis Eq. 4.5,
//    f_imb(x) = m_s e_cc Omega^2 sin(pi s / L_i) (s from the segment start, e_cc at mid-span),
//    each segment with its own phase. Turned into forces either consistently
//    (int N^T rho A e(x) dx, see design/model/static_load.h) or lumped into point unbalances at
//    the nodes (tributary halves of each element's int rho A e dx);
//  - shaft bow (thesis Eq. 2.42; Nicholas, Gunter & Allaire 1976): the unstressed centre line of
//    a segment is bent by r_bow(x), rotating with the shaft. The elastic force depends on the
//    deflection from the bow, K_s (q - q_bow), so the bow acts as the synchronous force
//    K_s q_bow of constant magnitude, where K_s is the elastic stiffness of the bowed shaft
//    elements only (bearings, couplings and foundation act on the absolute displacement q).
//    The rotating-frame damping does not see a bow (it is stationary in the rotating frame),
//    so no damping force enters. At low speed the response tends to the bow, unlike the
//    unbalance response, which tends to zero;
//  - sensor runout (electrical and mechanical runout of the probe track): an additive
//    disturbance on the measured displacement, y_measured = y + r, not a force;
//  - imbalance magnitudes as an ISO 21940-11 balance grade G (e_per Omega = G) or in g mm.
//
// All are forward synchronous phasors with the convention of design/analysis/unbalance.h:
// q = Re(Q e^{i Omega t}), a radial quantity of size a at angle alpha (from +y towards +z at
// t = 0) has V = a e^{i alpha} and W = -i V.
//
// Not modelled: the couple unbalance of a bent, rotating mass distribution (tilted principal
// axes, (I_d - I_p) e'(x) Omega^2), second-order in e for slender shafts.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "design/analysis/unbalance.h"

namespace design::analysis {

/// 1 g mm in kg m.
inline constexpr double kGramMillimetre = 1e-6;

/// ISO 21940-11 permissible residual unbalance of a rigid rotor of mass `rotor_mass_kg` of
/// balance grade G = e_per Omega [mm/s] at the maximum service speed [rad/s]:
/// U_per = G m / Omega, in kg m (1000 G m / Omega in g mm with G in mm/s, m in kg).
double PermissibleResidualUnbalanceKgM(double balance_grade_mm_s, double rotor_mass_kg,
                                       double max_service_speed_rad_s);

/// ISO 21940-11 permissible specific unbalance (mass eccentricity) e_per = G / Omega [m].
double PermissibleEccentricityM(double balance_grade_mm_s, double max_service_speed_rad_s);

/// The balance grade G [mm/s] that an unbalance U [kg m] of a rotor of mass m [kg] at speed
/// Omega [rad/s] corresponds to: G = U Omega / m.
double BalanceGradeMmS(double unbalance_kg_m, double rotor_mass_kg, double speed_rad_s);

/// Shape of an eccentricity (or bow) distribution along a segment.
enum class DistributionShape {
  kUniform,         ///< e(x) = e (a parallel offset of the mass centre line)
  kFirstOrderSine,  ///< e(x) = e sin(pi s / L), s from the segment start, e at mid-span (Eq. 4.5)
};

/// Mass eccentricity distribution over one (rotating) segment.
struct EccentricityDistribution {
  int segment{0};                                               ///< which segment
  DistributionShape shape{DistributionShape::kFirstOrderSine};  ///< see DistributionShape
  double eccentricity_m{0.0};  ///< uniform value or mid-span value e_cc (Eq. 4.5) [m], >= 0
  double phase_rad{0.0};       ///< direction of the offset, from +y towards +z at t = 0 [rad]
};

/// Initial bow of a (rotating) segment: r_bow(s) = amplitude sin(pi s / L) at `phase_rad`.
struct ShaftBow {
  int segment{0};           ///< which segment
  double amplitude_m{0.0};  ///< mid-span bow [m], >= 0
  double phase_rad{0.0};    ///< direction of the bow, from +y towards +z at t = 0 [rad]
};

/// Synchronous runout of a displacement sensor track at a station (a measurement disturbance).
struct SensorRunout {
  model::Station at;        ///< the sensor station
  double amplitude_m{0.0};  ///< runout radius [m], >= 0
  double phase_rad{0.0};    ///< angle from +y towards +z at t = 0 [rad]
};

/// How distributed eccentricity becomes forces.
enum class EccentricityIntegration {
  kConsistent,  ///< int N^T rho A e(x) dx Omega^2 per element (6-point Gauss, default)
  kLumped,      ///< point unbalances at the nodes, tributary halves of int rho A e dx
};

/// Everything synchronous acting on (or read from) the rotor.
struct SynchronousExcitation {
  std::vector<PointUnbalance> point_unbalances;        ///< discrete unbalances
  std::vector<EccentricityDistribution> eccentricity;  ///< distributed mass eccentricity
  EccentricityIntegration integration{EccentricityIntegration::kConsistent};  ///< see enum
  std::vector<ShaftBow> bows;                                                 ///< initial bows
  std::vector<SensorRunout> runouts;  ///< sensor disturbances (outputs only)
};

/// Consistent synchronous force (reduced DOFs) of distributed eccentricities at a speed.
/// Throws InputError for a non-rotating segment or a negative eccentricity.
Eigen::VectorXcd DistributedUnbalanceForce(const model::RotorModel& model,
                                           const std::vector<EccentricityDistribution>& dists,
                                           double speed_rad_s);

/// The same distributions lumped into point unbalances at the nodes (speed-independent).
std::vector<PointUnbalance> LumpedPointUnbalances(
    const model::RotorModel& model, const std::vector<EccentricityDistribution>& dists);

/// Complex amplitude of the bow over the full DOFs (nodal v, w, th_y, th_z of the bent centre
/// line; at a node shared by two segments, the last one listed wins). For reports and plots.
Eigen::VectorXcd BowShapeFull(const model::RotorModel& model, const std::vector<ShaftBow>& bows);

/// The bow's synchronous force K_s q_bow in reduced DOFs (speed-independent magnitude): the sum
/// over the bowed segments' elements of the element elastic stiffness times the element's own
/// bow (nodal values and slopes of r_bow), so an angular kink at a joint between two bowed
/// segments is represented.
Eigen::VectorXcd BowForce(const model::RotorModel& model, const std::vector<ShaftBow>& bows);

/// Total synchronous force of an excitation at a speed (unbalances, eccentricity, bow).
Eigen::VectorXcd SynchronousForce(const model::RotorModel& model,
                                  const SynchronousExcitation& excitation, double speed_rad_s);

/// Synchronous response: physical displacement and what a sensor reads.
struct SynchronousResponseResult {
  Status status{Status::kFailure};
  std::string message;            ///< failure reason or summary
  Eigen::VectorXd speeds_rad_s;   ///< [rad/s]
  Eigen::MatrixXcd displacement;  ///< outputs x speeds, the centre line's motion [m, rad]
  /// outputs x speeds, displacement plus the runout of a sensor at the same station (lateral
  /// outputs only; equal to `displacement` elsewhere) [m, rad].
  Eigen::MatrixXcd measured;
};

/// Solves (K(Omega) - Omega^2 M + i Omega C(Omega)) Q = F(Omega) on a speed grid and observes
/// the outputs. Fails (status) if the dynamic stiffness is singular at a speed.
SynchronousResponseResult SynchronousResponse(const model::RotorModel& model,
                                              const SynchronousExcitation& excitation,
                                              const std::vector<ResponseOutput>& outputs,
                                              const Eigen::VectorXd& speeds_rad_s);

}  // namespace design::analysis
