// The `config2_hinf` study: the Configuration II H∞ feedback of thesis Ch. 5.4 on a driveline
// file (design/parametric/config2_hinf.h): the controller minimising ‖G_qp‖∞ at the design
// speed, γ and δT_stab = 1/‖G_qp‖∞, the exact temperature margins of that loop (LFT and
// directly perturbed model), and the same controller's margins over a list of speeds; with a
// `[savc]` table also the SAVC of Ch. 5.5–5.6 (design/parametric/config2_savc.h) on that loop:
// δT_conv and δT_max = min(δT_stab, δT_conv) vs speed per w_eff (Fig. 5.6), the smallest listed
// w_eff with δT_max ≥ the required margin everywhere, RMS vibration and current with and without
// the converged SAVC (Fig. 5.4), the worst case over |δT| ≤ ΔT (Eq. 5.25, Figs. 5.7–5.8) and the
// transmission-zero critical speeds. The study edge reads, calls the library, writes.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "design/parametric/config2_hinf.h"
#include "design/parametric/config2_savc.h"
#include "design/study/amb_input.h"
#include "design/study/kinds.h"
#include "design/study/results/config2_hinf.h"
#include "design/study/results/hinf.h"
#include "design/study/sweep.h"

namespace design::study {
namespace {

// The `[savc]` table (speeds in rad/s, the rest as the library takes it).
struct SavcInput {
  bool enabled{false};
  parametric::Config2SavcOptions options{};
  std::vector<double> speeds;      ///< [rad/s], > 0
  bool add_critical_speeds{true};  ///< insert the transmission-zero critical speeds
  double max_zero_damping_ratio{0.2};
  double required_margin_degF{100.0};  ///< the δT_max the smallest w_eff must reach everywhere
};

std::string WeightLabel(double w) {
  std::ostringstream s;
  s << w;
  return s.str();
}

// The SAVC part of the study: its tables and plots, and what results.json reports of it.
Config2SavcStudyResults RunSavc(RunContext& context,
                                const parametric::Config2TemperatureModel& model,
                                const hinf::StateSpace& k, double design_speed,
                                const SavcInput& in) {
  Config2SavcStudyResults out;
  out.options = in.options;
  out.required_margin_degF = in.required_margin_degF;
  const auto& weights = in.options.effort_weights_m2_A2;
  const double top = *std::max_element(in.speeds.begin(), in.speeds.end());
  out.critical_speeds = parametric::TransmissionZeroCriticalSpeeds(model, k, design_speed, top,
                                                                   in.max_zero_damping_ratio);
  const std::vector<parametric::TransmissionZeroSpeed>& critical = out.critical_speeds;
  std::vector<double> speeds = in.speeds;
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& c : critical) {
    nearest = std::min(nearest, std::abs(c.speed_rad_s - design_speed));
    if (in.add_critical_speeds && c.speed_rad_s > 0) speeds.push_back(c.speed_rad_s);
  }
  std::sort(speeds.begin(), speeds.end());
  speeds.erase(std::unique(speeds.begin(), speeds.end()), speeds.end());

