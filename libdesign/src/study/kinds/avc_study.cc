// The `avc` study: Configuration I under PID + MHAVC (thesis Ch. 4.3–4.5). At every point of the
// operating box the forced periodic loop by harmonic balance (robust/harmonic_response.h) and
// the MHAVC built on the nominal loop at that speed (robust/avc_box.h), for a list of effort
// weights judged on the same responses: the convergence metric ρ(Λ) per point (Fig. 4.4, 4.5),
// the robust convergence metric σ per weight (Eq. 4.33, Fig. 4.6) and the worst converged RMS
// and peak vibration and control current against PID alone (Eq. 4.34–4.35, Figs. 4.7–4.8), and
// what the control current asks of the coils and amplifiers (robust/coil_drive.h: coil voltage
// with the motional term, slew rate, coil power and the ratio to the stated limits).
// The point sweep is journalled (resumable, shardable); the study only reads, calls the library
// and writes.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include "design/core/units.h"
#include "design/robust/amb_imbalance.h"
#include "design/robust/avc_box.h"
#include "design/study/configuration_one.h"
#include "design/study/kinds.h"
#include "design/study/results/avc.h"
#include "design/study/sweep.h"
#include "ncv_amb_input.h"

namespace design::study {
namespace {

using units::kPi;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kRadSToRpm = 60.0 / (2 * kPi);
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Inputs {
  robust::NcvAmbDrivelineSpec driveline = study::ConfigurationOneSpec();
  control::AxisControllerOptions controller{};
  robust::OperatingBox box{};
  bool refine_speeds{false};
  robust::ReferenceImbalance imbalance{};
  robust::AvcBoxOptions avc{};
  /// The AMB whose harmonic amplitudes are reported (Figs. 4.11–4.12), index into the
  /// driveline's AMBs; none: not reported.
  std::optional<std::size_t> harmonics_amb{};
};

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// Rows of the point sweep: the 4 grid axes (temperature, misalignment, torque, speed), then the
// outputs: steady flag, truncation, PID levels, then per weight ρ and the levels, then (when
// asked for) the harmonic amplitudes at one AMB, then the coil drive: PID alone, then per
// weight (kCoilOutputs each, in the order of kCoilNames).
constexpr int kAxes = 4;
constexpr int kFixedOutputs = 6;
constexpr int kPerWeight = 5;
constexpr int kCoilOutputs = 5;
constexpr const char* kCoilNames[kCoilOutputs] = {"peak_coil_voltage_V", "peak_slew_rate_A_per_s",
                                                  "peak_coil_power_W", "amplifier_limit_ratio",
                                                  "peak_motional_voltage_V"};

// The overall coil-drive levels in the order of kCoilNames.
void WriteCoilDrive(const robust::CoilDriveLevels& c, double* o) {
  o[0] = c.overall_peak_voltage_V;
  o[1] = c.overall_peak_slew_rate_A_s;
  o[2] = c.overall_peak_power_W;
  o[3] = c.overall_limit_ratio;
  o[4] = c.overall_peak_motional_voltage_V;
}
robust::CoilDriveLevels ReadCoilDrive(const double* o) {
  robust::CoilDriveLevels c;
  c.overall_peak_voltage_V = o[0];
  c.overall_peak_slew_rate_A_s = o[1];
  c.overall_peak_power_W = o[2];
  c.overall_limit_ratio = o[3];
  c.overall_peak_motional_voltage_V = o[4];
  return c;
}

class AvcStudy final : public PreparedStudy {
 public:
  explicit AvcStudy(Inputs in) : in_(std::move(in)), driveline_(in_.driveline) {}

