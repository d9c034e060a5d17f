#pragma once
// One time-domain simulation case of an AMB–NCV driveline under PID + sampled MHAVC, composed
// from the driveline model (what the `avc_simulation` study runs; thesis Figs. 4.18–4.21):
//
//   operating point ──▶ plant, imbalance force, forced loop (harmonic_response.h)
//   MHAVC estimate T̂ ──▶ the loop at the point's speed per AvcEstimate (avc_box.h)
//   quasi-steady prediction ──▶ ρ(Λ), U_c, Y_c, I_c with and without the zero-order hold
//   simulation ──▶ AvcSimulation (avc_simulation.h), started at rest or on the PID orbit
//
// and the post-processing of a finished run: the harmonics of y and i at one AMB over a
// moving window (Figs. 4.20–4.21: magnitude and phase per harmonic against time).

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_box.h"
#include "design/robust/avc_simulation.h"

namespace design::robust {

/// What is simulated.
struct AvcSimulationCase {
  /// The operating point (speed > 0). With a speed schedule in `simulation`: the reference
  /// speed of the run-up loop, which must then be aligned and untorqued.
  DrivelineOperatingPoint point{};
  ReferenceImbalance imbalance{};                       ///< Eq. 4.5 imbalance
  int num_harmonics{4};                                 ///< n_h of the MHAVC (thesis: 4), ≥ 1
  AvcEstimate estimate{AvcEstimate::kStandstillPlant};  ///< where T̂ comes from
  AvcSimulationOptions simulation{};
  /// Start on the periodic orbit of the PID loop (PeriodicOrbitStart) instead of at rest.
  bool start_on_orbit{false};
  HarmonicResponseOptions harmonic{};  ///< of the prediction and of T̂ (n_h overwritten)
  /// A run-up's T̂ is scheduled: the estimate at this many speeds evenly over the schedule's
  /// range, the nearest used at each update (≥ 2).
  int estimate_speeds{16};
  bool IsValid(std::string* error) const;
};

/// A prepared case: the simulation and the quasi-steady prediction it is compared with.
struct PreparedAvcSimulation {
  std::optional<AvcSimulation> simulation;
  HarmonicResponse actual;    ///< the loop at the point (constant speed only)
  HarmonicResponse estimate;  ///< the loop T̂ comes from
  /// The MHAVC's converged state as the harmonic balance predicts it: for the sampled input
  /// (WithZeroOrderHold) and for a continuous one (the avc study's) — both when a steady
  /// state exists (constant speed, stable PID loop).
  std::optional<AvcSteadyState> predicted, predicted_continuous;
  Eigen::VectorXd initial_state;  ///< x(0)
};

/// Builds the case. Throws InputError for invalid input, an unstable PID loop at the point
/// (no steady state: the simulation would only show the divergence the Floquet check already
/// predicts), or a run-up of a misaligned or torqued driveline.
PreparedAvcSimulation PrepareAvcSimulation(const NcvAmbDriveline& driveline,
                                           const control::AmbFeedback& feedback,
                                           const AvcSimulationCase& c);

/// Harmonic magnitude and phase of channels over a moving window of the kept history.
struct HarmonicTrack {
  std::vector<double> time_s;              ///< end of each window
  std::vector<Eigen::MatrixXd> magnitude;  ///< per window: channels × n_h, |y_k| [unit of y]
  std::vector<Eigen::MatrixXd> phase_rad;  ///< per window: channels × n_h, arg(y_ck − i y_sk)
};

/// Sine/cosine coefficients of `series` (rows of the history: displacement or current, channels
/// `channels`) over windows of `revolutions` revolutions ending every `every_revolutions`,
/// by HarmonicCoefficientEstimator on the kept samples (their spacing from the history's
/// times, the angle from ∫Ω). Requires a history kept at every sample or a regular spacing.
HarmonicTrack TrackHarmonics(const AvcTimeHistory& history,
                             const std::vector<Eigen::VectorXd>& series,
                             const std::vector<int>& channels, int num_harmonics, int revolutions,
                             int every_revolutions);

}  // namespace design::robust
