// The `config2_hinf` study: the Configuration II H∞ feedback of thesis Ch. 5.4 on a driveline
// file (design/parametric/config2_hinf.h): the controller minimising ‖G_qp‖∞ at the design
// speed, γ and δT_stab = 1/‖G_qp‖∞, the exact temperature margins of that loop (LFT and
// directly perturbed model), and the same controller's margins over a list of speeds. The study
// edge reads, calls the library, writes.

#include <cmath>
#include <sstream>

#include "design/parametric/config2_hinf.h"
#include "design/study/amb_input.h"
#include "design/study/kinds.h"

namespace design::study {
namespace {

nlohmann::json Num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json MarginsJson(const parametric::Config2Margins& g) {
  return {{"speed_rpm", g.speed_rad_s / unit::kRpm.scale},
          {"nominal_spectral_abscissa_per_s", g.nominal_spectral_abscissa},
          {"gqp_norm_per_degF", Num(g.gqp_norm)},
          {"gqp_norm_hamiltonian_bisection_per_degF", Num(g.gqp_norm_check)},
          {"dT_stab_degF", Num(g.stability_bound_degF)},
          {"dT_stab_structural_factorisation_degF", Num(g.structural_factorisation_bound_degF)},
          {"exact_margin_lft_hot_degF", Num(g.lft.upper_margin)},
          {"exact_margin_lft_cold_degF", Num(g.lft.lower_margin)},
          {"exact_margin_direct_hot_degF", Num(g.direct_upper_margin_degF)},
          {"exact_margin_direct_cold_degF", Num(g.direct_lower_margin_degF)},
          {"checks",
           {{"lft_hot_inside", Num(g.lft.upper_inside_abscissa)},
            {"lft_hot_outside", Num(g.lft.upper_outside_abscissa)},
            {"lft_cold_inside", Num(g.lft.lower_inside_abscissa)},
            {"lft_cold_outside", Num(g.lft.lower_outside_abscissa)},
            {"direct_hot_inside", Num(g.direct_upper_inside_abscissa)},
            {"direct_hot_outside", Num(g.direct_upper_outside_abscissa)},
            {"direct_cold_inside", Num(g.direct_lower_inside_abscissa)},
            {"direct_cold_outside", Num(g.direct_lower_outside_abscissa)},
            {"bound_inside_lft_hot", Num(g.bound_inside_lft_abscissa_hot)},
            {"bound_inside_lft_cold", Num(g.bound_inside_lft_abscissa_cold)},
            {"bound_inside_direct_hot", Num(g.bound_inside_abscissa_hot)},
            {"bound_inside_direct_cold", Num(g.bound_inside_abscissa_cold)}}},
          {"confirmed", g.confirmed},
          {"message", g.message}};
}

class Config2HinfStudy final : public PreparedStudy {
 public:
  Config2HinfStudy(parametric::Driveline driveline, parametric::Config2PlantOptions plant,
                   parametric::Config2HinfOptions options, double design_speed,
                   std::vector<double> speeds)
      : driveline_(std::move(driveline)),
        plant_(plant),
        options_(options),
        design_speed_(design_speed),
        speeds_(std::move(speeds)) {}

