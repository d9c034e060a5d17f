// The `rotordynamics` study: the analyses a rotordynamics reviewer expects of a driveline
// (issue 4): natural frequencies and mode shapes, damped modes at a speed, the Campbell diagram
// with critical speeds and separation margins, and the unbalance response with the API 684
// amplification factors.

#include <cmath>
#include <complex>
#include <cstdio>

#include "design/analysis/campbell.h"
#include "design/analysis/modes.h"
#include "design/analysis/unbalance.h"
#include "design/core/units.h"
#include "design/study/amb_input.h"
#include "design/study/driveline_input.h"
#include "design/study/kinds.h"
#include "design/study/results/rotordynamics.h"
#include "design/study/static_input.h"
#include "design/study/sweep.h"

namespace design::study {
namespace {

using units::kPi;
constexpr double kRadPerSToHz = 1.0 / (2 * kPi);
constexpr double kRadPerSToRpm = 60.0 / (2 * kPi);
/// Branches at least this damped are not resonances (a critically damped mode has 1).
constexpr double kOverdampedRatio = 0.7;

/// `v` with two decimals ("0.70").
std::string Fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

double WhirlCode(analysis::Whirl w) {
  switch (w) {
    case analysis::Whirl::kForward:
      return 1;
    case analysis::Whirl::kBackward:
      return -1;
    case analysis::Whirl::kMixed:
      return 0.5;
    default:
      return 0;
  }
}

/// API 617 required separation margin for a peak of amplification factor AF [%]:
/// none below AF 2.5, else 17 (1 − 1/(AF − 1.5)).
double RequiredSeparationMarginPercent(double af) {
  return af < 2.5 ? 0.0 : 17.0 * (1.0 - 1.0 / (af - 1.5));
}

/// A plot over shaft speed (x in rpm) of columns of `csv`, with the operating range marked (a
/// band, or a line for a single operating speed).
PlotSpec SpeedPlot(const std::string& file, const std::string& title, const std::string& csv,
                   const std::string& ylabel, double min_operating, double max_operating) {
  PlotSpec p;
  p.file = file;
  p.title = title;
  p.csv = csv;
  p.x = "speed_rad_s";
  p.x_scale = kRadPerSToRpm;
  p.xlabel = "shaft speed [rpm]";
  p.ylabel = ylabel;
  if (max_operating > 0 && max_operating == min_operating) {
    p.vlines = nlohmann::json::array(
        {{{"value", max_operating * kRadPerSToRpm}, {"label", "operating speed"}}});
  } else if (max_operating > 0) {
    p.vbands = nlohmann::json::array({{{"lo", min_operating * kRadPerSToRpm},
                                       {"hi", max_operating * kRadPerSToRpm},
                                       {"label", "operating range"}}});
  }
  return p;
}

struct ModesInput {
  bool enabled{false};
  int count{10};
  double speed_rad_s{0};
};
struct CampbellInput {
  bool enabled{false};
  Eigen::VectorXd speeds;
  analysis::CampbellOptions options;
  double min_operating{0}, max_operating{0};
};
struct UnbalanceInput {
  bool enabled{false};
  Eigen::VectorXd speeds;
  std::vector<analysis::PointUnbalance> masses;
  std::vector<analysis::ResponseOutput> outputs;
  std::vector<std::string> output_names;
  double min_operating{0}, max_operating{0};
};

class RotordynamicsStudy final : public PreparedStudy {
 public:
  RotordynamicsStudy(DrivelineInput d, ModesInput m, CampbellInput c, UnbalanceInput u,
                     std::string amb_note, std::size_t amb_bearings, StaticInput statics)
      : driveline_(std::move(d)),
        modes_(m),
        campbell_(std::move(c)),
        unbalance_(std::move(u)),
        amb_note_(std::move(amb_note)),
        amb_bearings_(amb_bearings),
        statics_(std::move(statics)) {}

