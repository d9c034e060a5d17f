// The `amb_ncv_robust` study: Configuration I (thesis Ch. 4) — the AH-64 driveline on three AMBs
// with U-joint couplings under decentralised PID control (design/robust/ncv_amb_driveline.h):
// the nominal closed-loop modal summary (Table 4.6), the robust stability of one design over the
// operating box (Eq. 4.26–4.29: verdict per point, S, the worst Floquet exponent and where it
// is), and S and the margin mapped over (k_p, k_d) at fixed k_I (Fig. 4.3), with the robust
// region's intervals and the levitation limit.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "design/control/levitation.h"
#include "design/core/units.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"
#include "design/study/kinds.h"
#include "design/study/results/amb_ncv_robust.h"
#include "design/study/sweep.h"
#include "ncv_amb_input.h"

namespace design::study {
namespace {

using units::kPi;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kRadSToRpm = 60.0 / (2 * kPi);

struct Inputs {
  robust::NcvAmbDrivelineSpec driveline = study::ConfigurationOneSpec();
  control::AxisControllerOptions controller{};
  robust::OperatingBox box{};
  bool refine_speeds{true};
  floquet::FloquetOptions floquet{};
  bool map{false};
  std::vector<double> map_kp, map_kd;
  bool map_verdict_only{false};
  bool map_trace_boundary{false};
  double map_trace_tolerance{0.02};
  // Model variants evaluated on the same box: retained modes, sensor offset.
  std::vector<int> variant_modes;
  std::vector<double> variant_sensor_offsets_m;
};

// One model variant of the design point (retained modes or sensor offset changed).
struct Variant {
  std::string label;
  int modes{0};
  double sensor_offset_m{0.0};
};

std::vector<double> Respace(const std::vector<double>& v, bool log) {
  if (!log || v.size() < 2) return v;
  std::vector<double> out(v.size());
  const double a = std::log(v.front()), b = std::log(v.back());
  for (std::size_t i = 0; i < v.size(); ++i) {
    out[i] = std::exp(a + (b - a) * static_cast<double>(i) / static_cast<double>(v.size() - 1));
  }
  return out;
}

class AmbNcvRobustStudy final : public PreparedStudy {
 public:
  explicit AmbNcvRobustStudy(Inputs in) : in_(std::move(in)), driveline_(in_.driveline) {}

