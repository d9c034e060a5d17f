// The `amb_frequency_response` study (issue 4): the AMB closed loop of a driveline at one shaft
// speed (control::AssembleClosedLoop on the FE model or on a modal reduction of it) and
//   (a) frequency responses between chosen force / current-command inputs and displacement /
//       sensor outputs (Bode magnitude and phase),
//   (b) the sensitivity function of every AMB axis with the other loops closed, its peak found
//       on a refined grid, and the ISO 14839-3 zone per axis,
//   (c) the closed-loop modes (frequency, damping ratio) at that speed,
//   (d) optionally, how the closed-loop modes and the stability verdict of modal reductions
//       change with the number of retained modes, against the FE closed loop.

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "design/analysis/modal_reduction.h"
#include "design/control/closed_loop.h"
#include "design/control/closed_loop_modes.h"
#include "design/control/frequency_response.h"
#include "design/core/units.h"
#include "design/parametric/driveline.h"
#include "design/robust/amb_sites.h"
#include "design/study/amb_input.h"
#include "design/study/kinds.h"
#include "design/study/results/amb_frequency_response.h"

namespace design::study {
namespace {

using units::kPi;
constexpr double kTwoPi = 2 * kPi;
constexpr const char* kAxisNames[2] = {"b2", "b3"};

/// An input of the FRFs: a unit force (or moment) at a model DOF, or a unit current command u_j
/// injected before axis j's amplifier (ClosedLoop::B_u).
struct FrfInput {
  std::string name;
  bool is_current{false};
  int axis{0};          ///< is_current: closed-loop axis 2k + a
  model::Station at{};  ///< force: where
  model::Dof dof{model::Dof::kLateralY};
  std::string unit;  ///< "N" or "A" (for the column names)
};

/// An output: a model DOF, or the sensor signal of an axis (ClosedLoop::C_y).
struct FrfOutput {
  std::string name;
  bool is_sensor{false};
  int axis{0};
  model::Station at{};
  model::Dof dof{model::Dof::kLateralY};
};

struct ModalInput {
  int num_modes{20};
  bool static_correction{false};
  double reference_stiffness_N_m{0};  ///< 0: each AMB's PD-equivalent stiffness
};

struct StudyInputs {
  AmbDrivelineInput amb;
  double speed_rad_s{0};
  double f_low_Hz{1}, f_high_Hz{1000};
  int points{400};
  bool modal{false};
  ModalInput modal_options;
  std::vector<FrfInput> inputs;
  std::vector<FrfOutput> outputs;
  int mode_count{30};
  std::vector<int> convergence_modes;  ///< [convergence] num_modes (empty: no study)
  int convergence_track{8};
};

/// The closed loop on the FE model or a modal reduction, with its provenance.
struct Loop {
  control::ClosedLoop loop;
  Eigen::MatrixXd basis;  ///< empty for the FE model
  std::string model_description;
  double highest_retained_Hz{0};
  double first_truncated_Hz{0};
};

Loop BuildLoop(const StudyInputs& in, const model::RotorModel& model, bool modal, int num_modes) {
  Loop out;
  const model::SystemMatrices m = model.MatricesAt(in.speed_rad_s);
  control::SecondOrderPlant plant;
  if (!modal) {
    plant.mass = m.mass;
    plant.damping = m.damping;
    plant.stiffness = m.stiffness;
    out.model_description = "FE model, " + std::to_string(model.num_dofs()) + " DOFs";
  } else {
    // Basis: undamped modes of the structure with a reference spring at every AMB actuator plane
    // in y and z (the driveline is a mechanism without its AMBs), mass-normalised.
    analysis::ModalReductionOptions o;
    o.num_modes = num_modes;
    o.static_correction = in.modal_options.static_correction;
    const auto bearings = AmbEquivalentBearings(in.amb);
    for (std::size_t k = 0; k < in.amb.ambs.size(); ++k) {
      const double kref = in.modal_options.reference_stiffness_N_m > 0
                              ? in.modal_options.reference_stiffness_N_m
                              : bearings[k].stiffness_N_m(0, 0);
      for (model::Dof d : {model::Dof::kLateralY, model::Dof::kLateralZ}) {
        o.reference.push_back({in.amb.ambs[k].at, d, kref});
      }
    }
    const auto r = analysis::ModalReduction(model, o);
    DESIGN_THROW_UNLESS(r.status == analysis::Status::kSuccess,
                        "modal reduction failed: " + r.message);
    out.basis = r.basis;
    plant.mass = r.mass;
    plant.damping = r.damping + in.speed_rad_s * r.gyroscopic;
    plant.stiffness = r.stiffness + r.load_stiffness + in.speed_rad_s * r.rotating_damping;
    out.highest_retained_Hz = r.highest_retained_frequency_rad_s / kTwoPi;
    out.first_truncated_Hz = r.first_truncated_frequency_rad_s / kTwoPi;
    out.model_description = "modal reduction, " + std::to_string(r.basis.cols()) +
                            " modes (basis with reference springs at the AMB actuator planes" +
                            (o.static_correction ? ", static correction modes" : "") +
                            "), highest retained " + std::to_string(out.highest_retained_Hz) +
                            " Hz";
  }
  const auto placements = robust::PlaceAmbs(model, in.amb.ambs, out.basis);
  control::ClosedLoopPorts ports;
  const int n = plant.num_dofs();
  auto project_row = [&](const model::Station& s, model::Dof d) {
    Eigen::RowVectorXd row = model.DofRow(s, d);
    if (out.basis.size() > 0) row = row * out.basis;
    return row;
  };
  int num_forces = 0;
  for (const FrfInput& i : in.inputs) num_forces += i.is_current ? 0 : 1;
  ports.disturbance_forces = Eigen::MatrixXd::Zero(n, num_forces);
  int c = 0;
  for (const FrfInput& i : in.inputs) {
    if (!i.is_current) ports.disturbance_forces.col(c++) = project_row(i.at, i.dof).transpose();
  }
  int num_dof_outputs = 0;
  for (const FrfOutput& o : in.outputs) num_dof_outputs += o.is_sensor ? 0 : 1;
  ports.performance_rows = Eigen::MatrixXd::Zero(num_dof_outputs, n);
  int r = 0;
  for (const FrfOutput& o : in.outputs) {
    if (!o.is_sensor) ports.performance_rows.row(r++) = project_row(o.at, o.dof);
  }
  out.loop = control::AssembleClosedLoop(
      plant, parametric::DrivelineFeedback(in.amb.driveline.baseline, placements), ports);
  return out;
}

std::string AxisName(const StudyInputs& in, int axis) {
  return in.amb.ambs[static_cast<std::size_t>(axis / 2)].name + "_" + kAxisNames[axis % 2];
}

/// |S_j| peak of every axis, refined: the coarse grid is augmented with the damped frequencies
/// of the closed-loop modes (a lightly damped closed-loop pole is where |S| peaks sharply), then
/// the best three local maxima of each axis are searched on four nested 17-point grids between
/// their neighbours.
struct RefinedPeak {
  double magnitude{0};
  double omega_rad_s{0};
};
std::vector<RefinedPeak> RefinePeaks(const control::ClosedLoop& loop,
                                     const std::vector<double>& grid) {
  const int na = loop.layout.num_axes;
  std::vector<RefinedPeak> best(static_cast<std::size_t>(na));
  struct Interval {
    double lo, hi;
    int axis;
  };
  std::vector<Interval> intervals;
  {
    const auto s = control::AxisSensitivities(loop, grid);
    for (int j = 0; j < na; ++j) {
      const auto& sj = s.axes[static_cast<std::size_t>(j)].sensitivity;
      std::vector<std::pair<double, std::size_t>> maxima;
      for (std::size_t k = 0; k < grid.size(); ++k) {
        const double a = std::abs(sj[k]);
        const bool left = k == 0 || a >= std::abs(sj[k - 1]);
        const bool right = k + 1 == grid.size() || a >= std::abs(sj[k + 1]);
        if (left && right) maxima.push_back({a, k});
        if (a > best[j].magnitude) best[j] = {a, grid[k]};
      }
      std::sort(maxima.rbegin(), maxima.rend());
      for (std::size_t m = 0; m < std::min<std::size_t>(3, maxima.size()); ++m) {
        const std::size_t k = maxima[m].second;
        intervals.push_back({grid[k == 0 ? 0 : k - 1], grid[std::min(k + 1, grid.size() - 1)], j});
      }
    }
  }
  // Four nested 17-point grids per interval: the bracket shrinks 8-fold per level around the
  // interval's own axis's maximum (a coarse step of 30 % ends as a 5e-5 bracket).
  constexpr int kPoints = 17;
  for (int level = 0; level < 4; ++level) {
    std::vector<double> fine;
    for (const Interval& iv : intervals) {
      for (int p = 0; p < kPoints; ++p)
        fine.push_back(iv.lo + (iv.hi - iv.lo) * p / (kPoints - 1.0));
    }
    const auto s = control::AxisSensitivities(loop, fine);
    for (std::size_t i = 0; i < intervals.size(); ++i) {
      Interval& iv = intervals[i];
      const auto& sj = s.axes[static_cast<std::size_t>(iv.axis)].sensitivity;
      std::size_t kbest = i * kPoints;
      for (int p = 0; p < kPoints; ++p) {
        const std::size_t k = i * kPoints + p;
        const double a = std::abs(sj[k]);
        if (a > best[iv.axis].magnitude) best[iv.axis] = {a, fine[k]};
        if (a > std::abs(sj[kbest])) kbest = k;
      }
      const std::size_t lo = kbest == i * kPoints ? kbest : kbest - 1;
      const std::size_t hi = kbest == i * kPoints + kPoints - 1 ? kbest : kbest + 1;
      iv.lo = fine[lo];
      iv.hi = fine[hi];
    }
  }
  return best;
}

class AmbFrequencyResponseStudy final : public PreparedStudy {
 public:
  explicit AmbFrequencyResponseStudy(StudyInputs in) : in_(std::move(in)) {}