  CsvTable margins;
  margins.comment =
      "SAVC temperature margins of the design-speed H-infinity loop vs speed [degF]; "
      "dT_max = min(dT_stab, dT_conv) (Eq. 5.24), dT_conv = min(hot, cold); inf: converges up "
      "to dT_stab";
  margins.columns = {"speed_rpm", "dT_stab_degF", "estimate_conditioning"};
  CsvTable perf;
  perf.comment =
      "RMS over the 6 AMB axes of the 1x amplitude (Eq. 5.25) at dT = 0 and worst over "
      "|dT| <= dT_band [um, A]";
  perf.columns = {"speed_rpm", "fb_rms_vibration_um", "fb_rms_current_A", "worst_fb_um"};
  for (double w : weights) {
    const std::string l = WeightLabel(w);
    for (const char* c : {"dT_conv_hot_degF_w", "dT_conv_cold_degF_w", "dT_max_degF_w"}) {
      margins.columns.push_back(std::string(c) + l);
    }
    for (const char* c : {"savc_rms_vibration_um_w", "savc_rms_current_A_w", "worst_fbavc_um_w"}) {
      perf.columns.push_back(std::string(c) + l);
    }
  }
  margins.columns.push_back("confirmed");
  out.nearest_critical_speed_distance_rad_s = nearest;
  out.speeds_rad_s = speeds;
  std::vector<double> worst_max(weights.size(), std::numeric_limits<double>::infinity());
  bool confirmed = true;
  context.progress().Start("savc speeds", speeds.size(), 0);
  for (std::size_t s = 0; s < speeds.size(); ++s) {
    context.progress().Update(s);
    const parametric::Config2SavcPoint& pt =
        out.points.emplace_back(parametric::EvaluateConfig2Savc(model, speeds[s], k, in.options));
    const double rpm = speeds[s] / unit::kRpm.scale;
    if (!pt.nominal_stable) {
      confirmed = false;
      continue;
    }
    std::vector<double> mr = {rpm, pt.stability_bound_degF, pt.estimate_conditioning};
    std::vector<double> pr = {rpm, pt.fb_rms_vibration_m * 1e6, pt.fb_rms_current_A,
                              pt.worst_fb_rms_vibration_m * 1e6};
    for (std::size_t w = 0; w < weights.size(); ++w) {
      const parametric::SavcConvergenceMargin& g = pt.margins[w];
      mr.insert(mr.end(), {g.hot_degF, g.cold_degF, g.max_degF});
      pr.insert(pr.end(), {pt.savc_rms_vibration_m[w] * 1e6, pt.savc_rms_current_A[w],
                           pt.worst_fbavc_rms_vibration_m[w] * 1e6});
      worst_max[w] = std::min(worst_max[w], g.max_degF);
    }
    mr.push_back(pt.confirmed ? 1.0 : 0.0);
    margins.rows.push_back(mr);
    perf.rows.push_back(pr);
    confirmed = confirmed && pt.confirmed;
  }
  context.progress().Finish();
  context.output().WriteTable("savc_margins_vs_speed.csv", margins);
  context.output().WriteTable("savc_performance_vs_speed.csv", perf);

  out.all_confirmed = confirmed;
  std::optional<double>& smallest = out.smallest_listed_weight_m2_A2;
  for (std::size_t w = 0; w < weights.size(); ++w) {
    const bool meets = worst_max[w] >= in.required_margin_degF;
    out.per_weight.push_back({weights[w], worst_max[w], meets});
    if (meets && (!smallest || weights[w] < *smallest)) smallest = weights[w];
  }
  // w_eff*: the threshold between the largest listed weight that fails and the smallest that
  // passes, on the LFT's ρ at every grid speed over |δT| ≤ the required margin.
  if (smallest) {
    const double pass = *smallest;
    double fail = 0.0;
    for (std::size_t w = 0; w < weights.size(); ++w) {
      if (weights[w] < pass && worst_max[w] < in.required_margin_degF) {
        fail = std::max(fail, weights[w]);
      }
    }
    out.threshold_relative_tolerance = 1e-2;
    try {
      out.threshold = parametric::SmallestConvergentEffortWeight(
          parametric::Config2SynchronousLoops(model, k, speeds, in.options.imbalance),
          in.required_margin_degF, in.options.scan_step_degF, fail, pass,
          out.threshold_relative_tolerance);
    } catch (const InputError& e) {
      out.threshold_error = e.what();
    }
  }
  std::vector<std::string> max_cols, max_labels, conv_labels;
  for (double w : weights) {
    max_cols.push_back("dT_max_degF_w" + WeightLabel(w));
    max_labels.push_back("w_eff = " + WeightLabel(w) + " m^2/A^2");
  }
  nlohmann::json vl = nlohmann::json::array();
  vl.push_back({{"value", design_speed / unit::kRpm.scale}, {"label", "design speed"}});
  for (std::size_t c = 0; c < critical.size(); ++c) {
    vl.push_back({{"value", critical[c].speed_rad_s / unit::kRpm.scale},
                  {"label", "transmission-zero speed " + std::to_string(c + 1)}});
  }
  PlotSpec p;
  p.kind = "line";
  p.file = "savc_dT_max_vs_speed.png";
  p.title = "Configuration II: dT_max = min(dT_stab, dT_conv) vs speed (Fig. 5.6)";
  p.csv = "savc_margins_vs_speed.csv";
  p.x = "speed_rpm";
  p.y = max_cols;
  p.labels = max_labels;
  p.xlabel = "shaft speed [RPM]";
  p.ylabel = "robustness margin dT_max [degF]";
  p.logy = true;
  p.hlines =
      nlohmann::json::array({{{"value", in.required_margin_degF}, {"label", "required margin"}}});
  p.vlines = vl;
  context.output().AddPlot(p);