  StudyStatus Run(RunContext& context) const override {
    nlohmann::json& j = context.results();
    const parametric::Config2TemperatureModel model(driveline_, plant_);
    nlohmann::json f = nlohmann::json::array();
    for (Eigen::Index k = 0; k < model.modal_frequencies_rad_s().size(); ++k) {
      f.push_back(model.modal_frequencies_rad_s()(k) / (2 * M_PI));
    }
    j["model"] = {{"lateral_modes", model.num_modes()},
                  {"states", 2 * model.num_modes()},
                  {"modal_frequencies_Hz", f},
                  {"temperature_law_range_degF", {model.law_lower_degF(), model.law_upper_degF()}},
                  {"factorisation", "SVD-balanced: B_p = U_r S_r^(1/2), C_q = S_r^(1/2) V_r^T"}};
    const parametric::Config2HinfDesign d =
        parametric::DesignConfig2Hinf(model, design_speed_, options_);
    const hinf::HinfSynthesisResult& r = d.synthesis;
    j["design_speed_rpm"] = design_speed_ / unit::kRpm.scale;
    j["synthesis"] = {{"status", hinf::StatusName(r.status)},
                      {"message", r.message},
                      {"gamma_per_degF", Num(r.gamma)},
                      {"gamma_lower_per_degF", r.gamma_lower},
                      {"gamma_at_tenth_weights_per_degF", Num(r.gamma_at_tenth_weights)},
                      {"control_weight_used", r.control_weight_used},
                      {"measurement_noise_weight_used", r.measurement_noise_weight_used},
                      {"measurement_unit_m", options_.measurement_unit_m},
                      {"temperature_channels", d.plant.B_p.cols()},
                      {"sb10fd_calls", r.iterations}};
    j["thesis"] = {{"gamma", "withheld (Ch. 5.4)"},
                   {"dT_stab_degF",
                    "withheld (Ch. 5.4: 'well above the expected shaft temperature "
                    "deviations'); Fig. 5.6 shows dT_max = min(dT_stab, dT_conv) of about "
                    "100 degF over most speeds with w_eff = 0, which bounds dT_conv, not "
                    "dT_stab"},
                   {"damping_law",
                    "Eq. 5.4 scales C and K_rd by (1 + dc dT); this model by "
                    "(1 + dc dT)(1 + dk dT), since C = xi(T) K(T): A_T carries dc + dk there"}};
    if (r.status != hinf::SynthesisStatus::kOk &&
        r.status != hinf::SynthesisStatus::kNotConverged) {
      return {StudyStatus::Code::kComplete, "H-infinity synthesis failed: " + r.message};
    }
    j["design"] = MarginsJson(d.margins);
    const hinf::StateSpace& k = d.controller_si;
    j["controller_si"] = {{"units", "u [A] from y [m] (AMB sensor displacements)"},
                          {"A", MatrixRows(k.A)},
                          {"B", MatrixRows(k.B)},
                          {"C", MatrixRows(k.C)},
                          {"D", MatrixRows(k.D)}};
    context.output().WriteTable("controller_A.csv", MatrixTable(k.A, "controller Ak [1/s]"));
    context.output().WriteTable("controller_B.csv", MatrixTable(k.B, "controller Bk [1/(s m)]"));
    context.output().WriteTable("controller_C.csv", MatrixTable(k.C, "controller Ck [A]"));
    context.output().WriteTable("controller_D.csv", MatrixTable(k.D, "controller Dk [A/m]"));

    CsvTable t;
    t.comment = "temperature margins of the design-speed controller vs speed [degF]";
    t.columns = {"speed_rpm",          "dT_stab_degF",           "dT_stab_structural_degF",
                 "exact_lft_hot_degF", "exact_lft_cold_degF",    "exact_direct_hot_degF",
                 "gqp_norm_per_degF",  "nominal_abscissa_per_s", "confirmed"};
    nlohmann::json per_speed = nlohmann::json::array();
    bool all_confirmed = d.margins.confirmed;
    context.progress().Start("speeds", speeds_.size(), 0);
    for (double w : speeds_) {
      context.progress().Update(t.rows.size());
      const parametric::Config2Margins g =
          parametric::EvaluateConfig2Margins(model, w, k, options_);
      per_speed.push_back(MarginsJson(g));
      all_confirmed = all_confirmed && g.confirmed;
      t.rows.push_back({w / unit::kRpm.scale, g.stability_bound_degF,
                        g.structural_factorisation_bound_degF, g.lft.upper_margin,
                        g.lft.lower_margin, g.direct_upper_margin_degF, g.gqp_norm,
                        g.nominal_spectral_abscissa, g.confirmed ? 1.0 : 0.0});
    }
    context.progress().Finish();
    j["vs_speed"] = per_speed;
    j["all_confirmed"] = all_confirmed;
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

    std::ostringstream v;
    v << "gamma = " << r.gamma << " 1/degF, dT_stab = " << d.margins.stability_bound_degF
      << " degF, exact margins +" << d.margins.lft.upper_margin << " / -"
      << d.margins.lft.lower_margin << " degF at " << design_speed_ / unit::kRpm.scale << " RPM"
      << (all_confirmed ? "" : "; some margins NOT confirmed (see vs_speed)");
    return {StudyStatus::Code::kComplete, v.str()};
  }

 private:
  parametric::Driveline driveline_;
  parametric::Config2PlantOptions plant_;
  parametric::Config2HinfOptions options_;
  double design_speed_;
  std::vector<double> speeds_;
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
           "[synthesis]? relative_tolerance, control_weight, measurement_noise_weight";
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
    return std::make_unique<Config2HinfStudy>(d.driveline.baseline, plant, o, design_speed,
                                              std::move(speeds));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeConfig2HinfStudyKind() {
  return std::make_unique<Config2HinfKind>();
}

}  // namespace design::study