  StudyStatus Run(RunContext& context) const override {
    const model::RotorModel model =
        model::BuildRotorModel(in_.amb.driveline.spec, in_.amb.driveline.build);
    const Loop loop = BuildLoop(in_, model, in_.modal, in_.modal_options.num_modes);
    AmbFrequencyResponseStudyResults r;
    r.model.dofs = model.num_dofs();
    r.model.closed_loop_states = loop.loop.layout.num_states();
    r.model.description = loop.model_description;
    r.model.speed_rad_s = in_.speed_rad_s;
    r.model.modal = in_.modal;
    r.model.highest_retained_frequency_Hz = loop.highest_retained_Hz;
    r.model.first_truncated_frequency_Hz = loop.first_truncated_Hz;
    const auto modes = control::ClosedLoopModes(loop.loop);
    const double abscissa = control::SpectralAbscissa(loop.loop);
    r.spectral_abscissa_1_s = abscissa;
    WriteModes(context, modes, &r);

    std::vector<double> omega =
        control::LogSpace(kTwoPi * in_.f_low_Hz, kTwoPi * in_.f_high_Hz, in_.points);
    WriteFrfs(context, loop.loop, omega);
    WriteSensitivity(context, loop.loop, omega, modes, abscissa < 0, &r.sensitivity);
    if (!in_.convergence_modes.empty()) {
      r.modal_convergence = Convergence(context, model, loop.loop);
    }
    context.results() = ToJson(r);
    return {StudyStatus::Code::kComplete, abscissa < 0 ? "closed loop stable; responses written"
                                                       : "closed loop UNSTABLE at this speed"};
  }