  StudyStatus Run(RunContext& context) const override {
    const model::RotorModel model = model::BuildRotorModel(driveline_.spec, driveline_.build);
    RotordynamicsStudyResults r;
    r.model = {model.num_dofs(), model.nodes().size(), driveline_.segment_names, amb_note_};
    // Each analysis runs as one library call: its start is announced, so that a long one
    // (hundreds of speeds on a fine mesh) does not leave the terminal silent.
    const std::string size = " (" + std::to_string(model.num_dofs()) + " DOFs)";
    if (modes_.enabled) {
      context.progress().Note("modes: undamped and damped modes" + size);
      r.modes = Modes(context, model);
    }
    if (campbell_.enabled) {
      context.progress().Note(
          "Campbell diagram: " + std::to_string(campbell_.speeds.size()) + " speeds on " +
          std::to_string(context.options().parallelism.num_threads) + " threads" + size);
      r.campbell = Campbell(context, model);
    }
    if (unbalance_.enabled) {
      context.progress().Note("unbalance response: " + std::to_string(unbalance_.speeds.size()) +
                              " speeds" + size);
      r.unbalance = Unbalance(context, model);
    }
    if (statics_.present) {
      context.progress().Note("static equilibrium and influence coefficients" + size);
      r.statics = Statics(context, model);
    }
    context.results() = ToJson(r);
    return {StudyStatus::Code::kComplete, "rotordynamic analyses done"};
  }

 private:
  RotordynamicsStudyResults::Modes Modes(RunContext& context,
                                         const model::RotorModel& model) const {
    analysis::UndampedModesOptions o;
    o.max_modes = modes_.count;
    const auto undamped = analysis::UndampedModes(model, o);
    RotordynamicsStudyResults::Modes report;
    report.undamped_message = undamped.message;
    if (undamped.status != analysis::Status::kSuccess) return report;
    report.undamped_success = true;
    std::vector<double> f;
    for (int i = 0; i < undamped.frequencies_rad_s.size(); ++i) {
      f.push_back(undamped.frequencies_rad_s[i] * kRadPerSToHz);
      report.undamped_frequencies_rad_s.push_back(undamped.frequencies_rad_s[i]);
    }

    // Mode shapes along the rotor: lateral v and torsion at every node, per mode.
    CsvTable shapes;
    shapes.comment = "Undamped, non-gyroscopic mode shapes (mass-normalised), per node";
    shapes.columns = {"x_m"};
    const int n_modes = static_cast<int>(undamped.shapes.cols());
    for (int m = 0; m < n_modes; ++m) {
      shapes.columns.push_back("mode" + std::to_string(m + 1) + "_lateral_y");
      shapes.columns.push_back("mode" + std::to_string(m + 1) + "_lateral_z");
      shapes.columns.push_back("mode" + std::to_string(m + 1) + "_torsion");
    }
    for (std::size_t node = 0; node < model.nodes().size(); ++node) {
      if (!model.nodes()[node].rotating) continue;
      std::vector<double> row{model.nodes()[node].x_m};
      for (int m = 0; m < n_modes; ++m) {
        const auto& v = undamped.shapes.col(m);
        row.push_back(model.DofRow(static_cast<int>(node), model::Dof::kLateralY).dot(v));
        row.push_back(model.DofRow(static_cast<int>(node), model::Dof::kLateralZ).dot(v));
        row.push_back(model.DofRow(static_cast<int>(node), model::Dof::kTorsion).dot(v));
      }
      shapes.rows.push_back(row);
    }
    context.output().WriteTable("mode_shapes.csv", shapes);
    PlotSpec p;
    p.kind = "mode_shape";
    p.file = "mode_shapes.png";
    p.title = "Undamped mode shapes, first modes: lateral y (top) and z (bottom)";
    p.csv = "mode_shapes.csv";
    p.x = "x_m";
    p.xlabel = "axial position [m]";
    p.ylabel = "v (mass-normalised)";
    p.y2label = "w (mass-normalised)";
    p.stations = Stations(model);
    for (int m = 0; m < std::min(n_modes, 6); ++m) {
      p.y.push_back("mode" + std::to_string(m + 1) + "_lateral_y");
      p.y2.push_back("mode" + std::to_string(m + 1) + "_lateral_z");
      char label[64];
      std::snprintf(label, sizeof label, "mode %d, %.2f Hz", m + 1, f[static_cast<std::size_t>(m)]);
      p.labels.push_back(label);
    }
    context.output().AddPlot(p);

    analysis::DampedModesOptions dopt;
    dopt.max_modes = modes_.count;
    const auto damped = analysis::DampedModes(model, modes_.speed_rad_s, dopt);
    report.damped_speed_rad_s = modes_.speed_rad_s;
    report.damped_message = damped.message;
    CsvTable t;
    t.comment =
        "Damped complex modes at the study speed; whirl +1 forward, -1 backward, 0.5 "
        "mixed, 0 not lateral";
    t.columns = {"mode",          "frequency_Hz", "damping_ratio",
                 "log_decrement", "whirl",        "forward_index"};
    for (std::size_t i = 0; i < damped.modes.size(); ++i) {
      const auto& m = damped.modes[i];
      t.rows.push_back({static_cast<double>(i + 1), m.frequency_rad_s * kRadPerSToHz,
                        m.damping_ratio, m.log_decrement, WhirlCode(m.whirl), m.forward_index});
    }
    context.output().WriteTable("damped_modes.csv", t);
    return report;
  }

