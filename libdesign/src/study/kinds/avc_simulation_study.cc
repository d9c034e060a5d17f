// The `avc_simulation` study: Configuration I under PID + sampled MHAVC in the time domain
// (thesis Ch. 4.5.2, Figs. 4.18–4.21; the rig's digital loop of Ch. 7 with sampled_feedback):
// time histories of the AMB displacements and control currents, orbits at each AMB with the
// backup-bearing circle, harmonic magnitude and phase at AMB 1, per-revolution and per-update
// summaries, and the simulated converged harmonics against the harmonic-balance prediction.
// A run checkpoints itself (simulation.checkpoint) and continues with --resume. The study
// reads, calls robust::PrepareAvcSimulation / AdvanceAvcSimulation, and writes.

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "design/core/units.h"
#include "design/robust/avc_simulation_case.h"
#include "design/study/configuration_one.h"
#include "design/study/kinds.h"
#include "design/study/results/avc_simulation.h"
#include "ncv_amb_input.h"

namespace design::study {
namespace {

using units::kPi;
constexpr double kRadSToRpm = 60.0 / (2 * kPi);

struct Inputs {
  robust::NcvAmbDrivelineSpec driveline = study::ConfigurationOneSpec();
  control::AxisControllerOptions controller{};
  robust::AvcSimulationCase c{};
  double checkpoint_interval_s{5.0};
  int harmonic_window_revolutions{0};
};

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// The highest speed of the kept history [rad/s].
double Speed(const robust::AvcSimulation&, const robust::AvcTimeHistory& h) {
  double w = 0;
  for (double v : h.speed_rad_s) w = std::max(w, v);
  return w;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot replace " + path);
}

class AvcSimulationStudy final : public PreparedStudy {
 public:
  explicit AvcSimulationStudy(Inputs in) : in_(std::move(in)), driveline_(in_.driveline) {}

  StudyStatus Run(RunContext& context) const override {
    const control::AmbFeedback fb = control::UniformFeedback(driveline_.ambs(), in_.controller);
    const robust::PreparedAvcSimulation prepared =
        robust::PrepareAvcSimulation(driveline_, fb, in_.c);
    const robust::AvcSimulation& sim = *prepared.simulation;
    const robust::AvcSimulationOptions& o = sim.options();
    context.progress().Note(std::to_string(sim.num_states()) + " states, " + Num(o.sample_rate_Hz) +
                            " Hz, " + std::to_string(sim.steps_per_sample()) +
                            " ETDRK4 steps per sample (explicit-part rate " +
                            Num(sim.explicit_rate_bound_per_s()) + " 1/s); estimator window " +
                            Num(sim.estimator_window_s()) + " s (" +
                            std::to_string(sim.estimator_revolutions()) + " revolutions)");

    // The state: from the checkpoint on --resume, else the start.
    const std::string checkpoint = context.output().File("simulation.checkpoint");
    robust::AvcSimulationState state = sim.InitialState();
    state.x = prepared.initial_state;
    if (context.output().Exists("simulation.checkpoint")) {
      if (!context.options().resume) {
        throw InputError(
            "the output folder holds a simulation checkpoint: run with --resume "
            "to continue it, or choose another --out");
      }
      const std::string bytes = ReadFile(checkpoint);
      const std::string& hash = context.study_hash();
      if (bytes.compare(0, hash.size(), hash) != 0) {
        throw InputError(
            "simulation.checkpoint was written by another study (its inputs "
            "differ): remove it or choose another --out");
      }
      state = robust::DeserializeAvcSimulationState(bytes.substr(hash.size()));
      context.progress().Note("resumed at t = " + Num(state.sample / o.sample_rate_Hz) + " s");
    }
    const long total = std::lround(o.duration_s * o.sample_rate_Hz);
    const long every = std::max(1L, std::lround(in_.checkpoint_interval_s * o.sample_rate_Hz));
    context.progress().Start("simulated samples", static_cast<std::size_t>(total),
                             static_cast<std::size_t>(state.sample));
    long last_checkpoint = state.sample;
    bool stopped = false;
    robust::AdvanceAvcSimulation(sim, &state, -1, [&](const robust::AvcSimulationState& s) {
      context.progress().Update(static_cast<std::size_t>(s.sample));
      if (s.sample - last_checkpoint >= every || context.cancelled()) {
        WriteFileAtomically(checkpoint,
                            context.study_hash() + robust::SerializeAvcSimulationState(s));
        last_checkpoint = s.sample;
      }
      stopped = context.cancelled();
      return !stopped;
    });
    context.progress().Finish();
    if (!state.finished) {
      WriteFileAtomically(checkpoint,
                          context.study_hash() + robust::SerializeAvcSimulationState(state));
      return {StudyStatus::Code::kPartial,
              "stopped at t = " + Num(state.sample / o.sample_rate_Hz) +
                  " s; the checkpoint is written: run again with --resume"};
    }
    WriteOutputs(context, prepared, state);
    std::remove(checkpoint.c_str());
    return {StudyStatus::Code::kComplete, Num(o.duration_s) + " s simulated, " +
                                              std::to_string(state.updates.size()) +
                                              " MHAVC updates"};
  }

