#include "design/robust/avc_box.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "design/core/error.h"
#include "design/robust/amb_imbalance.h"

namespace design::robust {

bool AvcBoxOptions::IsValid(std::string* error) const {
  std::string why;
  if (!harmonic.IsValid(&why)) {
    if (error) *error = "harmonic." + why;
    return false;
  }
  if (weights.empty()) {
    if (error) *error = "weights: at least one";
    return false;
  }
  for (const AvcWeights& w : weights) {
    if (!w.IsValid(&why)) {
      if (error) *error = "weights: " + why;
      return false;
    }
  }
  return true;
}

const char* ToString(AvcEstimate estimate) {
  return estimate == AvcEstimate::kNominalAtSpeed ? "nominal_at_speed" : "standstill_plant";
}

std::vector<HarmonicResponse> EstimateResponses(const NcvAmbDriveline& driveline,
                                                const control::AmbFeedback& feedback,
                                                const analysis::SynchronousExcitation& imbalance,
                                                const OperatingBox& box,
                                                const AvcBoxOptions& options,
                                                const parallel::Parallelism& parallelism) {
  const std::size_t ns = box.speeds_rad_s.size();
  for (double w : box.speeds_rad_s) {
    DESIGN_THROW_UNLESS(w > 0, "AVC estimate: every speed must be > 0");
  }
  // No torque, no misalignment: speed-independent kinematics, shared.
  const NcvDrivelineKinematics aligned = driveline.Kinematics(DrivelineOperatingPoint{});
  std::vector<HarmonicResponse> out(ns * box.temperature_deviations_K.size());
  parallel::ParallelForIndex(parallelism, out.size(), [&](std::size_t k, int) {
    const double speed = box.speeds_rad_s[k % ns];
    DrivelineOperatingPoint p;
    p.speed_rad_s = options.estimate == AvcEstimate::kNominalAtSpeed ? speed : 0.0;
    p.temperature_deviation_K = box.temperature_deviations_K[k / ns];
    DrivelinePeriodicPlant plant = driveline.Plant(p, aligned);
    plant.point.speed_rad_s = speed;  // the harmonics of the running speed
    out[k] = ComputeHarmonicResponse(
        plant, feedback, ModalSynchronousForce(driveline, imbalance, speed), options.harmonic);
  });
  return out;
}

std::size_t EstimateIndex(const OperatingBox& box, std::size_t index) {
  const std::size_t ns = box.speeds_rad_s.size();
  return index / (ns * box.torques_N_m.size() * box.misalignments_rad.size()) * ns + index % ns;
}

AvcBoxResult EvaluateAvcOverBox(const NcvAmbDriveline& driveline,
                                const OperatingBoxKinematics& kinematics,
                                const control::AmbFeedback& feedback,
                                const analysis::SynchronousExcitation& imbalance,
                                const AvcBoxOptions& options,
                                const parallel::Parallelism& parallelism) {
  std::string why;
  DESIGN_THROW_UNLESS(options.IsValid(&why), "AVC box options: " + why);
  const OperatingBox& box = kinematics.box;
  DESIGN_THROW_UNLESS(box.IsValid(&why), "AVC box: " + why);
  for (double w : box.speeds_rad_s) {
    DESIGN_THROW_UNLESS(w > 0, "AVC box: every speed must be > 0 (no harmonics at standstill)");
  }
  const std::vector<HarmonicResponse> nominal =
      EstimateResponses(driveline, feedback, imbalance, box, options, parallelism);
  std::vector<AvcPoint> points(box.size());
  parallel::ParallelForIndex(parallelism, box.size(), [&](std::size_t i, int) {
    points[i] = EvaluateAvcBoxPoint(driveline, kinematics, i, feedback, imbalance,
                                    nominal[EstimateIndex(box, i)], options);
  });
  return SummarizeAvc(std::move(points), options.weights.size());
}

AvcPoint EvaluateAvcBoxPoint(const NcvAmbDriveline& driveline,
                             const OperatingBoxKinematics& kinematics, std::size_t index,
                             const control::AmbFeedback& feedback,
                             const analysis::SynchronousExcitation& imbalance,
                             const HarmonicResponse& estimate, const AvcBoxOptions& options) {
  const OperatingBox& box = kinematics.box;
  DESIGN_THROW_UNLESS(index < box.size(), "AVC box point index out of range");
  const DrivelineOperatingPoint point = box.Point(index);
  const HarmonicResponse actual = ComputeHarmonicResponse(
      driveline.Plant(point, kinematics.cases[box.CaseOf(index)]), feedback,
      ModalSynchronousForce(driveline, imbalance, point.speed_rad_s), options.harmonic);
  return EvaluateAvcPoint(actual, estimate, options.weights);
}

AvcLevelSet ConvergedLevels(const HarmonicResponse& actual, const Eigen::VectorXd& Y,
                            const Eigen::VectorXd& I, const Eigen::VectorXd& F,
                            const Eigen::VectorXd& X) {
  const int na = actual.num_axes, nh = actual.num_harmonics;
  AvcLevelSet out;
  out.vibration = Levels(Y, na, nh);
  out.current = Levels(I, na, nh);
  // Forces as fractions of each axis's capacity (the stacked vector's blocks are per axis).
  const Eigen::VectorXd per_axis = actual.force_capacity_N.cwiseInverse();
  out.force_ratio = Levels(per_axis.replicate(2 * nh + 1, 1).cwiseProduct(F), na, nh);
  out.coil_drive = CoilDrive(I, X, na, nh, actual.point.speed_rad_s, actual.axis_ambs);
  return out;
}

AvcPoint EvaluateAvcPoint(const HarmonicResponse& actual, const HarmonicResponse& estimate,
                          const std::vector<AvcWeights>& weights) {
  AvcPoint r;
  r.point = actual.point;
  r.balance_harmonics = actual.balance_harmonics;
  r.truncation_converged = actual.converged;
  if (!actual.status.ok || !estimate.status.ok) {
    // Which loop: the point's own, or the one the MHAVC's estimate T-hat is taken from (the
    // standstill plant by default, which the Floquet evaluators do not judge).
    r.message = !actual.status.ok ? "the actual loop: " + actual.status.message
                                  : "the estimate's loop (the MHAVC's T-hat) at this speed: " +
                                        estimate.status.message;
    return r;
  }
  r.steady = true;
  const AvcLevelSet pid = ConvergedLevels(actual, actual.Y_d, actual.I_d, actual.F_d, actual.X_d);
  r.pid_vibration = pid.vibration;
  r.pid_current = pid.current;
  r.pid_force_ratio = pid.force_ratio;
  r.pid_coil_drive = pid.coil_drive;
  for (const AvcWeights& w : weights) {
    const AvcSteadyState s = AnalyzeAvc(actual, estimate, w);
    const AvcLevelSet l = ConvergedLevels(actual, s.Y_c, s.I_c, s.F_c, s.X_c);
    r.spectral_radius.push_back(s.spectral_radius);
    r.vibration.push_back(l.vibration);
    r.current.push_back(l.current);
    r.force_ratio.push_back(l.force_ratio);
    r.coil_drive.push_back(l.coil_drive);
  }
  return r;
}

AvcBoxResult SummarizeAvc(std::vector<AvcPoint> points, std::size_t nw) {
  AvcBoxResult out;
  out.points = std::move(points);
  out.sigma.assign(nw, 0.0);
  out.worst_rms_vibration_m.assign(nw, 0.0);
  out.worst_peak_vibration_m.assign(nw, 0.0);
  out.worst_rms_current_A.assign(nw, 0.0);
  out.worst_peak_current_A.assign(nw, 0.0);
  out.worst_peak_force_ratio.assign(nw, 0.0);
  out.worst_peak_slew_rate_A_s.assign(nw, 0.0);
  out.worst_peak_coil_voltage_V.assign(nw, 0.0);
  out.worst_peak_coil_power_W.assign(nw, 0.0);
  out.worst_amplifier_limit_ratio.assign(nw, 0.0);
  out.worst_peak_motional_voltage_V.assign(nw, 0.0);
  for (const AvcPoint& r : out.points) {
    if (!r.steady) {
      ++out.unsteady_points;
      std::fill(out.sigma.begin(), out.sigma.end(), std::numeric_limits<double>::infinity());
      continue;
    }
    DESIGN_THROW_UNLESS(
        r.spectral_radius.size() == nw && r.vibration.size() == nw && r.current.size() == nw,
        "SummarizeAvc: a point has another number of weights");
    auto raise = [](double* worst, double v) { *worst = std::max(*worst, v); };
    raise(&out.pid_worst_rms_vibration_m, r.pid_vibration.overall_rms);
    raise(&out.pid_worst_peak_vibration_m, r.pid_vibration.overall_peak);
    raise(&out.pid_worst_rms_current_A, r.pid_current.overall_rms);
    raise(&out.pid_worst_peak_current_A, r.pid_current.overall_peak);
    // Forces are summarised where the points carry them (not in rows read back from a study's
    // journal, which keeps the levels only).
    const bool forces = r.force_ratio.size() == nw;
    if (forces) raise(&out.pid_worst_peak_force_ratio, r.pid_force_ratio.overall_peak);
    // Likewise the coil drive.
    const bool coils = r.coil_drive.size() == nw;
    auto raise_drive = [&](const CoilDriveLevels& c, double* slew, double* voltage, double* power,
                           double* ratio, double* motional) {
      raise(slew, c.overall_peak_slew_rate_A_s);
      raise(voltage, c.overall_peak_voltage_V);
      raise(power, c.overall_peak_power_W);
      raise(ratio, c.overall_limit_ratio);
      raise(motional, c.overall_peak_motional_voltage_V);
    };
    if (coils) {
      raise_drive(r.pid_coil_drive, &out.pid_worst_peak_slew_rate_A_s,
                  &out.pid_worst_peak_coil_voltage_V, &out.pid_worst_peak_coil_power_W,
                  &out.pid_worst_amplifier_limit_ratio, &out.pid_worst_peak_motional_voltage_V);
    }
    for (std::size_t w = 0; w < nw; ++w) {
      raise(&out.sigma[w], r.spectral_radius[w]);
      raise(&out.worst_rms_vibration_m[w], r.vibration[w].overall_rms);
      raise(&out.worst_peak_vibration_m[w], r.vibration[w].overall_peak);
      raise(&out.worst_rms_current_A[w], r.current[w].overall_rms);
      raise(&out.worst_peak_current_A[w], r.current[w].overall_peak);
      if (forces) raise(&out.worst_peak_force_ratio[w], r.force_ratio[w].overall_peak);
      if (coils) {
        raise_drive(r.coil_drive[w], &out.worst_peak_slew_rate_A_s[w],
                    &out.worst_peak_coil_voltage_V[w], &out.worst_peak_coil_power_W[w],
                    &out.worst_amplifier_limit_ratio[w], &out.worst_peak_motional_voltage_V[w]);
      }
    }
  }
  return out;
}

}  // namespace design::robust