  for (int which = 0; which < 2; ++which) {
    PlotSpec q;
    q.kind = "line";
    q.csv = "savc_performance_vs_speed.csv";
    q.x = "speed_rpm";
    q.xlabel = "shaft speed [RPM]";
    q.vlines = vl;
    const std::string fb = which == 0 ? "fb_rms_vibration_um" : "fb_rms_current_A";
    const std::string sv = which == 0 ? "savc_rms_vibration_um_w" : "savc_rms_current_A_w";
    q.y = {fb};
    q.labels = {"H-infinity"};
    for (double w : weights) {
      q.y.push_back(sv + WeightLabel(w));
      q.labels.push_back("H-infinity / SAVC, w_eff = " + WeightLabel(w));
    }
    q.logy = true;
    if (which == 0) {
      q.file = "savc_rms_vibration_vs_speed.png";
      q.title = "Configuration II: RMS vibration at dT = 0 (Fig. 5.4)";
      q.ylabel = "RMS shaft vibration [um]";
      q.hlines = nlohmann::json::array({{{"value", 200.0}, {"label", "backup-bearing gap"}}});
    } else {
      q.file = "savc_rms_current_vs_speed.png";
      q.title = "Configuration II: RMS control current at dT = 0 (Fig. 5.4)";
      q.ylabel = "RMS control current [A]";
      q.hlines = nlohmann::json::array({{{"value", 1.5}, {"label", "bias current"}}});
    }
    context.output().AddPlot(q);
  }
  PlotSpec r;
  r.kind = "line";
  r.file = "savc_worst_case_vs_speed.png";
  r.title = "Configuration II: worst-case J_FB and J_FBAVC over the temperature band (Eq. 5.25)";
  r.csv = "savc_performance_vs_speed.csv";
  r.x = "speed_rpm";
  r.y = {"fb_rms_vibration_um", "worst_fb_um"};
  r.labels = {"J_FB, dT = 0", "J_FB, band"};
  for (double w : weights) {
    r.y.push_back("savc_rms_vibration_um_w" + WeightLabel(w));
    r.labels.push_back("J_FBAVC, dT = 0, w_eff = " + WeightLabel(w));
    r.y.push_back("worst_fbavc_um_w" + WeightLabel(w));
    r.labels.push_back("J_FBAVC, band, w_eff = " + WeightLabel(w));
  }
  r.xlabel = "shaft speed [RPM]";
  r.ylabel = "vibration index [um]";
  r.logy = true;
  r.vlines = vl;
  context.output().AddPlot(r);
  return out;
}

class Config2HinfStudy final : public PreparedStudy {
 public:
  Config2HinfStudy(parametric::Driveline driveline, parametric::Config2PlantOptions plant,
                   parametric::Config2HinfOptions options, double design_speed,
                   std::vector<double> speeds, SavcInput savc)
      : driveline_(std::move(driveline)),
        plant_(plant),
        options_(options),
        design_speed_(design_speed),
        speeds_(std::move(speeds)),
        savc_(std::move(savc)) {}