  /// Where the mode-shape plot marks the shaft's supports and joints: bearings, the AMBs' PD
  /// equivalents (the last amb_bearings_ bearings) and the couplings between rotating segments.
  nlohmann::json Stations(const model::RotorModel& model) const {
    nlohmann::json s = nlohmann::json::array();
    const auto& bearings = driveline_.spec.bearings;
    for (std::size_t b = 0; b < bearings.size(); ++b) {
      const bool amb = b + amb_bearings_ >= bearings.size();
      s.push_back({{"x", bearings[b].at.x_m},
                   {"kind", amb ? "amb" : "bearing"},
                   {"label", amb ? "AMB" : "bearing"}});
    }
    for (const model::CouplingNodes& c : model.couplings()) {
      const model::Node& n = model.nodes()[static_cast<std::size_t>(c.from_node)];
      if (!n.rotating) continue;
      s.push_back({{"x", n.x_m}, {"kind", "joint"}, {"label", "joint"}});
    }
    return s;
  }

  RotordynamicsStudyResults::Campbell Campbell(RunContext& context,
                                               const model::RotorModel& model) const {
    // The speeds' eigen-solves on --threads threads; tracked afterwards (identical results).
    const auto r = analysis::CampbellDiagram(model, campbell_.speeds, campbell_.options,
                                             context.options().parallelism);
    RotordynamicsStudyResults::Campbell report;
    report.message = r.message;
    if (r.status != analysis::Status::kSuccess) return report;
    report.success = true;
    CsvTable t;
    t.comment =
        "Campbell diagram: damped natural frequency of each tracked branch (MAC tracking); "
        "forward index +1 forward .. -1 backward whirl";
    t.columns = {"speed_rad_s"};
    for (std::size_t b = 0; b < r.branches.size(); ++b) {
      t.columns.push_back("branch" + std::to_string(b + 1) + "_frequency_Hz");
    }
    for (std::size_t b = 0; b < r.branches.size(); ++b) {
      t.columns.push_back("branch" + std::to_string(b + 1) + "_damping_ratio");
    }
    for (int k : campbell_.options.orders) t.columns.push_back(std::to_string(k) + "x_Hz");
    // Appended after the columns the table always had, so that readers by position still work.
    for (std::size_t b = 0; b < r.branches.size(); ++b) {
      t.columns.push_back("branch" + std::to_string(b + 1) + "_forward_index");
    }
    for (int s = 0; s < r.speeds_rad_s.size(); ++s) {
      std::vector<double> row{r.speeds_rad_s[s]};
      for (const auto& b : r.branches) row.push_back(b.frequency_rad_s[s] * kRadPerSToHz);
      for (const auto& b : r.branches) row.push_back(b.damping_ratio[s]);
      for (int k : campbell_.options.orders) row.push_back(k * r.speeds_rad_s[s] * kRadPerSToHz);
      for (const auto& b : r.branches) row.push_back(b.forward_index[s]);
      t.rows.push_back(row);
    }
    context.output().WriteTable("campbell.csv", t);

    PlotSpec p = SpeedPlot("campbell.png",
                           "Campbell diagram, critical speeds circled (points with ζ ≥ " +
                               Fixed(kOverdampedRatio) + " left out)",
                           "campbell.csv", "damped natural frequency [Hz]", campbell_.min_operating,
                           campbell_.max_operating);
    p.kind = "campbell";
    p.overdamped_ratio = kOverdampedRatio;
    int overdamped = 0;
    for (const auto& c : r.critical_speeds) {
      // A crossing of a (nearly) overdamped branch is no resonance: AMB loops make some
      // low-frequency branches critically damped, and their crossings near zero speed are noise.
      if (c.damping_ratio >= kOverdampedRatio) {
        ++overdamped;
        continue;
      }
      const double margin =
          campbell_.max_operating > 0
              ? analysis::SeparationMarginPercent(c.speed_rad_s, campbell_.min_operating,
                                                  campbell_.max_operating)
              : std::nan("");
      report.critical_speeds.push_back({c, margin});
      p.markers.push_back({{"x", c.speed_rad_s * kRadPerSToRpm},
                           {"y", c.frequency_rad_s * kRadPerSToHz},
                           {"marker", "o"},
                           {"size", 6},
                           {"color", "black"},
                           {"face", "none"}});
    }
    report.crossings_of_overdamped_branches_omitted = overdamped;
    for (std::size_t b = 0; b < r.branches.size(); ++b) {
      const std::string branch = "branch" + std::to_string(b + 1);
      p.y.push_back(branch + "_frequency_Hz");
      p.damping.push_back(branch + "_damping_ratio");
      p.whirl.push_back(branch + "_forward_index");
      p.labels.push_back("branch " + std::to_string(b + 1));
    }
    for (int k : campbell_.options.orders) {
      p.orders.push_back(
          {{"column", std::to_string(k) + "x_Hz"}, {"label", std::to_string(k) + "×"}});
    }
    context.output().AddPlot(p);
    return report;
  }