 private:
  void WriteModes(RunContext& context, const std::vector<control::ClosedLoopMode>& modes,
                  AmbFrequencyResponseStudyResults* r) const {
    CsvTable t;
    t.comment =
        "Closed-loop modes at the study speed (Im >= 0, sorted by natural frequency; damping 1 "
        "for a real pole). " +
        r->model.description;
    t.columns = {"mode", "frequency_Hz", "natural_frequency_Hz", "damping_ratio", "real_1_s"};
    const std::size_t count = std::min<std::size_t>(modes.size(), in_.mode_count);
    for (std::size_t i = 0; i < count; ++i) {
      const auto& m = modes[i];
      t.rows.push_back({static_cast<double>(i + 1), m.frequency_hz, m.natural_frequency_hz,
                        m.damping_ratio, m.eigenvalue.real()});
      r->closed_loop_modes.push_back(m);
    }
    context.output().WriteTable("closed_loop_modes.csv", t);
  }

  void WriteFrfs(RunContext& context, const control::ClosedLoop& loop,
                 const std::vector<double>& omega) const {
    if (in_.inputs.empty() || in_.outputs.empty()) return;
    const int nx = loop.layout.num_states();
    Eigen::MatrixXd B(nx, in_.inputs.size());
    int force = 0;
    for (std::size_t i = 0; i < in_.inputs.size(); ++i) {
      B.col(i) =
          in_.inputs[i].is_current ? loop.B_u.col(in_.inputs[i].axis) : loop.B_d.col(force++);
    }
    Eigen::MatrixXd C(in_.outputs.size(), nx);
    int dof = 0;
    for (std::size_t o = 0; o < in_.outputs.size(); ++o) {
      C.row(o) = in_.outputs[o].is_sensor ? loop.C_y.row(in_.outputs[o].axis) : loop.C_z.row(dof++);
    }
    const auto g = control::DescriptorFrequencyResponse(loop.E, loop.A, B, C, {}, omega);
    CsvTable t;
    t.comment =
        "Closed-loop frequency responses: output displacement [m] per unit input [N, N m "
        "or A of current command]";
    t.columns = {"frequency_Hz"};
    for (const auto& o : in_.outputs) {
      for (const auto& i : in_.inputs) {
        t.columns.push_back(o.name + "_per_" + i.name + "_magnitude_m_per_" + i.unit);
        t.columns.push_back(o.name + "_per_" + i.name + "_phase_deg");
      }
    }
    for (std::size_t k = 0; k < omega.size(); ++k) {
      std::vector<double> row{omega[k] / kTwoPi};
      for (std::size_t o = 0; o < in_.outputs.size(); ++o) {
        for (std::size_t i = 0; i < in_.inputs.size(); ++i) {
          const std::complex<double> v = g[k](o, i);
          row.push_back(std::abs(v));
          row.push_back(std::arg(v) * 180 / kPi);
        }
      }
      t.rows.push_back(row);
    }
    context.output().WriteTable("frf.csv", t);
    PlotSpec mag;
    mag.file = "frf_magnitude.png";
    mag.title = "Closed-loop FRF magnitude";
    mag.csv = "frf.csv";
    mag.x = "frequency_Hz";
    mag.xlabel = "frequency [Hz]";
    mag.ylabel = "|G| [m per N or A]";
    mag.logx = true;
    mag.logy = true;
    PlotSpec phase = mag;
    phase.file = "frf_phase.png";
    phase.title = "Closed-loop FRF phase";
    phase.ylabel = "phase [deg]";
    phase.logy = false;
    for (const auto& o : in_.outputs) {
      for (const auto& i : in_.inputs) {
        mag.y.push_back(o.name + "_per_" + i.name + "_magnitude_m_per_" + i.unit);
        mag.labels.push_back(o.name + " / " + i.name);
        phase.y.push_back(o.name + "_per_" + i.name + "_phase_deg");
        phase.labels.push_back(o.name + " / " + i.name);
      }
    }
    context.output().AddPlot(mag);
    context.output().AddPlot(phase);
  }