  StudyStatus Run(RunContext& context) const override {
    Config2HinfStudyResults results;
    const parametric::Config2TemperatureModel model(driveline_, plant_);
    results.lateral_modes = model.num_modes();
    results.modal_frequencies_rad_s = model.modal_frequencies_rad_s();
    results.law_lower_degF = model.law_lower_degF();
    results.law_upper_degF = model.law_upper_degF();
    results.design_speed_rad_s = design_speed_;
    results.measurement_unit_m = options_.measurement_unit_m;
    results.design = parametric::DesignConfig2Hinf(model, design_speed_, options_);
    const parametric::Config2HinfDesign& d = results.design;
    const hinf::HinfSynthesisResult& r = d.synthesis;
    if (!HasController(r)) {
      context.results() = ToJson(results);
      return {StudyStatus::Code::kComplete, "H-infinity synthesis failed: " + r.message};
    }
    const hinf::StateSpace& k = d.controller_si;
    context.output().WriteTable("controller_A.csv", MatrixTable(k.A, "controller Ak [1/s]"));
    context.output().WriteTable("controller_B.csv", MatrixTable(k.B, "controller Bk [1/(s m)]"));
    context.output().WriteTable("controller_C.csv", MatrixTable(k.C, "controller Ck [A]"));
    context.output().WriteTable("controller_D.csv", MatrixTable(k.D, "controller Dk [A/m]"));

    CsvTable t;
    t.comment = "temperature margins of the design-speed controller vs speed [degF]";
    t.columns = {"speed_rpm",          "dT_stab_degF",           "dT_stab_structural_degF",
                 "exact_lft_hot_degF", "exact_lft_cold_degF",    "exact_direct_hot_degF",
                 "gqp_norm_per_degF",  "nominal_abscissa_per_s", "confirmed"};
    bool& all_confirmed = results.all_confirmed;
    all_confirmed = d.margins.confirmed;
    context.progress().Start("speeds", speeds_.size(), 0);
    for (double w : speeds_) {
      context.progress().Update(t.rows.size());
      const parametric::Config2Margins& g =
          results.vs_speed.emplace_back(parametric::EvaluateConfig2Margins(model, w, k, options_));
      all_confirmed = all_confirmed && g.confirmed;
      t.rows.push_back({w / unit::kRpm.scale, g.stability_bound_degF,
                        g.structural_factorisation_bound_degF, g.lft.upper_margin,
                        g.lft.lower_margin, g.direct_upper_margin_degF, g.gqp_norm,
                        g.nominal_spectral_abscissa, g.confirmed ? 1.0 : 0.0});
    }
    context.progress().Finish();
    context.output().WriteTable("margins_vs_speed.csv", t);
    PlotSpec p;
    p.kind = "line";
    p.file = "margins_vs_speed.png";
    p.title = "Configuration II: temperature margins of the H-infinity loop";
    p.csv = "margins_vs_speed.csv";
    p.x = "speed_rpm";
    p.y = {"dT_stab_degF", "dT_stab_structural_degF", "exact_lft_hot_degF", "exact_lft_cold_degF"};
    p.labels = {"1/||G_qp|| (SVD-balanced)", "1/||G_qp|| (Eq. 5.6 factors)", "exact, hot side",
                "exact, cold side"};
    p.xlabel = "shaft speed [RPM]";
    p.ylabel = "temperature deviation [degF]";
    p.hlines = nlohmann::json::array({{{"value", 100.0}, {"label", "thesis bound 100 degF"}}});
    p.vlines = nlohmann::json::array(
        {{{"value", design_speed_ / unit::kRpm.scale}, {"label", "design speed"}}});
    context.output().AddPlot(p);

    if (savc_.enabled) results.savc = RunSavc(context, model, k, design_speed_, savc_);
    context.results() = ToJson(results);

    std::ostringstream v;
    v << "gamma = " << r.gamma << " 1/degF, dT_stab = " << d.margins.stability_bound_degF
      << " degF, exact margins +" << d.margins.lft.upper_margin << " / -"
      << d.margins.lft.lower_margin << " degF at " << design_speed_ / unit::kRpm.scale << " RPM"
      << (all_confirmed ? "" : "; some margins NOT confirmed (see vs_speed)");
    if (savc_.enabled) {
      v << "; SAVC at " << results.savc->speeds_rad_s.size() << " speeds"
        << (results.savc->all_confirmed ? ""
                                        : ", some SAVC margins NOT confirmed (see savc.vs_speed)");
    }
    return {StudyStatus::Code::kComplete, v.str()};
  }