  StudyStatus Run(RunContext& context) const override {
    const control::AmbFeedback fb = control::UniformFeedback(driveline_.ambs(), in_.controller);
    robust::OperatingBox box = in_.box;
    if (in_.refine_speeds) {
      box.speeds_rad_s = robust::RefineSpeedsAtCombinations(driveline_, fb, box.speeds_rad_s);
    }
    const std::size_t nw = in_.avc.weights.size();
    context.progress().Note("operating box: " + std::to_string(box.speeds_rad_s.size()) +
                            " speeds x " + std::to_string(box.torques_N_m.size()) + " torques x " +
                            std::to_string(box.misalignments_rad.size()) + " misalignments; " +
                            std::to_string(nw) + " effort weights");
    const robust::OperatingBoxKinematics kin =
        robust::ComputeBoxKinematics(driveline_, box, context.options().parallelism);
    const analysis::SynchronousExcitation imbalance =
        robust::ReferenceExcitation(driveline_.fe_model(), in_.imbalance);

    // The MHAVC estimate per (speed, temperature). Cheap next to the points (its Floquet check
    // is an eigenvalue problem) and not journalled.
    const std::vector<robust::HarmonicResponse> nominal = robust::EstimateResponses(
        driveline_, fb, imbalance, box, in_.avc, context.options().parallelism);

    std::vector<std::string> outputs = {"steady",
                                        "balance_harmonics",
                                        "pid_rms_vibration_m",
                                        "pid_peak_vibration_m",
                                        "pid_rms_current_A",
                                        "pid_peak_current_A"};
    for (std::size_t w = 0; w < nw; ++w) {
      const std::string s = "_w" + std::to_string(w);
      for (const char* c :
           {"rho", "rms_vibration_m", "peak_vibration_m", "rms_current_A", "peak_current_A"}) {
        outputs.push_back(c + s);
      }
    }
    // Harmonic amplitudes at one AMB (the larger of its two axes), k = 1 … n_h: PID alone, then
    // per weight; vibration then current.
    const int nh = in_.avc.harmonic.num_harmonics;
    const std::size_t harmonics_from = outputs.size();
    if (in_.harmonics_amb) {
      for (std::size_t w = 0; w <= nw; ++w) {
        const std::string who = w == 0 ? "pid" : "w" + std::to_string(w - 1);
        for (const char* q : {"vibration_m", "current_A"}) {
          for (int k = 1; k <= nh; ++k) {
            outputs.push_back(who + "_h" + std::to_string(k) + "_" + q);
          }
        }
      }
    }
    // The coil drive: PID alone, then per weight.
    const std::size_t coils_from = outputs.size();
    for (std::size_t w = 0; w <= nw; ++w) {
      for (const char* c : kCoilNames) {
        outputs.push_back(w == 0 ? std::string("pid_") + c : c + ("_w" + std::to_string(w - 1)));
      }
    }
    SweepSpec spec{"avc_points",
                   Grid({{"temperature_deviation_K", box.temperature_deviations_K},
                         {"misalignment_rad", box.misalignments_rad},
                         {"load_torque_N_m", box.torques_N_m},
                         {"speed_rad_s", box.speeds_rad_s}}),
                   outputs};
    const SweepResult r = Sweep<int>(
        context, spec, [] { return 0; },
        [&](const std::vector<double>&, std::size_t index, int&) {
          const robust::AvcPoint a =
              robust::EvaluateAvcBoxPoint(driveline_, kin, index, fb, imbalance,
                                          nominal[robust::EstimateIndex(box, index)], in_.avc);
          std::vector<double> v(outputs.size(), kNaN);
          v[0] = a.steady ? 1.0 : 0.0;
          v[1] = a.truncation_converged ? a.balance_harmonics : -a.balance_harmonics;
          if (!a.steady) return v;
          v[2] = a.pid_vibration.overall_rms;
          v[3] = a.pid_vibration.overall_peak;
          v[4] = a.pid_current.overall_rms;
          v[5] = a.pid_current.overall_peak;
          for (std::size_t w = 0; w < nw; ++w) {
            double* o = &v[kFixedOutputs + kPerWeight * w];
            o[0] = a.spectral_radius[w];
            o[1] = a.vibration[w].overall_rms;
            o[2] = a.vibration[w].overall_peak;
            o[3] = a.current[w].overall_rms;
            o[4] = a.current[w].overall_peak;
          }
          if (in_.harmonics_amb) {
            const Eigen::Index axis = 2 * static_cast<Eigen::Index>(*in_.harmonics_amb);
            double* o = &v[harmonics_from];
            for (std::size_t w = 0; w <= nw; ++w) {
              const robust::SteadyStateLevels& y = w == 0 ? a.pid_vibration : a.vibration[w - 1];
              const robust::SteadyStateLevels& i = w == 0 ? a.pid_current : a.current[w - 1];
              for (const robust::SteadyStateLevels* l : {&y, &i}) {
                for (int k = 1; k <= nh; ++k) {
                  *o++ = l->harmonic_amplitude.block(axis, k, 2, 1).maxCoeff();
                }
              }
            }
          }
          WriteCoilDrive(a.pid_coil_drive, &v[coils_from]);
          for (std::size_t w = 0; w < nw; ++w) {
            WriteCoilDrive(a.coil_drive[w], &v[coils_from + kCoilOutputs * (w + 1)]);
          }
          return v;
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);

    // The summary from the journalled rows (axes first, then the outputs).
    std::vector<robust::AvcPoint> points;
    int truncation_open = 0;
    for (const std::vector<double>& row : r.table.rows) {
      robust::AvcPoint a;
      a.steady = row[kAxes] == 1.0;
      if (row[kAxes + 1] < 0) ++truncation_open;
      if (a.steady) {
        a.pid_vibration.overall_rms = row[kAxes + 2];
        a.pid_vibration.overall_peak = row[kAxes + 3];
        a.pid_current.overall_rms = row[kAxes + 4];
        a.pid_current.overall_peak = row[kAxes + 5];
        for (std::size_t w = 0; w < nw; ++w) {
          const double* o = &row[kAxes + kFixedOutputs + kPerWeight * w];
          a.spectral_radius.push_back(o[0]);
          robust::SteadyStateLevels y, i;
          y.overall_rms = o[1];
          y.overall_peak = o[2];
          i.overall_rms = o[3];
          i.overall_peak = o[4];
          a.vibration.push_back(y);
          a.current.push_back(i);
        }
        a.pid_coil_drive = ReadCoilDrive(&row[kAxes + coils_from]);
        for (std::size_t w = 0; w < nw; ++w) {
          a.coil_drive.push_back(ReadCoilDrive(&row[kAxes + coils_from + kCoilOutputs * (w + 1)]));
        }
      }
      points.push_back(std::move(a));
    }
    AvcStudyResults results;
    results.summary = robust::SummarizeAvc(std::move(points), nw);
    const robust::AvcBoxResult& s = results.summary;

    CsvTable t = r.table;
    t.comment =
        "MHAVC per operating point: steady = 1 where the PID loop has a steady state; "
        "balance_harmonics < 0 where the truncation did not settle; per weight w<i>: rho(Lambda) "
        "(Eq. 4.31) and the converged RMS/peak vibration [m] and control current [A] (Eq. "
        "4.34-4.35); the coil drive of PID alone (pid_) and per weight: peak coil voltage with "
        "the motional term [V], slew rate [A/s], coil power [W], the largest ratio to the "
        "amplifier's stated limits [-] and the motional voltage's own peak [V]";
    context.output().WriteTable("avc_points.csv", t);
    WriteRhoPlots(context, box, r.table);
    WriteConvergenceRegions(context, box, r.table);
    WriteWeightTable(context, s);
    if (in_.harmonics_amb) WriteHarmonicPlots(context, box, r.table, harmonics_from);
    WritePeaksVsMisalignment(context, box, r.table);

    results.num_harmonics = in_.avc.harmonic.num_harmonics;
    results.estimate = in_.avc.estimate;
    results.points = box.size();
    results.truncation_not_settled_points = truncation_open;
    results.weights = in_.avc.weights;
    double& smallest_robust = results.smallest_robust_effort_weight_m2_A2;
    for (std::size_t w = 0; w < nw; ++w) {
      const robust::AvcWeights& aw = in_.avc.weights[w];
      const bool robust = s.sigma[w] < 1.0;
      if (robust && !(smallest_robust <= aw.effort)) smallest_robust = aw.effort;
    }
    context.results() = ToJson(results);
    if (s.unsteady_points > 0) {
      context.Warn("no_steady_state", std::to_string(s.unsteady_points) +
                                          " operating points have no steady state (the PID loop "
                                          "is not stable there): sigma is infinite");
    }
    if (truncation_open > 0) {
      context.Warn("truncation", std::to_string(truncation_open) +
                                     " points did not settle in the state truncation "
                                     "(max_balance_harmonics)");
    }
    if (!std::isfinite(smallest_robust)) {
      context.Warn("not_robust", "no effort weight of the study converges over the whole box");
    }
    return {StudyStatus::Code::kComplete,
            std::to_string(box.size()) + " points, " + std::to_string(nw) +
                " weights; smallest robustly convergent w_eff " +
                (std::isfinite(smallest_robust) ? Num(smallest_robust) + " m^2/A^2" : "none")};
  }

 private:
  // Convergence regions over misalignment × speed (Fig. 4.5), when the box has at least two of
  // each: per weight, at each (θ, Ω0) the worst ρ(Λ) over the box's torques and temperatures,
  // and the region — converges (ρ < 1 at every torque), diverges, or no steady state (the PID
  // loop is unstable at some torque). `regions.csv` and one categorical map per weight.
  void WriteConvergenceRegions(RunContext& context, const robust::OperatingBox& box,
                               const CsvTable& table) const {
    const std::size_t ns = box.speeds_rad_s.size(), nm = box.misalignments_rad.size(),
                      nt = box.torques_N_m.size(), nT = box.temperature_deviations_K.size(),
                      nw = in_.avc.weights.size();
    if (ns < 2 || nm < 2) return;
    CsvTable t;
    t.comment =
        "MHAVC convergence regions (Fig. 4.5): per (misalignment, speed) the worst rho(Lambda) "
        "over the box's torques and temperatures per weight w<i>, and region_w<i> = 1 converges "
        "(rho < 1 at every torque), 0 diverges, 0.5 no steady state (the PID loop is unstable at "
        "some torque)";
    t.columns = {"misalignment_rad", "speed_rad_s"};
    for (std::size_t w = 0; w < nw; ++w) {
      t.columns.push_back("worst_rho_w" + std::to_string(w));
      t.columns.push_back("region_w" + std::to_string(w));
    }
    for (std::size_t im = 0; im < nm; ++im) {
      for (std::size_t is = 0; is < ns; ++is) {
        std::vector<double> row{box.misalignments_rad[im], box.speeds_rad_s[is]};
        for (std::size_t w = 0; w < nw; ++w) {
          double worst = 0.0;
          bool steady = true;
          for (std::size_t iT = 0; iT < nT; ++iT) {
            for (std::size_t it = 0; it < nt; ++it) {
              const std::vector<double>& r = table.rows[((iT * nm + im) * nt + it) * ns + is];
              steady = steady && r[kAxes] == 1.0;
              const double rho = r[kAxes + kFixedOutputs + kPerWeight * w];
              if (!(rho <= worst)) worst = rho;  // NaN (no steady state) propagates
            }
          }
          row.push_back(worst);
          row.push_back(!steady ? 0.5 : worst < 1.0 ? 1.0 : 0.0);
        }
        t.rows.push_back(std::move(row));
      }
    }
    context.output().WriteTable("regions.csv", t);
    for (std::size_t w = 0; w < nw; ++w) {
      PlotSpec p;
      p.kind = "heatmap";
      p.file = "regions_w" + std::to_string(w) + ".png";
      p.csv = "regions.csv";
      p.title = "MHAVC convergence regions, w_eff = " + Num(in_.avc.weights[w].effort * 1e12) +
                " µm²/A², " + Num(box.torques_N_m.front()) + " ≤ T_L ≤ " +
                Num(box.torques_N_m.back()) + " N·m";
      p.x = "speed_rad_s";
      p.x_scale = kRadSToRpm;
      p.xlabel = "shaft speed [RPM]";
      p.y = {"misalignment_rad", "region_w" + std::to_string(w)};
      p.y_scales = {kRadToDeg, 1.0};
      p.ylabel = "misalignment θ [deg]";
      p.clabel = "MHAVC convergence";
      p.categories = nlohmann::json::array(
          {{{"value", 0}, {"label", "diverges (ρ ≥ 1)"}, {"color", "#d62728"}},
           {{"value", 0.5}, {"label", "no steady state"}, {"color", "#7f7f7f"}},
           {{"value", 1}, {"label", "converges (ρ < 1)"}, {"color", "#2ca02c"}}});
      context.output().AddPlot(p);
    }
  }

  // ρ(Λ) vs speed, one plot per (torque, misalignment, temperature) case, one line per weight.
  void WriteRhoPlots(RunContext& context, const robust::OperatingBox& box,
                     const CsvTable& table) const {
    const std::size_t nw = in_.avc.weights.size(), ns = box.speeds_rad_s.size();
    if (ns < 2) return;  // one speed: nothing to draw against speed (see the peaks instead)
    for (std::size_t c = 0; c < box.num_cases(); ++c) {
      CsvTable slice;
      slice.columns = {"speed_rad_s"};
      for (std::size_t w = 0; w < nw; ++w) slice.columns.push_back("rho_w" + std::to_string(w));
      for (std::size_t k = 0; k < ns; ++k) {
        const std::vector<double>& row = table.rows[c * ns + k];
        std::vector<double> v{row[3]};
        for (std::size_t w = 0; w < nw; ++w)
          v.push_back(row[kAxes + kFixedOutputs + kPerWeight * w]);
        slice.rows.push_back(v);
      }
      const robust::DrivelineOperatingPoint p = box.Point(c * ns);
      const double deg = std::hypot(p.misalignment_v_rad, p.misalignment_w_rad) * kRadToDeg;
      const std::string tag = "rho_T" + Num(p.load_torque_N_m) + "_deg" + Num(deg) +
                              (ManyTemperatures(box) ? "_dT" + Num(p.temperature_deviation_K) : "");
      slice.comment = "MHAVC convergence metric rho(Lambda) (Eq. 4.31) vs speed";
      context.output().WriteTable(tag + ".csv", slice);
      PlotSpec plot;
      plot.file = tag + ".png";
      plot.csv = tag + ".csv";
      plot.title =
          "MHAVC convergence ρ(Λ): T_L = " + Num(p.load_torque_N_m) + " N·m, θ = " + Num(deg) + "°";
      plot.x = "speed_rad_s";
      plot.x_scale = kRadSToRpm;
      plot.xlabel = "shaft speed [RPM]";
      plot.ylabel = "ρ(Λ) [-] (< 1 converges)";
      for (std::size_t w = 0; w < nw; ++w) {
        plot.y.push_back("rho_w" + std::to_string(w));
        plot.labels.push_back("w_eff = " + Num(in_.avc.weights[w].effort * 1e12) + " µm²/A²");
      }
      plot.hlines = nlohmann::json::array({{{"value", 1.0}, {"label", "divergence above"}}});
      context.output().AddPlot(plot);
      WriteLevelPlots(context, table, c, ns, p, deg, tag.substr(4));
    }
  }

  // Converged RMS vibration and control current vs speed of one case against PID alone (Figs.
  // 4.9–4.10): `levels_<case>.csv` and two plots. Points without a steady state are NaN (gaps).
  void WriteLevelPlots(RunContext& context, const CsvTable& table, std::size_t c, std::size_t ns,
                       const robust::DrivelineOperatingPoint& p, double deg,
                       const std::string& tag) const {
    const std::size_t nw = in_.avc.weights.size();
    CsvTable t;
    t.columns = {"speed_rad_s", "pid_rms_vibration_m", "pid_rms_current_A"};
    for (std::size_t w = 0; w < nw; ++w) {
      t.columns.push_back("rms_vibration_m_w" + std::to_string(w));
      t.columns.push_back("rms_current_A_w" + std::to_string(w));
    }
    for (std::size_t k = 0; k < ns; ++k) {
      const std::vector<double>& row = table.rows[c * ns + k];
      std::vector<double> v{row[3], row[kAxes + 2], row[kAxes + 4]};
      for (std::size_t w = 0; w < nw; ++w) {
        const double* o = &row[kAxes + kFixedOutputs + kPerWeight * w];
        v.push_back(o[1]);
        v.push_back(o[3]);
      }
      t.rows.push_back(v);
    }
    t.comment = "converged overall RMS vibration [m] and control current [A] vs speed (Eq. 4.34)";
    const std::string name = "levels_" + tag;
    context.output().WriteTable(name + ".csv", t);
    for (int which = 0; which < 2; ++which) {
      PlotSpec plot;
      plot.file = name + (which == 0 ? "_vibration.png" : "_current.png");
      plot.csv = name + ".csv";
      plot.title = std::string(which == 0 ? "RMS vibration" : "RMS control current") +
                   " (Eq. 4.34): T_L = " + Num(p.load_torque_N_m) + " N·m, θ = " + Num(deg) + "°";
      plot.x = "speed_rad_s";
      plot.x_scale = kRadSToRpm;
      plot.xlabel = "shaft speed [RPM]";
      plot.ylabel = which == 0 ? "RMS vibration [µm]" : "RMS control current [A]";
      const double scale = which == 0 ? 1e6 : 1.0;
      plot.y.push_back(which == 0 ? "pid_rms_vibration_m" : "pid_rms_current_A");
      plot.labels.push_back("PID alone");
      plot.styles.push_back("k--");
      plot.y_scales.push_back(scale);
      for (std::size_t w = 0; w < nw; ++w) {
        plot.y.push_back((which == 0 ? "rms_vibration_m_w" : "rms_current_A_w") +
                         std::to_string(w));
        plot.labels.push_back("PID + MHAVC, w_eff = " + Num(in_.avc.weights[w].effort * 1e12) +
                              " µm²/A²");
        plot.styles.push_back("");
        plot.y_scales.push_back(scale);
      }
      plot.logy = true;
      context.output().AddPlot(plot);
    }
  }

  // Harmonic amplitudes at one AMB vs speed per case, PID alone against PID + MHAVC (Figs.
  // 4.11–4.12): `harmonics_<case>.csv` and per harmonic a vibration and a current plot.
  void WriteHarmonicPlots(RunContext& context, const robust::OperatingBox& box,
                          const CsvTable& table, std::size_t harmonics_from) const {
    const std::size_t nw = in_.avc.weights.size(), ns = box.speeds_rad_s.size();
    const int nh = in_.avc.harmonic.num_harmonics;
    const std::string amb = driveline_.spec().ambs[*in_.harmonics_amb].name;
    for (std::size_t c = 0; c < box.num_cases(); ++c) {
      CsvTable t;
      t.columns = {"speed_rad_s"};
      const std::size_t first = kAxes + harmonics_from;
      for (std::size_t j = 0; j < 2 * static_cast<std::size_t>(nh) * (nw + 1); ++j) {
        t.columns.push_back(table.columns[first + j]);
      }
      for (std::size_t k = 0; k < ns; ++k) {
        const std::vector<double>& row = table.rows[c * ns + k];
        std::vector<double> v{row[3]};
        v.insert(v.end(), row.begin() + static_cast<std::ptrdiff_t>(first),
                 row.begin() + static_cast<std::ptrdiff_t>(first + t.columns.size() - 1));
        // No converged state where the weight's MHAVC diverges: NaN (a gap in the plots).
        for (std::size_t w = 0; w < nw; ++w) {
          if (Converges(row, w)) continue;
          std::fill_n(v.begin() + 1 + static_cast<std::ptrdiff_t>(2 * nh * (w + 1)), 2 * nh, kNaN);
        }
        t.rows.push_back(std::move(v));
      }
      const robust::DrivelineOperatingPoint p = box.Point(c * ns);
      const double deg = std::hypot(p.misalignment_v_rad, p.misalignment_w_rad) * kRadToDeg;
      const std::string tag = "harmonics_T" + Num(p.load_torque_N_m) + "_deg" + Num(deg) +
                              (ManyTemperatures(box) ? "_dT" + Num(p.temperature_deviation_K) : "");
      t.comment =
          "harmonic amplitudes at " + amb +
          " (the larger of its two axes) vs speed: <who>_h<k>_<quantity> is harmonic k "
          "of the steady vibration [m] or control current [A] under PID alone (pid) or "
          "PID + MHAVC with weight w<i> (Figs. 4.11-4.12); NaN where there is no steady state or "
          "the weight's MHAVC diverges (rho >= 1)";
      context.output().WriteTable(tag + ".csv", t);
      // One plot per harmonic and quantity (the figures' four panels).
      for (const char* q : {"vibration_m", "current_A"}) {
        const bool vib = std::string(q) == "vibration_m";
        for (int k = 1; k <= nh; ++k) {
          const std::string h = std::to_string(k);
          PlotSpec plot;
          plot.file = tag + (vib ? "_vibration_h" : "_current_h") + h + ".png";
          plot.csv = tag + ".csv";
          plot.title = std::string(vib ? "Vibration" : "Control current") + " harmonic " +
                       (k == 1 ? std::string("Ω0") : h + "Ω0") + " at " + amb +
                       ": T_L = " + Num(p.load_torque_N_m) + " N·m, θ = " + Num(deg) + "°";
          plot.x = "speed_rad_s";
          plot.x_scale = kRadSToRpm;
          plot.xlabel = "shaft speed [RPM]";
          plot.ylabel = vib ? "amplitude [µm]" : "amplitude [A]";
          for (std::size_t w = 0; w <= nw; ++w) {
            const std::string who = w == 0 ? "pid" : "w" + std::to_string(w - 1);
            plot.y.push_back(who + "_h" + h + "_" + q);
            plot.y_scales.push_back(vib ? 1e6 : 1.0);
            plot.styles.push_back(w == 0 ? "k--" : "C" + std::to_string(w - 1) + "-");
            plot.labels.push_back(
                w == 0 ? std::string("PID alone")
                       : "PID + MHAVC, w_eff = " + Num(in_.avc.weights[w - 1].effort * 1e12) +
                             " µm²/A²");
          }
          plot.logy = true;
          context.output().AddPlot(plot);
        }
      }
    }
  }

  // Peak vibration and control current vs misalignment at one speed, one line per torque, PID
  // alone against PID + MHAVC (Figs. 4.13–4.14), when the box has one speed and several
  // misalignments: `peaks_vs_misalignment.csv` and two plots with the backup-bearing gap and the
  // bias current. The worst over the box's temperatures.
  void WritePeaksVsMisalignment(RunContext& context, const robust::OperatingBox& box,
                                const CsvTable& table) const {
    const std::size_t ns = box.speeds_rad_s.size(), nm = box.misalignments_rad.size(),
                      nt = box.torques_N_m.size(), nT = box.temperature_deviations_K.size(),
                      nw = in_.avc.weights.size();
    if (ns != 1 || nm < 2) return;
    CsvTable t;
    t.comment = "peak vibration [m] and control current [A] vs misalignment at " +
                Num(box.speeds_rad_s.front() * kRadSToRpm) +
                " rpm per load torque T<j>, PID alone (pid) and PID + MHAVC per weight w<i>, the "
                "worst over the box's temperatures (Figs. 4.13-4.14); NaN where there is no "
                "steady state or the weight's MHAVC diverges (rho >= 1)";
    t.columns = {"misalignment_rad"};
    // Column c of the point table (after the axes) per (torque, who, quantity).
    std::vector<std::size_t> source;
    for (std::size_t it = 0; it < nt; ++it) {
      for (std::size_t w = 0; w <= nw; ++w) {
        const std::string who =
            (w == 0 ? "pid" : "w" + std::to_string(w - 1)) + "_T" + std::to_string(it);
        t.columns.push_back(who + "_peak_vibration_m");
        t.columns.push_back(who + "_peak_current_A");
        source.push_back(w == 0 ? 3 : kFixedOutputs + kPerWeight * (w - 1) + 2);
        source.push_back(w == 0 ? 5 : kFixedOutputs + kPerWeight * (w - 1) + 4);
      }
    }
    for (std::size_t im = 0; im < nm; ++im) {
      std::vector<double> v{box.misalignments_rad[im]};
      std::size_t col = 0;
      for (std::size_t it = 0; it < nt; ++it) {
        for (std::size_t j = 0; j < 2 * (nw + 1); ++j, ++col) {
          double worst = -std::numeric_limits<double>::infinity();
          for (std::size_t iT = 0; iT < nT; ++iT) {
            const std::vector<double>& r = table.rows[(iT * nm + im) * nt + it];
            const std::size_t w = j / 2;  // 0: PID alone, else weight w - 1
            const double x = w == 0 || Converges(r, w - 1) ? r[kAxes + source[col]] : kNaN;
            if (!(x <= worst)) worst = x;  // NaN (no steady state) propagates
          }
          v.push_back(worst);
        }
      }
      t.rows.push_back(std::move(v));
    }
    context.output().WriteTable("peaks_vs_misalignment.csv", t);
    const auto [gap, bias] = SmallestGapAndBias();
    for (const char* q : {"vibration_m", "current_A"}) {
      const bool vib = std::string(q) == "vibration_m";
      PlotSpec plot;
      plot.file = vib ? "peak_vibration_vs_misalignment.png" : "peak_current_vs_misalignment.png";
      plot.csv = "peaks_vs_misalignment.csv";
      plot.title = std::string(vib ? "Peak vibration" : "Peak control current") + " at " +
                   Num(box.speeds_rad_s.front() * kRadSToRpm) + " rpm (Eq. 4.35)";
      plot.x = "misalignment_rad";
      plot.x_scale = kRadToDeg;
      plot.xlabel = "misalignment θ [deg]";
      plot.ylabel = vib ? "peak vibration [µm]" : "peak control current [A]";
      for (std::size_t it = 0; it < nt; ++it) {
        for (std::size_t w = 0; w <= nw; ++w) {
          plot.y.push_back((w == 0 ? "pid" : "w" + std::to_string(w - 1)) + "_T" +
                           std::to_string(it) + "_peak_" + q);
          plot.y_scales.push_back(vib ? 1e6 : 1.0);
          plot.styles.push_back("C" + std::to_string(it) + LineStyle(w));
          plot.labels.push_back(
              "T_L = " + Num(box.torques_N_m[it]) + " N·m, " +
              (w == 0 ? std::string("PID alone")
                      : "MHAVC w_eff = " + Num(in_.avc.weights[w - 1].effort * 1e12) + " µm²/A²"));
        }
      }
      plot.hlines =
          nlohmann::json::array({{{"value", vib ? gap * 1e6 : bias},
                                  {"label", vib ? "backup-bearing gap" : "bias current"}}});
      context.output().AddPlot(plot);
    }
  }

  // Whether weight w's MHAVC converges at the point of journalled row `row` (ρ < 1; false
  // without a steady state): its converged levels exist only then.
  static bool Converges(const std::vector<double>& row, std::size_t w) {
    return row[kAxes + kFixedOutputs + kPerWeight * w] < 1.0;
  }

  // Line style of PID alone (w = 0: dashed) and of the weights (solid, dotted, dash-dotted, …).
  static std::string LineStyle(std::size_t w) {
    static constexpr const char* kStyles[] = {"-", ":", "-."};
    return w == 0 ? "--" : kStyles[(w - 1) % 3];
  }

  // The limits the thesis draws (Figs. 4.7-4.8, 4.13-4.14): the smallest backup-bearing gap [m]
  // and bias current [A] of the AMBs.
  std::pair<double, double> SmallestGapAndBias() const {
    double gap = std::numeric_limits<double>::infinity(), bias = gap;
    for (const robust::AmbSite& a : driveline_.spec().ambs) {
      gap = std::min(gap, a.amb.backup_gap_m);
      bias = std::min(bias, a.amb.bias_current_A);
    }
    return {gap, bias};
  }

  static bool ManyTemperatures(const robust::OperatingBox& box) {
    return box.temperature_deviations_K.size() > 1;
  }

  // σ and the worst levels per weight (Figs. 4.6–4.8).
  void WriteWeightTable(RunContext& context, const robust::AvcBoxResult& s) const {
    CsvTable t;
    t.columns = {"effort_weight_m2_A2",
                 "sigma",
                 "worst_rms_vibration_m",
                 "worst_peak_vibration_m",
                 "worst_rms_current_A",
                 "worst_peak_current_A",
                 "pid_worst_rms_vibration_m",
                 "pid_worst_rms_current_A",
                 "pid_worst_peak_vibration_m",
                 "pid_worst_peak_current_A",
                 "worst_peak_coil_voltage_V",
                 "worst_peak_slew_rate_A_per_s",
                 "worst_peak_coil_power_W",
                 "worst_amplifier_limit_ratio",
                 "worst_peak_motional_voltage_V",
                 "pid_worst_peak_coil_voltage_V",
                 "pid_worst_peak_slew_rate_A_per_s",
                 "pid_worst_peak_coil_power_W",
                 "pid_worst_amplifier_limit_ratio",
                 "pid_worst_peak_motional_voltage_V"};
    bool positive = true;
    for (std::size_t w = 0; w < in_.avc.weights.size(); ++w) {
      const double e = in_.avc.weights[w].effort;
      positive = positive && e > 0;
      t.rows.push_back({e,
                        s.sigma[w],
                        s.worst_rms_vibration_m[w],
                        s.worst_peak_vibration_m[w],
                        s.worst_rms_current_A[w],
                        s.worst_peak_current_A[w],
                        s.pid_worst_rms_vibration_m,
                        s.pid_worst_rms_current_A,
                        s.pid_worst_peak_vibration_m,
                        s.pid_worst_peak_current_A,
                        s.worst_peak_coil_voltage_V[w],
                        s.worst_peak_slew_rate_A_s[w],
                        s.worst_peak_coil_power_W[w],
                        s.worst_amplifier_limit_ratio[w],
                        s.worst_peak_motional_voltage_V[w],
                        s.pid_worst_peak_coil_voltage_V,
                        s.pid_worst_peak_slew_rate_A_s,
                        s.pid_worst_peak_coil_power_W,
                        s.pid_worst_amplifier_limit_ratio,
                        s.pid_worst_peak_motional_voltage_V});
    }
    t.comment =
        "MHAVC robust convergence sigma (Eq. 4.33) and worst converged levels over the box "
        "per effort weight, the coil drive's included (coil voltage with the motional term [V], "
        "slew rate [A/s], coil power [W], ratio to the amplifier's stated limits [-], the "
        "motional voltage's own peak [V]); PID alone for comparison";
    context.output().WriteTable("avc_weights.csv", t);
    if (in_.avc.weights.size() < 2) return;
    PlotSpec sigma;
    sigma.file = "sigma_vs_effort_weight.png";
    sigma.csv = "avc_weights.csv";
    sigma.title = "MHAVC robust convergence σ over the box (Eq. 4.33)";
    sigma.x = "effort_weight_m2_A2";
    sigma.x_scale = 1e12;
    sigma.xlabel = "effort weight w_eff [µm²/A²]";
    sigma.ylabel = "σ [-] (< 1: robust convergence)";
    sigma.y = {"sigma"};
    sigma.logx = positive;
    sigma.hlines = nlohmann::json::array({{{"value", 1.0}, {"label", "σ = 1"}}});
    context.output().AddPlot(sigma);
    PlotSpec levels = sigma;
    levels.file = "vibration_vs_effort_weight.png";
    levels.title = "Worst converged RMS and peak vibration over the box (Eq. 4.34-4.35)";
    levels.ylabel = "vibration [µm]";
    levels.y = {"worst_rms_vibration_m", "worst_peak_vibration_m", "pid_worst_rms_vibration_m",
                "pid_worst_peak_vibration_m"};
    levels.y_scales = {1e6, 1e6, 1e6, 1e6};
    levels.labels = {"RMS, PID + MHAVC", "peak, PID + MHAVC", "RMS, PID alone", "peak, PID alone"};
    levels.styles = {"", "", "k--", "k:"};
    const auto [gap, bias] = SmallestGapAndBias();
    levels.hlines =
        nlohmann::json::array({{{"value", gap * 1e6}, {"label", "backup-bearing gap"}}});
    context.output().AddPlot(levels);
    PlotSpec current = levels;
    current.file = "current_vs_effort_weight.png";
    current.title = "Worst converged RMS and peak control current over the box";
    current.ylabel = "control current [A]";
    current.y = {"worst_rms_current_A", "worst_peak_current_A", "pid_worst_rms_current_A",
                 "pid_worst_peak_current_A"};
    current.y_scales = {1.0, 1.0, 1.0, 1.0};
    current.hlines = nlohmann::json::array({{{"value", bias}, {"label", "bias current"}}});
    context.output().AddPlot(current);
  }

  Inputs in_;
  robust::NcvAmbDriveline driveline_;
};

class AvcKind final : public StudyKind {
 public:
  std::string name() const override { return "avc"; }
  std::string summary() const override {
    return "Configuration I under PID + MHAVC: harmonic-balance steady state, convergence "
           "rho(Lambda) per operating point, robust convergence sigma and converged RMS/peak "
           "vibration and current per effort weight (Figs. 4.4-4.8) and the coil drive they ask "
           "for (coil voltage with the motional term, slew rate, coil power vs the amplifier's "
           "stated limits), RMS levels and harmonics vs speed (Figs. 4.9-4.12), peaks vs "
           "misalignment at one speed (Figs. 4.13-4.14)";
  }
  std::string needs() const override {
    return "[driveline]?, [controller] as amb_ncv_robust (Configuration I or a driveline file\n"
           "      with [ncv])\n"
           "[box] speed_rpm (> 0), load_torque_Nm, misalignment_deg, temperature_deviation_degF?,\n"
           "      misalignment_plane_deg, refine_speeds (default false)\n"
           "[avc] effort_weight_um2_A2 or effort_weight_m2_A2 (array, >= 0), performance_weight\n"
           "      (default 1), num_harmonics (default 4), max_balance_harmonics (default 24),\n"
           "      estimate (standstill_plant (default) | nominal_at_speed: where T-hat comes "
           "from),\n"
           "      truncation_tolerance (default 1e-6), harmonics_at_amb (an AMB's name: its\n"
           "      harmonic amplitudes vs speed, Figs. 4.11-4.12)\n"
           "[imbalance]? midspan_eccentricity_m or grade_mm_s, segment_phases_deg\n"
           "[floquet]? multiplier_tolerance, method (the stability check of every point)";
  }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    Inputs in;
    in.driveline = ReadNcvAmbDriveline(root, &in.controller);
    const Table b = root.Subtable("box");
    in.box = ReadOperatingBox(b, &in.refine_speeds);
    if (!b.Has("refine_speeds")) in.refine_speeds = false;
    if (!(in.box.speeds_rad_s.front() > 0)) {
      b.Fail("speed_rpm", "every speed must be > 0: harmonics of a standing shaft do not exist");
    }
    const Table a = root.Subtable("avc");
    const bool um = a.Has("effort_weight_um2_A2"), m = a.Has("effort_weight_m2_A2");
    if (um == m) {
      a.Fail("effort_weight_um2_A2",
             "give the effort weights w_eff once, as effort_weight_um2_A2 (the thesis's Ch. 4 "
             "unit, micrometre^2 per ampere^2) or effort_weight_m2_A2");
    }
    const std::vector<double> efforts =
        um ? a.Quantities("effort_weight_um2_A2", unit::kSquareMicrometrePerSquareAmpere,
                          Range::Closed(0, 1e20))
           : a.Quantities("effort_weight_m2_A2", unit::kSquareMetrePerSquareAmpere,
                          Range::Closed(0, 1e8));
    const double perf = a.Number("performance_weight", Range::Positive(), 1.0);
    in.avc.weights.clear();
    for (double e : efforts) in.avc.weights.push_back({perf, e});
    in.avc.estimate = a.Choice("estimate", {"standstill_plant", "nominal_at_speed"},
                               "standstill_plant") == "nominal_at_speed"
                          ? robust::AvcEstimate::kNominalAtSpeed
                          : robust::AvcEstimate::kStandstillPlant;
    in.avc.harmonic.num_harmonics = static_cast<int>(a.Integer("num_harmonics", 1, 16, 4));
    in.avc.harmonic.max_balance_harmonics = static_cast<int>(
        a.Integer("max_balance_harmonics", in.avc.harmonic.num_harmonics, 200, 24));
    in.avc.harmonic.relative_tolerance =
        a.Number("truncation_tolerance", Range::Closed(1e-14, 0.1), 1e-6);
    if (const auto im = root.OptionalSubtable("imbalance")) {
      if (im->Has("uniform_speeds")) {
        im->Fail("uniform_speeds", "the avc kind evaluates the imbalance at the box's speeds only");
      }
      control::SynchronousSweepOptions unused;
      ReadReferenceImbalance(*im, in.box.speeds_rad_s.back(), &in.imbalance, &unused, nullptr);
    }
    if (const auto f = root.OptionalSubtable("floquet")) {
      ReadFloquetOptions(*f, &in.avc.harmonic.floquet);
    }
    if (a.Has("harmonics_at_amb")) {
      const std::string name = a.String("harmonics_at_amb");
      std::string names;
      for (std::size_t i = 0; i < in.driveline.ambs.size(); ++i) {
        if (in.driveline.ambs[i].name == name) in.harmonics_amb = i;
        names += (i ? ", " : "") + in.driveline.ambs[i].name;
      }
      if (!in.harmonics_amb) {
        a.Fail("harmonics_at_amb",
               "no AMB is named \"" + name + "\" (the driveline's: " + names + ")");
      }
    }
    std::string error;
    if (!in.avc.IsValid(&error)) a.Fail("effort_weight_um2_A2", error);
    return std::make_unique<AvcStudy>(std::move(in));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeAvcStudyKind() { return std::make_unique<AvcKind>(); }

}  // namespace design::study