  void WriteSensitivity(RunContext& context, const control::ClosedLoop& loop,
                        const std::vector<double>& omega,
                        const std::vector<control::ClosedLoopMode>& modes, bool stable,
                        AmbFrequencyResponseStudyResults::Sensitivity* sensitivity) const {
    const auto s = control::AxisSensitivities(loop, omega);
    CsvTable t;
    t.comment =
        "Sensitivity S_j = 1/(1 + L_j) of each AMB axis with the other loops closed (ISO "
        "14839-3); magnitude linear";
    t.columns = {"frequency_Hz"};
    const int na = loop.layout.num_axes;
    for (int j = 0; j < na; ++j) {
      t.columns.push_back(AxisName(in_, j) + "_magnitude");
      t.columns.push_back(AxisName(in_, j) + "_phase_deg");
    }
    for (std::size_t k = 0; k < omega.size(); ++k) {
      std::vector<double> row{omega[k] / kTwoPi};
      for (int j = 0; j < na; ++j) {
        const auto v = s.axes[static_cast<std::size_t>(j)].sensitivity[k];
        row.push_back(std::abs(v));
        row.push_back(std::arg(v) * 180 / kPi);
      }
      t.rows.push_back(row);
    }
    context.output().WriteTable("sensitivity.csv", t);

    std::vector<double> grid = omega;
    for (const auto& m : modes) {
      const double w = kTwoPi * m.frequency_hz;
      if (w > omega.front() && w < omega.back()) grid.push_back(w);
    }
    std::sort(grid.begin(), grid.end());
    const std::vector<RefinedPeak> peaks = RefinePeaks(loop, grid);
    int worst = 0;
    for (int j = 0; j < na; ++j) {
      const auto& p = peaks[static_cast<std::size_t>(j)];
      if (p.magnitude > peaks[static_cast<std::size_t>(worst)].magnitude) worst = j;
      sensitivity->axes.push_back({AxisName(in_, j), p.magnitude, p.omega_rad_s,
                                   s.axes[static_cast<std::size_t>(j)].peak_magnitude,
                                   control::IsoSensitivityZone(p.magnitude)});
    }
    sensitivity->worst_axis = static_cast<std::size_t>(worst);
    sensitivity->note = stable ? "ISO 14839-3 zones: A <= 3, B <= 4, C <= 5, D above"
                               : "the closed loop is unstable: S does not describe it";

    PlotSpec p;
    p.file = "sensitivity.png";
    p.title = "Sensitivity per AMB axis, other loops closed, with ISO 14839-3 zone limits";
    p.csv = "sensitivity.csv";
    p.x = "frequency_Hz";
    p.xlabel = "frequency [Hz]";
    p.ylabel = "|S| [-]";
    p.logx = true;
    for (int a = 0; a < na; ++a) {
      p.y.push_back(AxisName(in_, a) + "_magnitude");
      p.labels.push_back(AxisName(in_, a));
    }
    p.hlines = nlohmann::json::array({{{"value", 3.0}, {"label", "A/B (3)"}},
                                      {{"value", 4.0}, {"label", "B/C (4)"}},
                                      {{"value", 5.0}, {"label", "C/D (5)"}}});
    for (int a = 0; a < na; ++a) {
      const auto& pk = peaks[static_cast<std::size_t>(a)];
      p.markers.push_back({{"x", pk.omega_rad_s / kTwoPi},
                           {"y", pk.magnitude},
                           {"marker", "o"},
                           {"size", 6},
                           {"color", "black"},
                           {"face", "none"}});
    }
    context.output().AddPlot(p);
  }