  StudyStatus Run(RunContext& context) const override {
    AmbNcvRobustStudyResults results;
    const control::AmbFeedback fb = control::UniformFeedback(driveline_.ambs(), in_.controller);
    results.fe_dofs = driveline_.fe_model().num_dofs();
    results.modes = driveline_.num_modes();
    results.highest_retained_frequency_rad_s = driveline_.basis_frequencies_rad_s().maxCoeff();
    results.first_truncated_frequency_rad_s = driveline_.first_truncated_frequency_rad_s();
    results.closed_loop_states = 2 * driveline_.num_modes() + 6;
    results.table_4_6 = WriteModalSummary(context, fb);
    const control::LevitationLimit lev =
        control::FindLevitationLimit(driveline_.NominalPlant(0.0).stiffness, driveline_.ambs());
    results.levitation_limit_kp_A_m = lev.kp_A_m;
    if (in_.controller.pid.kp_A_m < lev.kp_A_m) {
      // Below the limit the static stiffness is indefinite: every point is unstable, and S = 0
      // says so without saying why.
      context.Warn("below_levitation_limit",
                   "kp = " + std::to_string(in_.controller.pid.kp_A_m) +
                       " A/m is below the levitation limit " + std::to_string(lev.kp_A_m) +
                       " A/m: the shaft does not levitate, so no operating point can be stable");
    }

    robust::OperatingBox box = in_.box;
    if (in_.refine_speeds) {
      box.speeds_rad_s = robust::RefineSpeedsAtCombinations(driveline_, fb, box.speeds_rad_s);
    }
    context.progress().Note("operating box: " + std::to_string(box.speeds_rad_s.size()) +
                            " speeds x " + std::to_string(box.torques_N_m.size()) + " torques x " +
                            std::to_string(box.misalignments_rad.size()) + " misalignments");
    const robust::OperatingBoxKinematics kin =
        robust::ComputeBoxKinematics(driveline_, box, context.options().parallelism);

    // 1. The design point over the box, one sweep point per operating point.
    SweepSpec spec{"design_point",
                   Grid({{"temperature_deviation_K", box.temperature_deviations_K},
                         {"misalignment_rad", box.misalignments_rad},
                         {"load_torque_N_m", box.torques_N_m},
                         {"speed_rad_s", box.speeds_rad_s}}),
                   {"max_real_exponent_per_s", "unstable", "floquet_steps"}};
    // The gain map starts every design at the design point's worst box point.
    spec.whole_in_every_shard = in_.map;
    spec.relative_cost = [&box](const std::vector<double>& p, std::size_t) {
      return ConfigurationOnePointCost(box.Point(BoxIndex(box, p[3], p[2], p[1], p[0])));
    };
    const SweepResult r = Sweep<robust::StabilityWorkspace>(
        context, spec, [] { return robust::StabilityWorkspace{}; },
        [&](const std::vector<double>& p, std::size_t, robust::StabilityWorkspace& ws) {
          const std::size_t index = BoxIndex(box, p[3], p[2], p[1], p[0]);
          const robust::DrivelinePeriodicPlant plant =
              driveline_.Plant(box.Point(index), kin.cases[box.CaseOf(index)]);
          const robust::PointStability s =
              robust::EvaluatePointStability(plant, fb, in_.floquet, &ws);
          return std::vector<double>{s.max_real_exponent_per_s,
                                     s.verdict == floquet::Verdict::kStable ? 0.0 : 1.0,
                                     static_cast<double>(s.steps)};
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    std::vector<double> exponents(box.size(), std::nan(""));
    std::vector<bool> stable(box.size(), false);
    for (const std::vector<double>& v : r.table.rows) {
      const std::size_t index = BoxIndex(box, v[3], v[2], v[1], v[0]);
      exponents[index] = v[4];
      stable[index] = v[5] == 0.0;
    }
    results.design_stability = robust::SummarizeRobustStability(box, std::move(exponents), stable);
    const robust::RobustStabilityResult& summary = results.design_stability;
    results.design_worst_point = box.Point(summary.worst_point);
    results.design_pid = in_.controller.pid;
    results.design_points = r.table.rows.size();
    const double worst = summary.worst_exponent_per_s;
    const double index_s = summary.index;
    CsvTable t = r.table;
    t.comment =
        "Floquet stability of the design point over the operating box (Eq. 4.28); "
        "unstable = 1 where rho(Phi(T)) >= 1";
    context.output().WriteTable("design_point.csv", t);
    for (std::size_t it = 0; it < box.torques_N_m.size();
         it += std::max<std::size_t>(1, box.torques_N_m.size() - 1)) {
      // Per extreme torque: exponent over speed and misalignment (at the first temperature).
      CsvTable slice;
      slice.columns = {"speed_rad_s", "misalignment_rad", "max_real_exponent_per_s"};
      for (const std::vector<double>& v : r.table.rows) {
        if (v[2] == box.torques_N_m[it] && v[0] == box.temperature_deviations_K.front()) {
          slice.rows.push_back({v[3], v[1], v[4]});
        }
      }
      const std::string tag =
          "design_point_T" + std::to_string(static_cast<int>(box.torques_N_m[it]));
      context.output().WriteTable(tag + ".csv", slice);
      PlotSpec p;
      p.kind = "heatmap";
      p.file = tag + ".png";
      p.title = "max Re λ of the design point, T_L = " +
                std::to_string(static_cast<int>(box.torques_N_m[it])) + " N·m";
      p.csv = tag + ".csv";
      p.x = "speed_rad_s";
      p.x_scale = kRadSToRpm;
      p.y = {"misalignment_rad", "max_real_exponent_per_s"};
      p.y_scales = {kRadToDeg, 1.0};
      p.xlabel = "shaft speed [RPM]";
      p.ylabel = "misalignment θ [deg]";
      p.clabel = "max Re λ [1/s]";
      p.center = 0.0;  // stable below zero
      context.output().AddPlot(p);
      if (box.torques_N_m.size() == 1) break;
    }

    // The variants and the gain map read nothing of each other: a shard does its slice of each
    // in one go.
    StudyStatus pending;
    if (!in_.variant_modes.empty() || !in_.variant_sensor_offsets_m.empty()) {
      const StudyStatus s = RunVariants(context, kin, &results);
      if (!ContinueAfter(context, s, &pending)) return pending;
    }
    if (in_.map) {
      const StudyStatus s = RunMap(context, kin, lev.kp_A_m, summary.worst_point, &results);
      if (!ContinueAfter(context, s, &pending)) return pending;
    }
    if (pending.code != StudyStatus::Code::kComplete) return pending;
    context.results() = ToJson(results);
    return {StudyStatus::Code::kComplete,
            "S = " + std::to_string(index_s) + ", worst exponent " + std::to_string(worst) +
                " 1/s over " + std::to_string(r.table.rows.size()) + " operating points"};
  }

 private:
  static std::size_t Find(const std::vector<double>& axis, double v) {
    return static_cast<std::size_t>(std::find(axis.begin(), axis.end(), v) - axis.begin());
  }
  static std::size_t BoxIndex(const robust::OperatingBox& box, double speed, double torque,
                              double mis, double temperature) {
    const std::size_t ns = box.speeds_rad_s.size(), nt = box.torques_N_m.size(),
                      nm = box.misalignments_rad.size();
    return Find(box.speeds_rad_s, speed) +
           ns * (Find(box.torques_N_m, torque) +
                 nt * (Find(box.misalignments_rad, mis) +
                       nm * Find(box.temperature_deviations_K, temperature)));
  }

  // Writes table_4_6.csv and returns the modes it lists.
  std::vector<robust::NominalMode> WriteModalSummary(RunContext& context,
                                                     const control::AmbFeedback& fb) const {
    CsvTable t;
    t.comment =
        "Nominal closed-loop natural frequencies (thesis Table 4.6): Omega = 0, no torque, "
        "aligned; kind 0 = bending pair, 1 = torsion, 2 = axial (by the basis modes' energy "
        "fractions)";
    t.columns = {"kind", "frequency_Hz", "damping_ratio"};
    std::vector<robust::NominalMode> modes = robust::NominalModalSummary(driveline_, fb);
    for (const robust::NominalMode& m : modes) {
      t.rows.push_back({m.kind == "torsion" ? 1.0
                        : m.kind == "axial" ? 2.0
                                            : 0.0,
                        m.frequency_hz, m.damping_ratio});
    }
    context.output().WriteTable("table_4_6.csv", t);
    return modes;
  }

  // The design point's verdict, S and worst exponent over the same box for model variants:
  // how the verdict depends on the retained modes and on the sensor (non-collocation) offset.
  StudyStatus RunVariants(RunContext& context, const robust::OperatingBoxKinematics& kin,
                          AmbNcvRobustStudyResults* results) const {
    std::vector<Variant> variants;
    const double base_offset = in_.driveline.ambs.front().amb.sensor_offset_m;
    for (int m : in_.variant_modes) {
      variants.push_back({"modes " + std::to_string(m), m, base_offset});
    }
    for (double o : in_.variant_sensor_offsets_m) {
      variants.push_back(
          {"sensor offset " + std::to_string(o * 1e3) + " mm", in_.driveline.num_modes, o});
    }
    std::vector<std::unique_ptr<robust::NcvAmbDriveline>> models;
    for (const Variant& v : variants) {
      robust::NcvAmbDrivelineSpec spec = in_.driveline;
      spec.num_modes = v.modes;
      for (robust::AmbSite& site : spec.ambs) site.amb.sensor_offset_m = v.sensor_offset_m;
      models.push_back(std::make_unique<robust::NcvAmbDriveline>(spec));
    }
    const robust::OperatingBox& box = kin.box;
    std::vector<double> vindex(variants.size()), pindex(box.size());
    for (std::size_t i = 0; i < vindex.size(); ++i) vindex[i] = static_cast<double>(i);
    for (std::size_t i = 0; i < pindex.size(); ++i) pindex[i] = static_cast<double>(i);
    SweepSpec spec{"variants",
                   Grid({{"variant", vindex}, {"box_point", pindex}}),
                   {"max_real_exponent_per_s", "unstable"}};
    spec.relative_cost = [&box](const std::vector<double>& p, std::size_t) {
      return ConfigurationOnePointCost(box.Point(static_cast<std::size_t>(p[1])));
    };
    const SweepResult r = Sweep<robust::StabilityWorkspace>(
        context, spec, [] { return robust::StabilityWorkspace{}; },
        [&](const std::vector<double>& p, std::size_t, robust::StabilityWorkspace& ws) {
          const auto v = static_cast<std::size_t>(p[0]);
          const auto i = static_cast<std::size_t>(p[1]);
          const robust::NcvAmbDriveline& d = *models[v];
          const control::AmbFeedback fb = control::UniformFeedback(d.ambs(), in_.controller);
          const robust::PointStability s = robust::EvaluatePointStability(
              d.Plant(box.Point(i), kin.cases[box.CaseOf(i)]), fb, in_.floquet, &ws);
          return std::vector<double>{s.max_real_exponent_per_s,
                                     s.verdict == floquet::Verdict::kStable ? 0.0 : 1.0};
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    CsvTable t;
    t.comment =
        "Design point over the same box for model variants (retained modes, sensor "
        "offset): levitation limit, S (Eq. 4.29), worst exponent and where";
    t.columns = {"variant",
                 "modes",
                 "sensor_offset_m",
                 "highest_retained_frequency_Hz",
                 "levitation_limit_kp_A_m",
                 "robust_stability_index_S",
                 "unstable_points",
                 "worst_exponent_per_s",
                 "worst_speed_rad_s",
                 "worst_load_torque_N_m",
                 "worst_misalignment_rad"};
    std::vector<AmbNcvVariantResult>& list = results->variants.emplace();
    for (std::size_t v = 0; v < variants.size(); ++v) {
      std::vector<double> exponents(box.size(), std::nan(""));
      std::vector<bool> stable(box.size(), false);
      for (const std::vector<double>& row : r.table.rows) {
        if (static_cast<std::size_t>(row[0]) != v) continue;
        const auto i = static_cast<std::size_t>(row[1]);
        exponents[i] = row[2];
        stable[i] = row[3] == 0.0;
      }
      AmbNcvVariantResult& out = list.emplace_back();
      out.stability = robust::SummarizeRobustStability(box, std::move(exponents), stable);
      const robust::RobustStabilityResult& summary = out.stability;
      const double s_index = summary.index, worst = summary.worst_exponent_per_s;
      const std::size_t unstable = summary.unstable_count;
      const robust::NcvAmbDriveline& d = *models[v];
      const double lev =
          control::FindLevitationLimit(d.NominalPlant(0.0).stiffness, d.ambs()).kp_A_m;
      const robust::DrivelineOperatingPoint wp = box.Point(summary.worst_point);
      const double f_hi = d.basis_frequencies_rad_s().maxCoeff() / (2 * kPi);
      t.rows.push_back({static_cast<double>(v), static_cast<double>(variants[v].modes),
                        variants[v].sensor_offset_m, f_hi, lev, s_index,
                        static_cast<double>(unstable), worst, wp.speed_rad_s, wp.load_torque_N_m,
                        std::hypot(wp.misalignment_v_rad, wp.misalignment_w_rad)});
      out.label = variants[v].label;
      out.modes = variants[v].modes;
      out.sensor_offset_m = variants[v].sensor_offset_m;
      out.highest_retained_frequency_Hz = f_hi;
      out.levitation_limit_kp_A_m = lev;
      out.worst_point = wp;
    }
    context.output().WriteTable("variants.csv", t);
    return {StudyStatus::Code::kComplete, ""};
  }

  // `hint`: the design point's worst box point, tried first by every design (the same for all,
  // so the map and its cost column do not depend on the thread count).
  StudyStatus RunMap(RunContext& context, const robust::OperatingBoxKinematics& kin,
                     double levitation_kp, std::size_t hint,
                     AmbNcvRobustStudyResults* results) const {
    SweepSpec spec{
        "gain_map",
        Grid({{"kp_A_m", in_.map_kp}, {"kd_A_s_m", in_.map_kd}}),
        {"robust_stability_index_S", "worst_exponent_per_s", "robust", "points_evaluated"}};
    struct Ws {
      robust::StabilityWorkspace stability;
    };
    // Every box point of a design is a journalled part: an interrupted map resumes in the
    // middle of its designs.
    const SweepResult r = SweepInParts<Ws>(
        context, spec, [] { return Ws{}; },
        [&](const std::vector<double>& p, std::size_t, Ws& ws, PointParts& parts) {
          control::AxisControllerOptions c = in_.controller;
          c.pid.kp_A_m = p[0];
          c.pid.kd_A_s_m = p[1];
          const control::AmbFeedback fb = control::UniformFeedback(driveline_.ambs(), c);
          // Each design over its own box: the speed axis refined at ITS combination speeds.
          const robust::OperatingBoxKinematics own = robust::DesignBoxKinematics(
              driveline_, fb, kin,
              in_.refine_speeds ? in_.box.speeds_rad_s : std::vector<double>{});
          robust::RobustStabilityOptions ro;
          ro.floquet = in_.floquet;
          ro.decide_verdicts_first = true;  // S and margin as brute force, cheaper
          ro.stop_at_first_unstable = in_.map_verdict_only;
          ro.first_point_hint = robust::CorrespondingPoint(kin.box, hint, own.box);
          const robust::RobustStabilityResult rr =
              JournalledRobustStability(driveline_, own, fb, ro, &ws.stability, &parts);
          const double nan = std::nan("");
          return std::vector<double>{
              rr.complete ? rr.index : nan, rr.complete ? rr.worst_exponent_per_s : nan,
              rr.robustly_stable ? 1.0 : 0.0, static_cast<double>(rr.evaluated)};
        });
    // The boundary trace reads nothing of the map: in a shard it runs after the map's slice.
    StudyStatus pending;
    if (!r.complete && !ContinueAfter(context, IncompleteStatus(context, spec, r), &pending)) {
      return pending;
    }
    if (in_.map_trace_boundary) {
      const StudyStatus s = TraceBoundary(context, kin, levitation_kp, results);
      if (!ContinueAfter(context, s, &pending)) return pending;
    }
    if (!r.complete) return pending;
    CsvTable t = r.table;
    t.comment =
        "Robust stability index S (Eq. 4.29) and worst Floquet exponent over the box per "
        "(kp, kd) design at kI = " +
        std::to_string(in_.controller.pid.ki_A_m_s);
    context.output().WriteTable("gain_map.csv", t);
    // Robust region: the bounding intervals of the S = 1 designs.
    double kp_lo = HUGE_VAL, kp_hi = -HUGE_VAL, kd_lo = HUGE_VAL, kd_hi = -HUGE_VAL;
    std::size_t robust_count = 0;
    for (const std::vector<double>& v : r.table.rows) {
      if (v[4] != 1.0) continue;
      ++robust_count;
      kp_lo = std::min(kp_lo, v[0]);
      kp_hi = std::max(kp_hi, v[0]);
      kd_lo = std::min(kd_lo, v[1]);
      kd_hi = std::max(kd_hi, v[1]);
    }
    results->gain_map =
        AmbNcvGainMapRegion{r.table.rows.size(), robust_count, {kp_lo, kp_hi}, {kd_lo, kd_hi}};
    for (const char* col : {"robust_stability_index_S", "worst_exponent_per_s"}) {
      PlotSpec p;
      p.kind = "heatmap";
      p.file = std::string("gain_map_") + (col[0] == 'r' ? "S" : "margin") + ".png";
      p.title =
          std::string(col[0] == 'r' ? "Robust stability index S" : "Worst Floquet exponent") +
          " (Fig. 4.3), kI = " + std::to_string(static_cast<int>(in_.controller.pid.ki_A_m_s)) +
          " A/(m s)";
      p.csv = "gain_map.csv";
      p.x = "kd_A_s_m";
      p.y = {"kp_A_m", col};
      p.xlabel = "kd [A s/m]";
      p.ylabel = "kp [A/m]";
      p.logy = true;
      p.clabel = col[0] == 'r' ? "S" : "max Re λ [1/s]";
      if (col[0] == 'r') {
        p.vmin = 0.0;
        p.vmax = 1.0;
      } else {
        p.center = 0.0;  // the worst exponent's sign is the verdict
      }
      // Verdict-only designs stop at their first unstable point: S < 1 and the margin > 0 are
      // not computed there. Robust designs have both exactly (decide_verdicts_first).
      if (in_.map_verdict_only) p.nan_label = "not robust (stopped at first unstable point)";
      p.markers = nlohmann::json::array({{{"x", in_.controller.pid.kd_A_s_m},
                                          {"y", in_.controller.pid.kp_A_m},
                                          {"label", "design point"}}});
      p.hlines = nlohmann::json::array({{{"value", levitation_kp}, {"label", "levitation limit"}}});
      context.output().AddPlot(p);
    }
    return pending;  // complete, or the trace's shard slice
  }

  // The robust region's k_d boundary per k_p row of the map (probes at the map's k_d values,
  // log-spaced between its ends, then bisection), one journaled sweep point per row.
  StudyStatus TraceBoundary(RunContext& context, const robust::OperatingBoxKinematics& kin,
                            double levitation_kp, AmbNcvRobustStudyResults* results) const {
    constexpr int kMaxIntervals = 2;
    SweepSpec spec{"robust_region",
                   Grid({{"kp_A_m", in_.map_kp}}),
                   {"intervals", "kd_lo_1_A_s_m", "kd_hi_1_A_s_m", "kd_lo_2_A_s_m", "kd_hi_2_A_s_m",
                    "designs_evaluated", "points_evaluated"}};
    struct NoWorkspace {};
    const SweepResult r = Sweep<NoWorkspace>(
        context, spec, [] { return NoWorkspace{}; },
        [&](const std::vector<double>& p, std::size_t, NoWorkspace&) {
          robust::RobustRegionOptions o;
          o.kp_A_m = {p[0]};
          o.kd_min_A_s_m = in_.map_kd.front();
          o.kd_max_A_s_m = in_.map_kd.back();
          o.coarse_points = static_cast<int>(in_.map_kd.size());
          o.kd_relative_tolerance = in_.map_trace_tolerance;
          o.controller = in_.controller;
          o.floquet = in_.floquet;
          if (in_.refine_speeds) o.refine_base_speeds_rad_s = in_.box.speeds_rad_s;
          const robust::RobustRow row =
              robust::TraceRobustRegion(driveline_, kin, o, parallel::Parallelism{1}).front();
          const double nan = std::nan("");
          std::vector<double> out{static_cast<double>(row.kd_intervals_A_s_m.size())};
          for (int k = 0; k < kMaxIntervals; ++k) {
            const bool has = k < static_cast<int>(row.kd_intervals_A_s_m.size());
            out.push_back(has ? row.kd_intervals_A_s_m[k].first : nan);
            out.push_back(has ? row.kd_intervals_A_s_m[k].second : nan);
          }
          out.push_back(row.designs_evaluated);
          out.push_back(static_cast<double>(row.points_evaluated));
          return out;
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    CsvTable t = r.table;
    t.comment =
        "Robust region boundary along kd per kp (S = 1 intervals; ends bracketed to the "
        "relative tolerance; at most two intervals listed, `intervals` counts all)";
    context.output().WriteTable("robust_region.csv", t);
    std::vector<AmbNcvRobustRow>& rows = results->robust_region.emplace();
    for (const std::vector<double>& v : r.table.rows) {
      AmbNcvRobustRow& row = rows.emplace_back();
      row.kp_A_m = v[0];
      for (int k = 0; k < kMaxIntervals && k < static_cast<int>(v[1]); ++k) {
        row.kd_intervals_A_s_m.emplace_back(v[2 + 2 * k], v[3 + 2 * k]);
      }
    }
    // The region as a closed outline in the (kd, kp) plane: the first interval's lower ends up
    // the rows, its upper ends back down.
    CsvTable outline;
    outline.comment = "Outline of the robust region (first S = 1 interval of each kp row)";
    outline.columns = {"kd_A_s_m", "kp_A_m"};
    for (const std::vector<double>& v : r.table.rows) {
      if (v[1] >= 1) outline.rows.push_back({v[2], v[0]});
    }
    for (auto it = r.table.rows.rbegin(); it != r.table.rows.rend(); ++it) {
      if ((*it)[1] >= 1) outline.rows.push_back({(*it)[3], (*it)[0]});
    }
    if (!outline.rows.empty()) {
      outline.rows.push_back(outline.rows.front());
      context.output().WriteTable("robust_region_outline.csv", outline);
      PlotSpec p;
      p.kind = "line";
      p.file = "robust_region.png";
      p.title = "Robust region (S = 1, Eq. 4.29) traced per kp row, kI = " +
                std::to_string(static_cast<int>(in_.controller.pid.ki_A_m_s)) + " A/(m s)";
      p.csv = "robust_region_outline.csv";
      p.x = "kd_A_s_m";
      p.y = {"kp_A_m"};
      p.labels = {"S = 1 boundary"};
      p.styles = {"o-"};
      p.xlabel = "kd [A s/m]";
      p.ylabel = "kp [A/m]";
      p.logx = true;
      p.logy = true;
      p.markers = nlohmann::json::array({{{"x", in_.controller.pid.kd_A_s_m},
                                          {"y", in_.controller.pid.kp_A_m},
                                          {"label", "design point"}}});
      p.hlines = nlohmann::json::array({{{"value", levitation_kp}, {"label", "levitation limit"}}});
      context.output().AddPlot(p);
    }
    return {StudyStatus::Code::kComplete, ""};
  }

  Inputs in_;
  robust::NcvAmbDriveline driveline_;
};

class AmbNcvRobustKind final : public StudyKind {
 public:
  std::string name() const override { return "amb_ncv_robust"; }
  std::string summary() const override {
    return "Configuration I: AMB-NCV driveline under PID, Table 4.6 modes, robust Floquet "
           "stability over the operating box (S, margin) and (kp, kd) maps (Fig. 4.3)";
  }
  std::string needs() const override {
    return "[driveline]? either overrides of the built-in Configuration I (Tables 4.1-4.3):\n"
           "      modes, torsion_damping_ratio, load_inertia_kg_m2, sensor_offset_mm,\n"
           "      bending/torsion_stiffness_percent_per_degF, damping_percent_per_degF,\n"
           "      load_torque_speed_exponent; or a full driveline (segments, ..., ambs,\n"
           "      controller?) with [ncv] modes, torsion_damping_ratio, load_inertia_kg_m2,\n"
           "      [[ncv.joints]] name, input_end, output_end ({segment, x_m}), phase_deg,\n"
           "      influence_v, influence_w\n"
           "[controller] kp_A_m, kd_A_s_m, ki_A_m_s (optional if [driveline.controller])\n"
           "[box] speed_rpm, load_torque_Nm, misalignment_deg, temperature_deviation_degF?\n"
           "      ({from,to,count} or arrays),\n"
           "      misalignment_plane_deg, refine_speeds\n"
           "[map]? kp_A_m, kd_A_s_m (axes), kp_spacing = linear|log, verdict_only,\n"
           "      trace_boundary, trace_relative_tolerance\n"
           "[variants]? modes = [...], sensor_offset_mm = [...] (the design point over the box)\n"
           "[floquet]? multiplier_tolerance, method (automatic | exponential_rk4 | magnus4 | ...)";
  }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    Inputs in;
    in.driveline = ReadNcvAmbDriveline(root, &in.controller);
    in.box = ReadOperatingBox(root.Subtable("box"), &in.refine_speeds);
    std::string error;
    if (const auto m = root.OptionalSubtable("map")) {
      in.map = true;
      const bool log = !m->Has("kp_spacing") || m->Choice("kp_spacing", {"linear", "log"}) == "log";
      in.map_kp = Respace(
          ReadAxis(*m, "kp_A_m", unit::kAmpPerMetre, Range::Positive(), "kp_A_m").values, log);
      in.map_kd =
          ReadAxis(*m, "kd_A_s_m", unit::kAmpSecondPerMetre, Range::Closed(0, 1e6), "kd_A_s_m")
              .values;
      in.map_verdict_only = m->Boolean("verdict_only", false);
      in.map_trace_boundary = m->Boolean("trace_boundary", false);
      if (m->Has("trace_relative_tolerance")) {
        in.map_trace_tolerance = m->Number("trace_relative_tolerance", Range::Closed(1e-4, 1.0));
      }
      if (in.map_trace_boundary && (in.map_kd.size() < 2 || !(in.map_kd.front() > 0))) {
        m->Fail("kd_A_s_m", "boundary tracing needs at least two k_d values, the first > 0");
      }
    }
    if (const auto v = root.OptionalSubtable("variants")) {
      if (v->Has("modes")) {
        for (double m : v->Numbers("modes", Range::Closed(2, 60))) {
          if (m != std::floor(m)) v->Fail("modes", "must be whole numbers");
          in.variant_modes.push_back(static_cast<int>(m));
        }
      }
      if (v->Has("sensor_offset_mm")) {
        in.variant_sensor_offsets_m =
            v->Quantities("sensor_offset_mm", unit::kMillimetre, Range::Closed(-200, 200));
      }
    }
    if (const auto f = root.OptionalSubtable("floquet")) ReadFloquetOptions(*f, &in.floquet);
    if (!in.driveline.IsValid(&error)) root.Fail("driveline", error);
    return std::make_unique<AmbNcvRobustStudy>(std::move(in));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeAmbNcvRobustStudyKind() {
  return std::make_unique<AmbNcvRobustKind>();
}

}  // namespace design::study