 private:
  parametric::Driveline driveline_;
  parametric::Config2PlantOptions plant_;
  parametric::Config2HinfOptions options_;
  double design_speed_;
  std::vector<double> speeds_;
  SavcInput savc_;
};

class Config2HinfKind final : public StudyKind {
 public:
  std::string name() const override { return "config2_hinf"; }
  std::string summary() const override {
    return "Configuration II (thesis Ch. 5.4): H-infinity feedback minimising the temperature "
           "channel ||G_qp||, dT_stab = 1/gamma and the exact temperature margins vs speed";
  }
  std::string needs() const override {
    return "[driveline] with a laminate's temperature law and [[driveline.ambs]]\n"
           "[settings]? design_speed_rpm (4815), speeds_rpm (axis of the margin sweep),\n"
           "      num_modes (10), measurement_unit_mm (0.1)\n"
           "[synthesis]? relative_tolerance, control_weight, measurement_noise_weight\n"
           "[savc]? effort_weights_m2_A2, speeds_rpm (axis, > 0), add_critical_speeds (true),\n"
           "      max_zero_damping_ratio (0.2), required_margin_degF (100), scan_step_degF (1),\n"
           "      max_deviation_degF (1000), tolerance_degF (1e-4), temperature_band_degF (100),\n"
           "      band_points (41), direct_checks (true), check_offset (1e-3)\n"
           "[savc.imbalance]? segment, x_m (2.0), magnitude_g_mm (593), phase_deg (0)";
  }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    const AmbDrivelineInput d = ReadAmbDriveline(root.Subtable("driveline"));
    parametric::Config2PlantOptions plant;
    parametric::Config2HinfOptions o;
    double design_speed = 4815 * unit::kRpm.scale;
    std::vector<double> speeds;
    if (const auto s = root.OptionalSubtable("settings")) {
      design_speed = s->Quantity("design_speed_rpm", unit::kRpm, Range::Closed(0, 60000), 4815);
      if (s->Has("speeds_rpm")) {
        speeds = s->Quantities("speeds_rpm", unit::kRpm, Range::Closed(0, 60000), 1, 1000);
      }
      plant.num_modes = static_cast<int>(s->Integer("num_modes", 1, 200, plant.num_modes));
      o.measurement_unit_m = s->Quantity("measurement_unit_mm", unit::kMillimetre,
                                         Range::Closed(1e-6, 1e3), o.measurement_unit_m * 1e3);
    }
    if (const auto t = root.OptionalSubtable("synthesis")) {
      o.synthesis.relative_tolerance =
          t->Number("relative_tolerance", Range::Closed(1e-9, 0.5), o.synthesis.relative_tolerance);
      o.synthesis.control_weight =
          t->Number("control_weight", Range::Positive(), o.synthesis.control_weight);
      o.synthesis.measurement_noise_weight = t->Number(
          "measurement_noise_weight", Range::Positive(), o.synthesis.measurement_noise_weight);
    }
    std::string error;
    if (!o.IsValid(&error)) root.Fail("synthesis", error);
    SavcInput savc;
    if (const auto t = root.OptionalSubtable("savc")) {
      savc.enabled = true;
      parametric::Config2SavcOptions& so = savc.options;
      so.effort_weights_m2_A2 = t->Numbers("effort_weights_m2_A2", Range::Closed(0, 1), 1, 50);
      savc.speeds =
          ReadAxis(*t, "speeds_rpm", unit::kRpm, Range::Closed(1, 60000), "speed_rad_s").values;
      savc.add_critical_speeds = t->Boolean("add_critical_speeds", savc.add_critical_speeds);
      savc.max_zero_damping_ratio =
          t->Number("max_zero_damping_ratio", Range::Closed(1e-6, 1), savc.max_zero_damping_ratio);
      savc.required_margin_degF =
          t->Number("required_margin_degF", Range::Closed(0, 1e4), savc.required_margin_degF);
      so.scan_step_degF = t->Number("scan_step_degF", Range::Closed(1e-3, 100), so.scan_step_degF);
      so.max_deviation_degF =
          t->Number("max_deviation_degF", Range::Closed(1, 1e5), so.max_deviation_degF);
      so.tolerance_degF = t->Number("tolerance_degF", Range::Closed(1e-9, 1), so.tolerance_degF);
      so.performance_bound_degF =
          t->Number("temperature_band_degF", Range::Closed(0, 1e4), so.performance_bound_degF);
      so.performance_points =
          static_cast<int>(t->Integer("band_points", 2, 10000, so.performance_points));
      so.direct_checks = t->Boolean("direct_checks", so.direct_checks);
      so.check_offset = t->Number("check_offset", Range::Closed(1e-6, 0.4), so.check_offset);
      if (const auto im = t->OptionalSubtable("imbalance")) {
        if (im->Has("segment") || im->Has("x_m")) so.imbalance.at = ReadStation(*im, d.driveline);
        so.imbalance.magnitude_kg_m =
            im->Quantity("magnitude_g_mm", unit::kGramMillimetre, Range::Closed(0, 1e9),
                         so.imbalance.magnitude_kg_m / unit::kGramMillimetre.scale);
        so.imbalance.phase_rad =
            im->Quantity("phase_deg", unit::kDegree, Range::Closed(-360, 360), 0);
      }
      if (!so.IsValid(&error)) root.Fail("savc", error);
    }
    return std::make_unique<Config2HinfStudy>(d.driveline.baseline, plant, o, design_speed,
                                              std::move(speeds), std::move(savc));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeConfig2HinfStudyKind() {
  return std::make_unique<Config2HinfKind>();
}

}  // namespace design::study