  RotordynamicsStudyResults::Unbalance Unbalance(RunContext& context,
                                                 const model::RotorModel& model) const {
    const auto r = analysis::UnbalanceResponse(model, unbalance_.masses, unbalance_.outputs,
                                               unbalance_.speeds);
    RotordynamicsStudyResults::Unbalance report;
    report.message = r.message;
    if (r.status != analysis::Status::kSuccess) return report;
    report.success = true;
    CsvTable t;
    t.comment = "Steady unbalance response: amplitude and phase of each output";
    t.columns = {"speed_rad_s"};
    for (const auto& name : unbalance_.output_names) {
      t.columns.push_back(name + "_amplitude_m");
      t.columns.push_back(name + "_phase_deg");
    }
    for (int s = 0; s < r.speeds_rad_s.size(); ++s) {
      std::vector<double> row{r.speeds_rad_s[s]};
      for (int o = 0; o < r.amplitude.rows(); ++o) {
        row.push_back(std::abs(r.amplitude(o, s)));
        row.push_back(std::arg(r.amplitude(o, s)) * 180 / kPi);
      }
      t.rows.push_back(row);
    }
    context.output().WriteTable("unbalance.csv", t);

    for (int o = 0; o < r.amplitude.rows(); ++o) {
      const Eigen::VectorXd mag = r.amplitude.row(o).cwiseAbs().transpose();
      std::vector<RotordynamicsStudyResults::Peak> list;
      for (const auto& pk : analysis::FindResponsePeaks(r.speeds_rad_s, mag)) {
        RotordynamicsStudyResults::Peak e;
        e.peak = pk;
        if (unbalance_.max_operating > 0) {
          e.has_margin = true;
          e.separation_margin_percent = analysis::SeparationMarginPercent(
              pk.speed_rad_s, unbalance_.min_operating, unbalance_.max_operating);
          e.api_617_required_margin_percent =
              RequiredSeparationMarginPercent(pk.amplification_factor);
        }
        list.push_back(e);
      }
      report.peaks.emplace_back(unbalance_.output_names[static_cast<std::size_t>(o)], list);
    }

    PlotSpec bode = SpeedPlot("unbalance_bode_amplitude.png", "Unbalance response amplitude (Bode)",
                              "unbalance.csv", "amplitude [µm]", unbalance_.min_operating,
                              unbalance_.max_operating);
    bode.logy = true;
    for (const auto& name : unbalance_.output_names) {
      bode.y.push_back(name + "_amplitude_m");
      bode.y_scales.push_back(1e6);
      bode.labels.push_back(name);
    }
    context.output().AddPlot(bode);
    PlotSpec phase = bode;
    phase.file = "unbalance_bode_phase.png";
    phase.title = "Unbalance response phase (Bode)";
    phase.ylabel = "phase [deg]";
    phase.logy = false;
    phase.y.clear();
    phase.y_scales.clear();
    for (const auto& name : unbalance_.output_names) {
      phase.y.push_back(name + "_phase_deg");
      phase.y_scales.push_back(1.0);
    }
    context.output().AddPlot(phase);
    return report;
  }