  /// Closed-loop modes of modal reductions of increasing size against the FE closed loop.
  AmbFrequencyResponseStudyResults::ModalConvergence Convergence(
      RunContext& context, const model::RotorModel& model,
      const control::ClosedLoop& reference_loop) const {
    // The reference: the FE closed loop (the study's own loop when it is FE).
    const control::ClosedLoop fe =
        in_.modal ? BuildLoop(in_, model, false, 0).loop : reference_loop;
    std::vector<control::ClosedLoopMode> ref;
    for (const auto& m : control::ClosedLoopModes(fe)) {
      if (m.eigenvalue.imag() > 0 && m.damping_ratio < 0.7) ref.push_back(m);
      if (static_cast<int>(ref.size()) == in_.convergence_track) break;
    }
    CsvTable t;
    t.comment =
        "Closed-loop modes of modal reductions (basis with reference springs at the AMBs) "
        "matched to the FE closed loop's first lightly damped modes (nearest eigenvalue); last "
        "row num_modes = 0 is the FE reference";
    t.columns = {"num_modes", "highest_retained_Hz", "spectral_abscissa_1_s", "stable"};
    for (std::size_t k = 0; k < ref.size(); ++k) {
      t.columns.push_back("mode" + std::to_string(k + 1) + "_frequency_Hz");
      t.columns.push_back("mode" + std::to_string(k + 1) + "_damping_ratio");
    }
    AmbFrequencyResponseStudyResults::ModalConvergence convergence;
    auto add_row = [&](int n, double highest, const control::ClosedLoop& loop) {
      const double abscissa = control::SpectralAbscissa(loop);
      const Eigen::VectorXcd ev = control::DescriptorEigenvalues(loop.E, loop.A);
      std::vector<double> row{static_cast<double>(n), highest, abscissa, abscissa < 0 ? 1.0 : 0.0};
      double worst_rel = 0;
      for (const auto& m : ref) {
        Eigen::Index best = 0;
        double dist = std::numeric_limits<double>::infinity();
        for (Eigen::Index i = 0; i < ev.size(); ++i) {
          const double d = std::abs(ev[i] - m.eigenvalue);
          if (d < dist) dist = d, best = i;
        }
        const std::complex<double> l = ev[best];
        row.push_back(std::abs(l.imag()) / kTwoPi);
        row.push_back(-l.real() / std::abs(l));
        worst_rel = std::max(worst_rel, dist / std::abs(m.eigenvalue));
      }
      t.rows.push_back(row);
      convergence.rows.push_back({n, highest, abscissa < 0, worst_rel});
    };
    for (int n : in_.convergence_modes) {
      const Loop l = BuildLoop(in_, model, true, n);
      add_row(n, l.highest_retained_Hz, l.loop);
    }
    add_row(0, 0.0, fe);
    context.output().WriteTable("modal_convergence.csv", t);
    convergence.tracked_fe_modes = static_cast<int>(ref.size());
    PlotSpec p;
    p.file = "modal_convergence.png";
    p.title = "Closed-loop mode frequencies vs number of retained modes";
    p.csv = "modal_convergence.csv";
    p.kind = "scatter";
    p.x = "num_modes";
    p.xlabel = "retained modes (0 = FE reference)";
    p.ylabel = "damped frequency [Hz]";
    for (std::size_t k = 0; k < ref.size(); ++k) {
      p.y.push_back("mode" + std::to_string(k + 1) + "_frequency_Hz");
      p.labels.push_back("mode " + std::to_string(k + 1));
    }
    context.output().AddPlot(p);
    return convergence;
  }