 private:
  void WriteOutputs(RunContext& context, const robust::PreparedAvcSimulation& prepared,
                    const robust::AvcSimulationState& s) const {
    const robust::AvcSimulation& sim = *prepared.simulation;
    const robust::AvcSimulationOptions& o = sim.options();
    const int na = sim.num_axes(), nh = sim.num_harmonics(), nb = na / 2;

    // Time histories (Figs. 4.18–4.19: the displacement and the control current per AMB axis).
    CsvTable h;
    h.columns = {"time_s", "speed_rad_s"};
    for (const char* what : {"y", "i", "u"}) {
      for (int a = 0; a < na; ++a) {
        h.columns.push_back(std::string(what) + "_amb" + std::to_string(a / 2 + 1) + "_axis" +
                            std::to_string(a % 2 + 1) + (what[0] == 'y' ? "_m" : "_A"));
      }
    }
    for (std::size_t k = 0; k < s.history.time_s.size(); ++k) {
      std::vector<double> row{s.history.time_s[k], s.history.speed_rad_s[k]};
      for (int a = 0; a < na; ++a) row.push_back(s.history.displacement_m[k](a));
      for (int a = 0; a < na; ++a) row.push_back(s.history.current_A[k](a));
      for (int a = 0; a < na; ++a) row.push_back(s.history.avc_input_A[k](a));
      h.rows.push_back(std::move(row));
    }
    h.comment =
        "time history: sensor displacement y [m] along the control axes (without the "
        "measurement noise), coil control current i [A] as applied (saturated), MHAVC input u "
        "[A], per AMB and control axis";
    context.output().WriteTable("time_history.csv", h);
    for (int which = 0; which < 2; ++which) {
      for (int b = 0; b < nb; ++b) {
        PlotSpec p;
        const std::string amb = "amb" + std::to_string(b + 1);
        p.file = (which == 0 ? "displacement_" : "current_") + amb + ".png";
        p.csv = "time_history.csv";
        p.title = std::string(which == 0 ? "Displacement" : "Control current") + " at AMB " +
                  std::to_string(b + 1) +
                  (o.avc ? ", MHAVC from t = " + Num(o.avc_start_s) + " s" : "");
        p.x = "time_s";
        p.xlabel = "time [s]";
        p.ylabel = which == 0 ? "displacement [µm]" : "control current [A]";
        for (int a = 0; a < 2; ++a) {
          p.y.push_back(h.columns[2 + which * na + 2 * b + a]);
          p.labels.push_back("axis " + std::to_string(a + 1));
          p.y_scales.push_back(which == 0 ? 1e6 : 1.0);
        }
        if (o.avc)
          p.vlines = nlohmann::json::array({{{"value", o.avc_start_s}, {"label", "MHAVC on"}}});
        context.output().AddPlot(p);
      }
    }

    // Orbits at the actuator planes, with the backup-bearing circle.
    for (int b = 0; b < nb; ++b) {
      const std::string amb = "amb" + std::to_string(b + 1);
      CsvTable orbit;
      orbit.columns = {"v_m", "w_m"};
      for (const Eigen::VectorXd& d : s.history.orbit_m)
        orbit.rows.push_back({d(2 * b), d(2 * b + 1)});
      orbit.comment = "orbit at the actuator plane of AMB " + std::to_string(b + 1) +
                      ": model-frame lateral displacements v (y) and w (z) [m]";
      context.output().WriteTable("orbit_" + amb + ".csv", orbit);
      CsvTable circle;
      circle.columns = {"v_m", "backup_gap_w_m"};
      const double gap = sim.loop().ambs[b].amb.backup_gap_m;
      for (int k = 0; k <= 128; ++k) {
        const double a = 2 * kPi * k / 128;
        circle.rows.push_back({gap * std::cos(a), gap * std::sin(a)});
      }
      circle.comment = "backup-bearing clearance circle of AMB " + std::to_string(b + 1) + " [m]";
      context.output().WriteTable("backup_circle_" + amb + ".csv", circle);
      PlotSpec p;
      p.file = "orbit_" + amb + ".png";
      p.csv = "orbit_" + amb + ".csv";
      p.title = "Orbit at AMB " + std::to_string(b + 1) + " (actuator plane) and backup bearing";
      p.x = "v_m";
      p.x_scale = 1e6;
      p.xlabel = "v [µm]";
      p.ylabel = "w [µm]";
      p.y = {"w_m", "backup_gap_w_m"};
      p.y_csv = {"", "backup_circle_" + amb + ".csv"};
      p.y_scales = {1e6, 1e6};
      p.labels = {"orbit", "backup-bearing gap"};
      p.styles = {"", "k--"};
      context.output().AddPlot(p);
    }

    // Harmonics at AMB 1 vs time (Figs. 4.20–4.21).
    const int window = in_.harmonic_window_revolutions > 0 ? in_.harmonic_window_revolutions
                                                           : sim.estimator_revolutions();
    // The kept samples (every record_every_samples) must resolve n_h Ω.
    if (s.history.time_s.size() > 1 &&
        2 * nh * Speed(sim, s.history) < kPi / (s.history.time_s[1] - s.history.time_s[0])) {
      for (int which = 0; which < 2; ++which) {
        const robust::HarmonicTrack t = robust::TrackHarmonics(
            s.history, which == 0 ? s.history.displacement_m : s.history.current_A, {0, 1}, nh,
            window, std::max(1, window / 4));
        CsvTable c;
        c.columns = {"time_s"};
        const std::string unit = which == 0 ? "_m" : "_A";
        for (int a = 0; a < 2; ++a)
          for (int k = 1; k <= nh; ++k) {
            c.columns.push_back("magnitude_axis" + std::to_string(a + 1) + "_h" +
                                std::to_string(k) + unit);
            c.columns.push_back("phase_axis" + std::to_string(a + 1) + "_h" + std::to_string(k) +
                                "_rad");
          }
        for (std::size_t r = 0; r < t.time_s.size(); ++r) {
          std::vector<double> row{t.time_s[r]};
          for (int a = 0; a < 2; ++a)
            for (int k = 0; k < nh; ++k) {
              row.push_back(t.magnitude[r](a, k));
              row.push_back(t.phase_rad[r](a, k));
            }
          c.rows.push_back(std::move(row));
        }
        c.comment = std::string("harmonics of the ") +
                    (which == 0 ? "displacement [m]" : "control current [A]") +
                    " at AMB 1 over a moving window of " + std::to_string(window) +
                    " revolutions: magnitude and phase arg(y_c - i y_s) per harmonic k of the "
                    "shaft speed";
        const std::string name =
            which == 0 ? "harmonics_displacement_amb1" : "harmonics_current_amb1";
        context.output().WriteTable(name + ".csv", c);
        for (int part = 0; part < 2; ++part) {
          PlotSpec p;
          p.file = name + (part == 0 ? "_magnitude.png" : "_phase.png");
          p.csv = name + ".csv";
          p.title = std::string(which == 0 ? "Displacement" : "Control current") +
                    " harmonics at AMB 1, axis 1: " + (part == 0 ? "magnitude" : "phase");
          p.x = "time_s";
          p.xlabel = "time [s]";
          p.ylabel = part == 0 ? (which == 0 ? "magnitude [µm]" : "magnitude [A]") : "phase [deg]";
          for (int k = 1; k <= nh; ++k) {
            p.y.push_back((part == 0 ? "magnitude_axis1_h" : "phase_axis1_h") + std::to_string(k) +
                          (part == 0 ? unit : std::string("_rad")));
            p.labels.push_back(std::to_string(k) + "Ω");
            p.y_scales.push_back(part == 0 ? (which == 0 ? 1e6 : 1.0) : 180 / kPi);
          }
          if (o.avc)
            p.vlines = nlohmann::json::array({{{"value", o.avc_start_s}, {"label", "MHAVC on"}}});
          context.output().AddPlot(p);
        }
      }
    }

    // Per-revolution summaries.
    CsvTable rev;
    rev.columns = {"end_time_s", "speed_rad_s"};
    for (int a = 0; a < na; ++a) rev.columns.push_back("rms_y_axis" + std::to_string(a) + "_m");
    for (int a = 0; a < na; ++a) rev.columns.push_back("peak_y_axis" + std::to_string(a) + "_m");
    for (int a = 0; a < na; ++a) rev.columns.push_back("rms_i_axis" + std::to_string(a) + "_A");
    for (int a = 0; a < na; ++a) rev.columns.push_back("peak_i_axis" + std::to_string(a) + "_A");
    for (int b = 0; b < nb; ++b)
      rev.columns.push_back("peak_radius_amb" + std::to_string(b + 1) + "_m");
    rev.columns.push_back("saturated_samples");
    rev.columns.push_back("contact_samples");
    int saturated = 0, contact = 0;
    double peak_radius = 0, peak_current = 0;
    for (const robust::RevolutionSummary& r : s.revolutions) {
      std::vector<double> row{r.end_time_s, r.speed_rad_s};
      for (const Eigen::VectorXd* v : {&r.rms_displacement_m, &r.peak_displacement_m,
                                       &r.rms_current_A, &r.peak_current_A, &r.peak_radius_m})
        for (Eigen::Index j = 0; j < v->size(); ++j) row.push_back((*v)(j));
      row.push_back(r.saturated_samples);
      row.push_back(r.contact_samples);
      saturated += r.saturated_samples;
      contact += r.contact_samples;
      peak_radius = std::max(peak_radius, r.peak_radius_m.maxCoeff());
      peak_current = std::max(peak_current, r.peak_current_A.maxCoeff());
      rev.rows.push_back(std::move(row));
    }
    rev.comment =
        "per shaft revolution: RMS and peak sensor displacement [m] and control current [A] "
        "per axis, peak radial displacement per AMB (actuator plane) [m], samples at the "
        "current limit and beyond the backup gap";
    context.output().WriteTable("revolutions.csv", rev);
    PlotSpec rp;
    rp.file = "revolutions_peak_radius.png";
    rp.csv = "revolutions.csv";
    rp.title = "Peak radial displacement per revolution";
    rp.x = (o.speed_schedule.empty() ? "end_time_s" : "speed_rad_s");
    rp.x_scale = o.speed_schedule.empty() ? 1.0 : kRadSToRpm;
    rp.xlabel = o.speed_schedule.empty() ? "time [s]" : "shaft speed [RPM]";
    rp.ylabel = "peak radius [µm]";
    for (int b = 0; b < nb; ++b) {
      rp.y.push_back("peak_radius_amb" + std::to_string(b + 1) + "_m");
      rp.labels.push_back("AMB " + std::to_string(b + 1));
      rp.y_scales.push_back(1e6);
    }
    double gap = std::numeric_limits<double>::infinity();
    for (const control::AmbPlacement& a : sim.loop().ambs) gap = std::min(gap, a.amb.backup_gap_m);
    rp.hlines = nlohmann::json::array({{{"value", gap * 1e6}, {"label", "backup-bearing gap"}}});
    context.output().AddPlot(rp);

    // Fig. 7.17: the HFC estimation error Δ (Eq. 7.14) vs the window T_conv = T_update −
    // T_decay for several SNRs, at this study's f_s (closed form; the tests check it against
    // seeded noise).
    CsvTable fe;
    fe.columns = {"window_s", "delta_snr5", "delta_snr10", "delta_snr25", "delta_snr100"};
    for (int k = 1; k <= 50; ++k) {
      const double w = 0.1 * k;
      std::vector<double> row{w};
      for (double snr : {5.0, 10.0, 25.0, 100.0})
        row.push_back(robust::RelativeCoefficientError(snr, w, 1 / o.sample_rate_Hz));
      fe.rows.push_back(std::move(row));
    }
    fe.comment =
        "HFC estimation error (Eq. 7.14) vs the estimator window T_conv for SNR 5, 10, "
        "25, 100 at f_s = " +
        Num(o.sample_rate_Hz) + " Hz (Fig. 7.17)";
    context.output().WriteTable("estimator_error.csv", fe);
    PlotSpec fp;
    fp.file = "estimator_error.png";
    fp.csv = "estimator_error.csv";
    fp.title = "HFC estimation error vs window (Eq. 7.14), f_s = " + Num(o.sample_rate_Hz) + " Hz";
    fp.x = "window_s";
    fp.xlabel = "T_conv = T_update - T_decay [s]";
    fp.ylabel = "Δ_HFC [-]";
    fp.y = {"delta_snr5", "delta_snr10", "delta_snr25", "delta_snr100"};
    fp.labels = {"SNR = 5", "SNR = 10", "SNR = 25", "SNR = 100"};
    fp.vlines = nlohmann::json::array(
        {{{"value", sim.estimator_window_s()}, {"label", "this study's window"}}});
    context.output().AddPlot(fp);

    // Per update, and the comparison with the prediction.
    CsvTable up;
    up.columns = {"time_s", "norm_U_A", "norm_Y_m", "norm_next_U_A"};
    for (const robust::AvcUpdateRecord& r : s.updates) {
      up.rows.push_back({r.time_s, r.input.norm(), r.measured.tail(r.measured.size() - na).norm(),
                         r.next.norm()});
    }
    up.comment =
        "MHAVC updates: |U_i| [A] in effect over the window, |Y_i| [m] estimated "
        "(harmonics 1..n_h), |U_i+1| [A]";
    context.output().WriteTable("updates.csv", up);

    AvcSimulationStudyResults results;
    results.states = sim.num_states();
    results.steps_per_sample = sim.steps_per_sample();
    results.step_s = sim.step_s();
    results.explicit_rate_bound_per_s = sim.explicit_rate_bound_per_s();
    results.estimator_window_s = sim.estimator_window_s();
    results.estimator_revolutions = sim.estimator_revolutions();
    results.updates = s.updates.size();
    results.saturated_samples = saturated;
    results.contact_samples = contact;
    results.peak_radius_m = peak_radius;
    results.peak_control_current_A = peak_current;
    if (prepared.actual.status.ok) {
      results.pid_alone_rms_vibration_m = robust::Levels(prepared.actual.Y_d, na, nh).overall_rms;
    }
    if (prepared.predicted && !s.updates.empty()) {
      const robust::AvcSteadyState& p = *prepared.predicted;
      const robust::AvcUpdateRecord& last = s.updates.back();
      const Eigen::Index tail = last.measured.size() - na;
      const double err =
          (last.measured - p.Y_c).tail(tail).norm() / prepared.actual.Y_d.tail(tail).norm();
      AvcSimulationPrediction& q = results.prediction.emplace();
      q.spectral_radius_with_hold = p.spectral_radius;
      q.spectral_radius_continuous = prepared.predicted_continuous->spectral_radius;
      q.converged_rms_vibration_m = robust::Levels(p.Y_c, na, nh).overall_rms;
      q.converged_rms_current_A = robust::Levels(p.I_c, na, nh).overall_rms;
      q.last_window_rms_vibration_m = robust::Levels(last.measured, na, nh).overall_rms;
      q.last_window_vs_prediction_relative_to_pid = err;
      q.last_input_vs_prediction_relative = (last.input - p.U_c).norm() / p.U_c.norm();
      // The continuous input's converged levels (what the avc kind and the avc_* evaluators
      // compute), next to the hold's above.
      q.converged_rms_vibration_continuous_m =
          robust::Levels(prepared.predicted_continuous->Y_c, na, nh).overall_rms;
      q.converged_rms_current_continuous_A =
          robust::Levels(prepared.predicted_continuous->I_c, na, nh).overall_rms;
      if (!p.converges) {
        context.Warn("diverges", "rho(Lambda) = " + Num(p.spectral_radius) +
                                     " >= 1: the MHAVC is predicted to diverge here");
      }
    }
    if (o.sampled_feedback) {
      const double rho = robust::SampledFeedbackSpectralRadius(sim.loop(), 1 / o.sample_rate_Hz);
      results.sampled_feedback_spectral_radius = rho;
      if (rho >= 1) {
        context.Warn("sampled_feedback_unstable",
                     "the feedback sampled and held at " + Num(o.sample_rate_Hz) +
                         " Hz is unstable on the averaged loop (spectral radius " + Num(rho) +
                         "): raise sample_rate_Hz or lower the derivative gain");
      }
    }
    if (contact > 0) {
      context.Warn("backup_bearing_contact",
                   std::to_string(contact) + " samples with a journal beyond its backup gap");
    }
    if (saturated > 0) {
      context.Warn("current_saturation",
                   std::to_string(saturated) + " samples with an axis at its current limit");
    }
    context.results() = ToJson(results);
  }

