#pragma once
// AMB current and force demand of an AMB–NCV driveline at a reference imbalance: the nominal
// (zero torque and misalignment, LTI) closed loop of NcvAmbDriveline::NominalPlant(Ω) under a
// feedback, driven at every running speed Ω of a sweep by the synchronous imbalance force, gives
// the steady control current and force amplitude of every AMB axis; their peaks over the speeds
// are compared with the AMB's limits (control/synchronous_response.h, amb.h).
//
// The reference imbalance is the thesis's (Eq. 4.5): a first-order sinusoidal bend (run-out) of
// every rotating shaft segment, mass eccentricity e(s) = e_cc sin(π s / L) with e_cc at mid-span
// (2e-4 m, "a typical value for aluminium helicopter driveshafts", Darlow et al. 1990), turned into
// consistent nodal forces (analysis::DistributedUnbalanceForce) and projected on the modal basis
// (Φᵀ F). A balance grade G (ISO 21940-11) maps onto the same distribution by giving each segment
// the permissible residual unbalance of its own mass: ∫ ρA e_cc sin(πs/L) ds = (2/π) m e_cc =
// G m / Ω_service, so e_cc = (π/2) G / Ω_service, the same for every segment.
//
// Excluded, and why: sensor runout (a measurement disturbance, not a force; analysis::
// SensorRunout) is rejected here; the NCV 2Ω terms (zero at zero misalignment) and the
// imbalance of the AMB rotors themselves are not in the nominal loop.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "design/analysis/synchronous_excitation.h"
#include "design/control/frequency_placement.h"
#include "design/control/synchronous_response.h"
#include "design/robust/ncv_amb_driveline.h"

namespace design::robust {

/// The thesis's reference imbalance (Eq. 4.5) on every rotating segment of a driveline.
struct ReferenceImbalance {
  /// Mid-span mass eccentricity e_cc of the first-order sine distribution [m], ≥ 0 (thesis Ch. 4:
  /// 2e-4 m).
  double midspan_eccentricity_m{2e-4};
  /// Direction of each rotating segment's eccentricity at t = 0, from +y towards +z [rad], in
  /// the order of the FE model's rotating segments; empty: all 0 (every segment bent the same
  /// way; the thesis does not give the phases).
  std::vector<double> segment_phases_rad{};

  /// Checks the numbers; names the bad field.
  bool IsValid(std::string* error) const;
};

/// e_cc of the Eq. 4.5 distribution whose segment carries the ISO 21940-11 permissible residual
/// unbalance of its own mass at balance grade G [mm/s] and maximum service speed Ω [rad/s]:
/// e_cc = (π/2) G / Ω [m]. (ISO 21940-11: U_per = G m / Ω; the sine's mean is 2/π of its peak.)
double MidspanEccentricityForBalanceGrade(double balance_grade_mm_s, double service_speed_rad_s);

/// The inverse: the balance grade [mm/s] that e_cc [m] corresponds to at Ω [rad/s],
/// G = (2/π) e_cc Ω (the thesis's 2e-4 m at 5000 RPM: G ≈ 67 mm/s).
double BalanceGradeOfMidspanEccentricity(double midspan_eccentricity_m, double service_speed_rad_s);

/// The reference imbalance as an excitation of `fe_model` (one EccentricityDistribution of shape
/// kFirstOrderSine per rotating segment, consistent integration). Throws InputError if the
/// imbalance is invalid or the phases do not match the rotating segments.
analysis::SynchronousExcitation ReferenceExcitation(const model::RotorModel& fe_model,
                                                    const ReferenceImbalance& imbalance);

/// The synchronous force of `excitation` on the driveline's FE model at speed Ω, in the
/// driveline's modal coordinates: Φᵀ analysis::SynchronousForce(fe_model, excitation, Ω).
/// Throws InputError if the excitation has sensor runouts (not a force).
Eigen::VectorXcd ModalSynchronousForce(const NcvAmbDriveline& driveline,
                                       const analysis::SynchronousExcitation& excitation,
                                       double speed_rad_s);

/// The AMB current and force demand of `feedback` on the nominal driveline (NominalPlant) over
/// the sweep of `options` under `excitation` (control::SynchronousSweep with the modal force).
/// The ratios use each AMB's MaxControlCurrent and peak_force_N.
control::SynchronousSweepResult EvaluateAmbImbalance(
    const NcvAmbDriveline& driveline, const control::AmbFeedback& feedback,
    const analysis::SynchronousExcitation& excitation,
    const control::SynchronousSweepOptions& options);

/// The frequency placement (control/frequency_placement.h) of the nominal closed loop of
/// `driveline` under `feedback` over the operating band of `options`.
control::FrequencyPlacementResult EvaluateFrequencyPlacement(
    const NcvAmbDriveline& driveline, const control::AmbFeedback& feedback,
    const control::FrequencyPlacementOptions& options);

}  // namespace design::robust