  /// Static equilibrium of every load case (Eq. 2.63) along the rotating segments, and the
  /// coupling-misalignment influence coefficients (Eq. 2.64, or given as in Table 4.3).
  RotordynamicsStudyResults::Static Statics(RunContext& context,
                                            const model::RotorModel& model) const {
    RotordynamicsStudyResults::Static report;
    report.speed_rad_s = statics_.speed_rad_s;
    analysis::StaticOptions o;
    o.speed_rad_s = statics_.speed_rad_s;
    CsvTable t;
    t.comment = "Static equilibrium (thesis Eq. 2.63) of each load case along the rotating shaft";
    t.columns = {"x_m"};
    std::vector<Eigen::VectorXd> q;
    for (const auto& c : statics_.load_cases) {
      const auto r = analysis::StaticEquilibrium(model, c, o);
      RotordynamicsStudyResults::LoadCase e;
      e.name = c.name;
      e.message = r.message;
      if (r.status == analysis::Status::kSuccess) {
        e.success = true;
        double vmax = 0, wmax = 0;
        for (std::size_t n = 0; n < model.nodes().size(); ++n) {
          if (!model.nodes()[n].rotating) continue;
          const int node = static_cast<int>(n);
          vmax = std::max(vmax,
                          std::abs(model.DofRow(node, model::Dof::kLateralY).dot(r.displacement)));
          wmax = std::max(wmax,
                          std::abs(model.DofRow(node, model::Dof::kLateralZ).dot(r.displacement)));
        }
        e.max_abs_v_m = vmax;
        e.max_abs_w_m = wmax;
        e.relative_residual = r.relative_residual;
        t.columns.push_back(c.name + "_v_m");
        t.columns.push_back(c.name + "_w_m");
        q.push_back(r.displacement);
      }
      report.load_cases.push_back(e);
    }
    if (!q.empty()) {
      for (std::size_t n = 0; n < model.nodes().size(); ++n) {
        if (!model.nodes()[n].rotating) continue;
        const int node = static_cast<int>(n);
        std::vector<double> row{model.nodes()[n].x_m};
        for (const auto& d : q) {
          row.push_back(model.DofRow(node, model::Dof::kLateralY).dot(d));
          row.push_back(model.DofRow(node, model::Dof::kLateralZ).dot(d));
        }
        t.rows.push_back(row);
      }
      context.output().WriteTable("static_equilibrium.csv", t);
      PlotSpec p;
      p.file = "static_equilibrium.png";
      p.title = "Static deflection of the shaft under each load case";
      p.csv = "static_equilibrium.csv";
      p.x = "x_m";
      p.xlabel = "axial position [m]";
      p.ylabel = "deflection [mm]";
      for (std::size_t k = 1; k < t.columns.size(); ++k) {
        p.y.push_back(t.columns[k]);
        p.y_scales.push_back(1e3);
        p.labels.push_back(t.columns[k]);
      }
      context.output().AddPlot(p);
    }
    if (statics_.influence.present) {
      RotordynamicsStudyResults::Influence& f = report.influence_coefficients.emplace();
      try {
        f.coefficients = ResolveInfluence(model, statics_);
        f.computed = !statics_.influence.given;
      } catch (const InputError& e) {
        f.error = e.what();
      }
    }
    return report;
  }

