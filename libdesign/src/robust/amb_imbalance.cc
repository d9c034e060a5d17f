#include "design/robust/amb_imbalance.h"

#include <cmath>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::robust {
namespace {
using units::kPi;
}  // namespace

bool ReferenceImbalance::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(midspan_eccentricity_m >= 0 && std::isfinite(midspan_eccentricity_m))) {
    return fail("midspan_eccentricity_m must be >= 0 and finite");
  }
  for (std::size_t i = 0; i < segment_phases_rad.size(); ++i) {
    if (!std::isfinite(segment_phases_rad[i])) {
      return fail("segment_phases_rad[" + std::to_string(i) + "] must be finite");
    }
  }
  return true;
}

double MidspanEccentricityForBalanceGrade(double grade_mm_s, double speed_rad_s) {
  DESIGN_THROW_UNLESS(
      grade_mm_s >= 0 && std::isfinite(grade_mm_s) && speed_rad_s > 0 && std::isfinite(speed_rad_s),
      "MidspanEccentricityForBalanceGrade: need G >= 0 and Omega > 0");
  return 0.5 * kPi * analysis::PermissibleEccentricityM(grade_mm_s, speed_rad_s);
}

double BalanceGradeOfMidspanEccentricity(double e_cc, double speed_rad_s) {
  DESIGN_THROW_UNLESS(
      e_cc >= 0 && std::isfinite(e_cc) && speed_rad_s > 0 && std::isfinite(speed_rad_s),
      "BalanceGradeOfMidspanEccentricity: need e_cc >= 0 and Omega > 0");
  return 2.0 / kPi * e_cc * speed_rad_s * 1e3;
}

analysis::SynchronousExcitation ReferenceExcitation(const model::RotorModel& fe,
                                                    const ReferenceImbalance& imbalance) {
  std::string error;
  DESIGN_THROW_UNLESS(imbalance.IsValid(&error), "ReferenceImbalance." + error);
  analysis::SynchronousExcitation e;
  e.integration = analysis::EccentricityIntegration::kConsistent;
  std::size_t rotating = 0;
  for (std::size_t s = 0; s < fe.segments().size(); ++s) {
    if (!fe.segments()[s].rotating) continue;
    analysis::EccentricityDistribution d;
    d.segment = static_cast<int>(s);
    d.shape = analysis::DistributionShape::kFirstOrderSine;
    d.eccentricity_m = imbalance.midspan_eccentricity_m;
    if (!imbalance.segment_phases_rad.empty() && rotating < imbalance.segment_phases_rad.size()) {
      d.phase_rad = imbalance.segment_phases_rad[rotating];
    }
    e.eccentricity.push_back(d);
    ++rotating;
  }
  DESIGN_THROW_UNLESS(
      imbalance.segment_phases_rad.empty() || imbalance.segment_phases_rad.size() == rotating,
      "ReferenceImbalance.segment_phases_rad: " +
          std::to_string(imbalance.segment_phases_rad.size()) + " phases for " +
          std::to_string(rotating) + " rotating segments");
  return e;
}

Eigen::VectorXcd ModalSynchronousForce(const NcvAmbDriveline& driveline,
                                       const analysis::SynchronousExcitation& excitation,
                                       double speed_rad_s) {
  DESIGN_THROW_UNLESS(excitation.runouts.empty(),
                      "ModalSynchronousForce: sensor runouts are measurement disturbances, not "
                      "forces; remove them from the excitation");
  const Eigen::VectorXcd f =
      analysis::SynchronousForce(driveline.fe_model(), excitation, speed_rad_s);
  return driveline.basis().transpose().cast<std::complex<double>>() * f;
}

control::SynchronousSweepResult EvaluateAmbImbalance(
    const NcvAmbDriveline& driveline, const control::AmbFeedback& feedback,
    const analysis::SynchronousExcitation& excitation,
    const control::SynchronousSweepOptions& options) {
  // The unbalance and eccentricity forces scale with Ω², the bow force does not: both parts once.
  analysis::SynchronousExcitation masses = excitation, bows;
  masses.bows.clear();
  bows.bows = excitation.bows;
  const Eigen::VectorXcd unit = ModalSynchronousForce(driveline, masses, 1.0);
  const Eigen::VectorXcd bow = bows.bows.empty() ? Eigen::VectorXcd::Zero(unit.size()).eval()
                                                 : ModalSynchronousForce(driveline, bows, 0.0);
  return control::SynchronousSweep(
      [&](double w) { return driveline.NominalPlant(w); }, feedback,
      [&](double w) -> Eigen::VectorXcd { return (w * w) * unit + bow; }, options);
}

control::FrequencyPlacementResult EvaluateFrequencyPlacement(
    const NcvAmbDriveline& driveline, const control::AmbFeedback& feedback,
    const control::FrequencyPlacementOptions& options) {
  return control::EvaluateFrequencyPlacement([&](double w) { return driveline.NominalPlant(w); },
                                             feedback, options);
}

}  // namespace design::robust