  Inputs in_;
  robust::NcvAmbDriveline driveline_;
};

class AvcSimulationKind final : public StudyKind {
 public:
  std::string name() const override { return "avc_simulation"; }
  std::string summary() const override {
    return "Configuration I under PID + sampled MHAVC in the time domain: time histories, "
           "orbits with the backup-bearing circle, harmonics at AMB 1, per-revolution and "
           "per-update summaries against the harmonic-balance prediction (Figs. 4.18-4.21); "
           "run-up through critical speeds, saturation, contact, noise; resumable";
  }
  std::string needs() const override {
    return "[driveline]?, [controller] as amb_ncv_robust\n"
           "[operating] speed_rpm (> 0), load_torque_Nm, misalignment_deg, "
           "misalignment_plane_deg\n"
           "[run_up]? time_s, speed_rpm (arrays: the speed schedule; aligned, untorqued)\n"
           "[avc] enabled, effort_weight_um2_A2 or effort_weight_m2_A2, performance_weight,\n"
           "      num_harmonics, estimate, start_s, update_period_s, estimator_revolutions\n"
           "[simulation] duration_s, sample_rate_Hz, sampled_feedback, steps_per_sample,\n"
           "      noise_std_um, seed, saturation, start (rest | periodic_orbit),\n"
           "      checkpoint_interval_s, harmonic_window_revolutions, record_every_samples\n"
           "[backup_bearing]? contact, stiffness_N_m, damping_N_s_m, friction_coefficient,\n"
           "      journal_radius_m\n"
           "[imbalance]? midspan_eccentricity_m or grade_mm_s, segment_phases_deg";
  }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    Inputs in;
    in.driveline = ReadNcvAmbDriveline(root, &in.controller);
    robust::AvcSimulationCase& c = in.c;
    robust::AvcSimulationOptions& s = c.simulation;
    const Table op = root.Subtable("operating");
    c.point.speed_rad_s = op.Quantity("speed_rpm", unit::kRpm, Range{0, 60000, true, false});
    c.point.load_torque_N_m =
        op.Quantity("load_torque_Nm", unit::kNewtonMetre, Range::Closed(0, 1e5), 0.0);
    const double theta = op.Quantity("misalignment_deg", unit::kDegree, Range::Closed(0, 30), 0.0);
    const double plane =
        op.Quantity("misalignment_plane_deg", unit::kDegree, Range::Closed(-180, 180), 0.0);
    c.point.misalignment_v_rad = theta * std::cos(plane);
    c.point.misalignment_w_rad = theta * std::sin(plane);
    if (const auto r = root.OptionalSubtable("run_up")) {
      const std::vector<double> t =
          r->Quantities("time_s", unit::kSecond, Range::Closed(0, 1e5), 2);
      const std::vector<double> w =
          r->Quantities("speed_rpm", unit::kRpm, Range{0, 60000, true, false}, 2);
      if (t.size() != w.size()) r->Fail("speed_rpm", "needs one speed per time_s entry");
      for (std::size_t k = 0; k < t.size(); ++k) {
        if (k > 0 && !(t[k] > t[k - 1])) r->Fail("time_s", "times must increase");
        s.speed_schedule.push_back({t[k], w[k]});
      }
    }
    const Table a = root.Subtable("avc");
    s.avc = a.Boolean("enabled", true);
    const bool um = a.Has("effort_weight_um2_A2"), m = a.Has("effort_weight_m2_A2");
    if (um && m) a.Fail("effort_weight_um2_A2", "give w_eff once (um2_A2 or m2_A2)");
    s.weights.effort =
        um ? a.Quantity("effort_weight_um2_A2", unit::kSquareMicrometrePerSquareAmpere,
                        Range::Closed(0, 1e20))
           : a.Quantity("effort_weight_m2_A2", unit::kSquareMetrePerSquareAmpere,
                        Range::Closed(0, 1e8), 0.0);
    s.weights.performance = a.Number("performance_weight", Range::Positive(), 1.0);
    c.num_harmonics = static_cast<int>(a.Integer("num_harmonics", 1, 16, 4));
    c.estimate = a.Choice("estimate", {"standstill_plant", "nominal_at_speed"},
                          "standstill_plant") == "nominal_at_speed"
                     ? robust::AvcEstimate::kNominalAtSpeed
                     : robust::AvcEstimate::kStandstillPlant;
    s.avc_start_s = a.Quantity("start_s", unit::kSecond, Range::Closed(0, 1e5), 5.0);
    s.update_period_s =
        a.Quantity("update_period_s", unit::kSecond, Range{0, 1e4, true, false}, 1.0);
    s.estimator_revolutions = static_cast<int>(a.Integer("estimator_revolutions", 0, 100000, 0));
    const Table sim = root.Subtable("simulation");
    s.duration_s = sim.Quantity("duration_s", unit::kSecond, Range{0, 1e5, true, false});
    s.sample_rate_Hz =
        sim.Quantity("sample_rate_Hz", unit::kHertz, Range{0, 1e6, true, false}, 1000);
    s.sampled_feedback = sim.Boolean("sampled_feedback", false);
    s.steps_per_sample = static_cast<int>(sim.Integer("steps_per_sample", 0, 100000, 0));
    s.noise_std_m = sim.Quantity("noise_std_um", unit::kMicrometre, Range::Closed(0, 1e4), 0.0);
    s.seed = static_cast<std::uint64_t>(sim.Integer("seed", 0, 1LL << 62, 1));
    s.saturation = sim.Boolean("saturation", true);
    c.start_on_orbit = sim.Choice("start", {"rest", "periodic_orbit"}, "rest") == "periodic_orbit";
    in.checkpoint_interval_s =
        sim.Quantity("checkpoint_interval_s", unit::kSecond, Range{0, 1e5, true, false}, 5.0);
    in.harmonic_window_revolutions =
        static_cast<int>(sim.Integer("harmonic_window_revolutions", 0, 100000, 0));
    // Every sample by default (the harmonic tracks of Figs. 4.20-4.21 read the history); a
    // long 10 kHz run may keep fewer.
    s.record_every_samples = static_cast<int>(sim.Integer("record_every_samples", 1, 1000000, 1));
    if (const auto b = root.OptionalSubtable("backup_bearing")) {
      s.contact.enabled = b->Boolean("contact", true);
      s.contact.stiffness_N_m = b->Quantity("stiffness_N_m", unit::kNewtonPerMetre,
                                            Range{0, 1e12, true, false}, s.contact.stiffness_N_m);
      s.contact.damping_N_s_m = b->Quantity("damping_N_s_m", unit::kNewtonSecondPerMetre,
                                            Range::Closed(0, 1e8), s.contact.damping_N_s_m);
      s.contact.friction_coefficient =
          b->Number("friction_coefficient", Range::Closed(0, 2), s.contact.friction_coefficient);
      s.contact.journal_radius_m = b->Quantity(
          "journal_radius_m", unit::kMetre, Range{0, 10, true, false}, s.contact.journal_radius_m);
    }
    if (const auto im = root.OptionalSubtable("imbalance")) {
      control::SynchronousSweepOptions unused;
      ReadReferenceImbalance(*im, c.point.speed_rad_s, &c.imbalance, &unused, nullptr);
    }
    if (!s.speed_schedule.empty() &&
        (c.point.load_torque_N_m != 0 || c.point.misalignment_v_rad != 0 ||
         c.point.misalignment_w_rad != 0)) {
      root.Subtable("run_up").Fail(
          "speed_rpm",
          "a run-up needs [operating] load_torque_Nm = 0 and misalignment_deg = 0: "
          "the NCV terms change with speed and are not recomputed along the ramp");
    }
    if (!s.speed_schedule.empty() && c.start_on_orbit)
      sim.Fail("start", "a run-up starts at rest (the periodic orbit needs a constant speed)");
    if (s.avc && s.estimator_revolutions > 0) {
      const double start_speed =
          s.speed_schedule.empty() ? c.point.speed_rad_s : s.speed_schedule.front().speed_rad_s;
      if (s.estimator_revolutions * 2 * kPi / start_speed > s.update_period_s)
        a.Fail("estimator_revolutions",
               std::to_string(s.estimator_revolutions) + " revolutions take " +
                   Num(s.estimator_revolutions * 2 * kPi / start_speed) +
                   " s, longer than update_period_s: the window must fit in the update period");
    }
    std::string error;
    if (!c.IsValid(&error)) sim.Fail("duration_s", error);
    return std::make_unique<AvcSimulationStudy>(std::move(in));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeAvcSimulationStudyKind() {
  return std::make_unique<AvcSimulationKind>();
}

}  // namespace design::study