  DrivelineInput driveline_;
  ModesInput modes_;
  CampbellInput campbell_;
  UnbalanceInput unbalance_;
  std::string amb_note_;  ///< how [[driveline.ambs]] entered the model (empty: none)
  /// The last this many of driveline_.spec.bearings are the AMBs' PD equivalents.
  std::size_t amb_bearings_{0};
  StaticInput statics_;
};

Eigen::VectorXd SpeedAxis(const Table& t, const char* key) {
  const GridAxis a = ReadAxis(t, key, unit::kRpm, Range::NonNegative(), "speed_rad_s");
  Eigen::VectorXd v(static_cast<Eigen::Index>(a.values.size()));
  for (std::size_t i = 0; i < a.values.size(); ++i) v[static_cast<Eigen::Index>(i)] = a.values[i];
  for (Eigen::Index i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1])) t.Fail(key, "speeds must be strictly increasing");
  }
  return v;
}

void OperatingRange(const Table& t, double* lo, double* hi) {
  if (!t.Has("operating_range_rpm")) return;
  const auto r = t.Quantities("operating_range_rpm", unit::kRpm, Range::NonNegative(), 2, 2);
  if (!(r[1] >= r[0])) t.Fail("operating_range_rpm", "expected [min, max] with min <= max");
  *lo = r[0];
  *hi = r[1];
}