  StudyInputs in_;
};

int ReadAxisIndex(const Table& t, const StudyInputs& in) {
  std::vector<std::string> names;
  for (const auto& a : in.amb.ambs) names.push_back(a.name);
  const std::string amb = t.Choice("amb", names);
  const std::string axis = t.Choice("axis", {"b2", "b3"});
  int k = 0;
  while (in.amb.ambs[static_cast<std::size_t>(k)].name != amb) ++k;
  return 2 * k + (axis == "b3" ? 1 : 0);
}

class AmbFrequencyResponseKind final : public StudyKind {
 public:
  std::string name() const override { return "amb_frequency_response"; }
  std::string summary() const override {
    return "AMB closed loop at a speed: FRFs, per-axis sensitivity with ISO 14839-3 zones, "
           "closed-loop modes, modal-reduction convergence";
  }
  std::string needs() const override {
    return "[driveline] with [[driveline.ambs]] and [driveline.controller] (amb_input.h)\n"
           "speed_rpm; [frequency] range_Hz = [lo, hi], points\n"
           "model = \"fe\" | \"modal\"; [modal]? num_modes, static_correction,\n"
           "      reference_stiffness_N_m (default: each AMB's k_i kp - k_x)\n"
           "[[inputs]]? name, type = \"current\" (amb, axis = b2|b3) | \"force\" (segment, x_m, "
           "dof)\n"
           "[[outputs]]? name, type = \"sensor\" (amb, axis) | \"displacement\" (segment, x_m, "
           "dof)\n"
           "[modes]? count; [convergence]? num_modes = [..], track";
  }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    StudyInputs in;
    const Table driveline = root.Subtable("driveline");
    in.amb = ReadAmbDriveline(driveline, AmbChains::kPerAmb);
    if (in.amb.ambs.empty()) {
      driveline.Fail("ambs", "an AMB closed loop needs [[driveline.ambs]]");
    }
    try {
      AmbEquivalentBearings(in.amb);  // the modal basis's reference springs need levitation
    } catch (const InputError& e) {
      driveline.Fail("controller", e.what());
    }
    in.speed_rad_s = root.Quantity("speed_rpm", unit::kRpm, Range::NonNegative());
    const Table f = root.Subtable("frequency");
    const auto range = f.Quantities("range_Hz", unit::kHertz, Range::Positive(), 2, 2);
    if (!(range[1] > range[0])) f.Fail("range_Hz", "expected [low, high] with low < high");
    in.f_low_Hz = range[0];
    in.f_high_Hz = range[1];
    in.points = static_cast<int>(f.Integer("points", 2, 100000, 400));
    in.modal = root.Choice("model", {"fe", "modal"}, "fe") == "modal";
    if (const auto m = root.OptionalSubtable("modal")) {
      in.modal_options.num_modes = static_cast<int>(m->Integer("num_modes", 1, 10000, 20));
      in.modal_options.static_correction = m->Boolean("static_correction", false);
      in.modal_options.reference_stiffness_N_m =
          m->Quantity("reference_stiffness_N_m", unit::kNewtonPerMetre, Range::NonNegative(), 0);
    }
    auto& spec = in.amb.driveline.spec;
    for (const Table& t : root.TableArray("inputs")) {
      FrfInput i;
      i.name = t.String("name");
      if (t.Choice("type", {"current", "force"}) == "current") {
        i.is_current = true;
        i.axis = ReadAxisIndex(t, in);
        i.unit = "A";
      } else {
        i.at = ReadStation(t, in.amb.driveline);
        i.dof = ReadDof(t, "dof");
        i.unit = "N";
        spec.extra_stations.push_back(i.at);
      }
      in.inputs.push_back(i);
    }
    for (const Table& t : root.TableArray("outputs")) {
      FrfOutput o;
      o.name = t.String("name");
      if (t.Choice("type", {"sensor", "displacement"}) == "sensor") {
        o.is_sensor = true;
        o.axis = ReadAxisIndex(t, in);
      } else {
        o.at = ReadStation(t, in.amb.driveline);
        o.dof = ReadDof(t, "dof");
        spec.extra_stations.push_back(o.at);
      }
      in.outputs.push_back(o);
    }
    if (in.inputs.empty() != in.outputs.empty()) {
      root.Fail(in.inputs.empty() ? "inputs" : "outputs",
                "FRFs need both [[inputs]] and [[outputs]] (or neither)");
    }
    if (const auto m = root.OptionalSubtable("modes")) {
      in.mode_count = static_cast<int>(m->Integer("count", 1, 100000, 30));
    }
    if (const auto c = root.OptionalSubtable("convergence")) {
      for (double n : c->Numbers("num_modes", Range::Closed(1, 10000), 1, 50)) {
        if (n != std::floor(n)) c->Fail("num_modes", "mode counts must be integers");
        in.convergence_modes.push_back(static_cast<int>(n));
      }
      in.convergence_track = static_cast<int>(c->Integer("track", 1, 100, 8));
    }
    return std::make_unique<AmbFrequencyResponseStudy>(std::move(in));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeAmbFrequencyResponseStudyKind() {
  return std::make_unique<AmbFrequencyResponseKind>();
}

}  // namespace design::study