class RotordynamicsKind final : public StudyKind {
 public:
  std::string name() const override { return "rotordynamics"; }
  std::string summary() const override {
    return "natural frequencies and mode shapes, damped modes, Campbell diagram with critical "
           "speeds, unbalance response with API 684 amplification factors";
  }
  std::string needs() const override {
    return "[driveline] (see design/study/driveline_input.h, amb_input.h; usually included;\n"
           "      [[driveline.ambs]] enter as PD-equivalent bearings)\n"
           "[modes]? count, speed_rpm\n"
           "[campbell]? speed_rpm (axis), branches, orders, operating_range_rpm\n"
           "[unbalance]? speed_rpm (axis), [[unbalance.masses]] segment, x_m, magnitude_g_mm,\n"
           "      phase_deg; [[unbalance.outputs]] name, segment, x_m, dof; operating_range_rpm\n"
           "[static]? speed_rpm, [[static.load_cases]], [static.influence] (static_input.h)";
  }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    const Table driveline = root.Subtable("driveline");
    AmbDrivelineInput amb = ReadAmbDriveline(driveline, AmbChains::kPerAmb);
    DrivelineInput d = std::move(amb.driveline);
    // A structural analysis sees real AMBs ([[driveline.ambs]]) as their collocated PD
    // equivalents; the full loop (sensor offset, filters, integrator) is the business of the
    // amb_frequency_response kind.
    std::string amb_note;
    std::size_t amb_bearings = 0;
    if (!amb.ambs.empty()) {
      try {
        for (const model::BearingSpec& b : AmbEquivalentBearings(amb)) {
          d.spec.bearings.push_back(b);
          ++amb_bearings;
        }
      } catch (const InputError& e) {
        driveline.Fail("controller", e.what());
      }
      amb_note = std::to_string(amb.ambs.size()) +
                 " AMBs as PD-equivalent bearings at the actuator planes: k = k_i kp - k_x, "
                 "c = k_i kd (integrator, filters, amplifier, delay and sensor offset left out)";
    }
    ModesInput m;
    if (const auto t = root.OptionalSubtable("modes")) {
      m.enabled = true;
      m.count = static_cast<int>(t->Integer("count", 1, 1000, 10));
      m.speed_rad_s = t->Quantity("speed_rpm", unit::kRpm, Range::NonNegative(), 0);
    }
    CampbellInput c;
    if (const auto t = root.OptionalSubtable("campbell")) {
      c.enabled = true;
      c.speeds = SpeedAxis(*t, "speed_rpm");
      if (c.speeds.size() < 2) t->Fail("speed_rpm", "a Campbell diagram needs at least 2 speeds");
      c.options.num_branches = static_cast<int>(t->Integer("branches", 1, 200, 8));
      c.options.orders.clear();
      for (double k : t->Numbers("orders", Range::Closed(1, 50), 0, 20)) {
        if (k != std::floor(k)) t->Fail("orders", "orders must be integers");
        c.options.orders.push_back(static_cast<int>(k));
      }
      OperatingRange(*t, &c.min_operating, &c.max_operating);
    }
    UnbalanceInput u;
    if (const auto t = root.OptionalSubtable("unbalance")) {
      u.enabled = true;
      u.speeds = SpeedAxis(*t, "speed_rpm");
      for (const Table& mt : t->TableArray("masses")) {
        analysis::PointUnbalance pu;
        pu.at = ReadStation(mt, d);
        if (!d.spec.segments[static_cast<std::size_t>(pu.at.segment)].rotating) {
          mt.Fail("segment", "an unbalance must sit on a rotating segment");
        }
        pu.magnitude_kg_m = mt.Quantity("magnitude_g_mm", unit::kGramMillimetre, Range::Positive());
        pu.phase_rad = mt.Quantity("phase_deg", unit::kDegree, Range::Closed(-360, 360), 0);
        u.masses.push_back(pu);
        d.spec.extra_stations.push_back(pu.at);  // the mesh puts a node there
      }
      // A distributed eccentricity (thesis Eq. 4.5: a first-order sinusoidal bend per segment,
      // or uniform) becomes point unbalances by the midpoint rule over `points` stations.
      for (const Table& dt : t->TableArray("distributed")) {
        const std::string name = dt.Choice("segment", d.segment_names);
        const int s = d.SegmentIndex(name);
        const auto& seg = d.spec.segments[static_cast<std::size_t>(s)];
        const double e = dt.Quantity("eccentricity_um", unit::kMicrometre, Range::Positive());
        const std::string shape = dt.Choice("shape", {"half_sine", "uniform"}, "half_sine");
        const double phase = dt.Quantity("phase_deg", unit::kDegree, Range::Closed(-360, 360), 0);
        const int points = static_cast<int>(dt.Integer("points", 1, 1000, 12));
        const double mass_per_length = seg.section.density_kg_m3 * seg.section.area_m2;
        const double dx = seg.length_m / points;
        for (int k = 0; k < points; ++k) {
          const double xi = (k + 0.5) / points;
          const double amp = shape == "uniform" ? 1.0 : std::sin(kPi * xi);
          analysis::PointUnbalance pu;
          pu.at = model::Station{s, seg.start_m + xi * seg.length_m};
          pu.magnitude_kg_m = mass_per_length * dx * e * amp;
          pu.phase_rad = phase;
          u.masses.push_back(pu);
          d.spec.extra_stations.push_back(pu.at);
        }
      }
      if (u.masses.empty())
        t->Fail("masses", "give [[unbalance.masses]] or [[unbalance.distributed]]");
      for (const Table& ot : t->TableArray("outputs", 1)) {
        analysis::ResponseOutput o;
        o.at = ReadStation(ot, d);
        o.dof = ReadDof(ot, "dof");
        d.spec.extra_stations.push_back(o.at);
        u.output_names.push_back(ot.String("name"));
        u.outputs.push_back(o);
      }
      OperatingRange(*t, &u.min_operating, &u.max_operating);
    }
    StaticInput statics = ReadStatic(root, &d);
    if (!m.enabled && !c.enabled && !u.enabled && !statics.present) {
      root.Fail("", "name at least one analysis: [modes], [campbell], [unbalance] or [static]");
    }
    return std::make_unique<RotordynamicsStudy>(std::move(d), m, std::move(c), std::move(u),
                                                std::move(amb_note), amb_bearings,
                                                std::move(statics));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeRotordynamicsStudyKind() {
  return std::make_unique<RotordynamicsKind>();
}

}  // namespace design::study
