// The `laminate` study: what classical lamination theory says about a tube wall (thesis Ch. 5.2,
// App. F, Tables 5.1–5.2) and how it changes with the winding angle.

#include <cmath>
#include <limits>

#include "design/core/units.h"
#include "design/material/equivalent_wall.h"
#include "design/material/temperature.h"
#include "design/section/torsional_buckling.h"
#include "design/section/tube.h"
#include "design/study/kinds.h"
#include "design/study/laminate_input.h"
#include "design/study/results/laminate.h"
#include "design/study/sweep.h"

namespace design::study {
namespace {

using material::Layup;

using units::kPi;

/// One axis of the ply-angle sweep: the listed plies take ±θ with the sign of their nominal angle.
struct AngleSweepAxis {
  std::vector<std::size_t> plies;
  GridAxis axis;
};

struct LaminateInputs {
  Layup layup;
  section::TubeSection tube;
  section::TorsionalBucklingOptions buckling;
  material::EquivalentWallOptions wall_options;
  material::TemperatureSensitivity sensitivity;
  double nominal_temperature_K{};
  std::vector<double> deviations_K;
  double design_torque_Nm{std::numeric_limits<double>::quiet_NaN()};
  std::vector<AngleSweepAxis> sweep;  // 0, 1 or 2 axes
};

LaminateLayupEvaluation Evaluate(const LaminateInputs& in, const Layup& layup) {
  LaminateLayupEvaluation e;
  e.wall = material::ComputeEquivalentWall(layup, in.wall_options);
  e.tube = section::ComputeTubeProperties(in.tube);
  e.buckling = section::TorsionalBuckling(
      in.tube, section::LaminatedWall(e.wall.laminate.stiffness), in.buckling);
  e.mass_per_length_kg_m = section::MassPerLength(in.tube, e.wall.density_kg_m3);
  const double L = in.buckling.length_m;
  // Pinned–pinned Euler–Bernoulli beam, first mode: f = (π / 2L²) √(EI / ρA) (a closed form,
  // to place the tube relative to the running speed; the FE model refines it).
  e.first_pinned_bending_Hz =
      kPi / (2 * L * L) *
      std::sqrt(e.wall.youngs_modulus_Pa * e.tube.second_moment_m4 / e.mass_per_length_kg_m);
  e.torsional_stiffness_Nm_rad = e.wall.shear_modulus_Pa * e.tube.polar_moment_m4 / L;
  return e;
}

Layup WithSweptAngles(const LaminateInputs& in, const std::vector<double>& angles) {
  Layup l = in.layup;
  for (std::size_t a = 0; a < in.sweep.size(); ++a) {
    for (std::size_t k : in.sweep[a].plies) {
      const double sign = l.plies[k].angle_rad < 0 ? -1.0 : 1.0;
      l.plies[k].angle_rad = sign * angles[a];
    }
  }
  return l;
}

class LaminateStudy final : public PreparedStudy {
 public:
  explicit LaminateStudy(LaminateInputs in) : in_(std::move(in)) {}

  StudyStatus Run(RunContext& context) const override {
    LaminateStudyResults results;
    results.nominal_layup = Evaluate(in_, in_.layup);
    const LaminateLayupEvaluation& nominal = results.nominal_layup;
    if (std::isfinite(in_.design_torque_Nm)) {
      results.design_torque_Nm = in_.design_torque_Nm;
      results.safety_factor = nominal.buckling.critical_Nm / in_.design_torque_Nm;
    }
    context.results() = ToJson(results);
    WriteTemperatureTable(context, nominal);
    if (in_.sweep.empty()) return {StudyStatus::Code::kComplete, "laminate evaluated"};

    std::vector<GridAxis> axes;
    for (const auto& s : in_.sweep) axes.push_back(s.axis);
    SweepSpec spec{"ply_angles",
                   Grid(axes),
                   {"axial_modulus_Pa", "axial_modulus_free_curvature_Pa", "hoop_modulus_Pa",
                    "shear_modulus_Pa", "bending_loss_factor", "torsion_loss_factor",
                    "stiffness_damping_s", "shell_buckling_Nm", "greenhill_buckling_Nm",
                    "critical_buckling_Nm", "first_pinned_bending_Hz", "torsional_stiffness_Nm_rad",
                    "bending_twist_coupling", "extension_bending_coupling"}};
    struct NoWorkspace {};
    const SweepResult r = Sweep<NoWorkspace>(
        context, spec, [] { return NoWorkspace{}; },
        [this](const std::vector<double>& p, std::size_t, NoWorkspace&) {
          const LaminateLayupEvaluation e = Evaluate(in_, WithSweptAngles(in_, p));
          const auto& w = e.wall;
          return std::vector<double>{w.youngs_modulus_Pa,
                                     w.laminate.free_curvature.axial_modulus_Pa,
                                     w.hoop_modulus_Pa,
                                     w.shear_modulus_Pa,
                                     w.bending.loss_factor,
                                     w.torsion.loss_factor,
                                     w.stiffness_damping_s,
                                     e.buckling.shell_Nm,
                                     e.buckling.greenhill_Nm,
                                     e.buckling.critical_Nm,
                                     e.first_pinned_bending_Hz,
                                     e.torsional_stiffness_Nm_rad,
                                     w.laminate.couplings.bending_twist,
                                     w.laminate.couplings.extension_bending};
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    WriteSweep(context, r.table);
    return {StudyStatus::Code::kComplete,
            "laminate evaluated, " + std::to_string(r.table.rows.size()) + " swept layups"};
  }

 private:
  void WriteTemperatureTable(RunContext& context, const LaminateLayupEvaluation& e) const {
    if (in_.deviations_K.empty()) return;
    const auto mat =
        material::MakeTemperatureDependent(e.wall, in_.sensitivity, in_.nominal_temperature_K);
    CsvTable t;
    t.comment = "Equivalent wall material vs temperature deviation (thesis Eq. 5.3)";
    t.columns = {"temperature_deviation_K", "youngs_modulus_Pa", "shear_modulus_Pa",
                 "stiffness_damping_s"};
    for (double dT : in_.deviations_K) {
      const auto s = material::EvaluateMaterialState(mat, dT);
      t.rows.push_back({dT, s.youngs_modulus_Pa, s.shear_modulus_Pa, s.stiffness_damping_s});
    }
    context.output().WriteTable("temperature.csv", t);
    PlotSpec p;
    p.file = "temperature.png";
    p.title = "Equivalent wall vs temperature deviation (Eq. 5.3), relative to nominal";
    p.csv = "temperature.csv";
    p.x = "temperature_deviation_K";
    p.x_scale = 9.0 / 5.0;
    p.xlabel = "temperature deviation δT [°F]";
    p.y = {"youngs_modulus_Pa", "shear_modulus_Pa", "stiffness_damping_s"};
    p.y_scales = {1.0 / e.wall.youngs_modulus_Pa, 1.0 / e.wall.shear_modulus_Pa,
                  e.wall.stiffness_damping_s > 0 ? 1.0 / e.wall.stiffness_damping_s : 0.0};
    p.labels = {"E / En", "G / Gn", "ξ / ξn"};
    p.ylabel = "relative to nominal [-]";
    context.output().AddPlot(p);
  }

  void WriteSweep(RunContext& context, const CsvTable& table) const {
    CsvTable t = table;
    t.comment = "Ply-angle sweep: listed plies take +/-theta with the sign of their nominal angle";
    context.output().WriteTable("ply_angle_sweep.csv", t);
    if (in_.sweep.size() == 2) {
      const std::string x = in_.sweep[0].axis.name, y = in_.sweep[1].axis.name;
      for (const auto& [col, label, scale] :
           std::vector<std::tuple<std::string, std::string, double>>{
               {"shear_modulus_Pa", "G* [GPa]", 1e-9},
               {"axial_modulus_Pa", "E* [GPa]", 1e-9},
               {"critical_buckling_Nm", "critical buckling torque [N·m]", 1.0}}) {
        PlotSpec p;
        p.kind = "heatmap";
        p.file = "sweep_" + col + ".png";
        p.title = label + " over the two ply-angle axes";
        p.csv = "ply_angle_sweep.csv";
        p.x = x;
        p.y = {y, col};
        p.x_scale = 180 / kPi;
        p.y_scales = {180 / kPi, scale};
        p.xlabel = "θ1 [deg]";
        p.ylabel = "θ2 [deg]";
        p.clabel = label;
        context.output().AddPlot(p);
      }
      return;
    }
    const std::string x = in_.sweep[0].axis.name;
    const double nominal_deg =
        std::abs(in_.layup.plies[in_.sweep[0].plies[0]].angle_rad) * 180 / kPi;
    const nlohmann::json nominal_line =
        nlohmann::json::array({{{"value", nominal_deg}, {"label", "nominal layup"}}});
    PlotSpec moduli;
    moduli.file = "moduli_vs_angle.png";
    moduli.title = "Equivalent wall moduli vs winding angle of the swept plies";
    moduli.csv = "ply_angle_sweep.csv";
    moduli.x = x;
    moduli.x_scale = 180 / kPi;
    moduli.xlabel = "winding angle θ of the swept plies [deg]";
    moduli.y = {"axial_modulus_Pa", "axial_modulus_free_curvature_Pa", "hoop_modulus_Pa",
                "shear_modulus_Pa"};
    moduli.y_scales = {1e-9, 1e-9, 1e-9, 1e-9};
    moduli.labels = {"E* axial (A⁻¹, thesis)", "E* axial (ABD⁻¹, curvature free)", "E*θ hoop",
                     "G* shear"};
    moduli.ylabel = "modulus [GPa]";
    moduli.logy = true;
    moduli.vlines = nominal_line;
    context.output().AddPlot(moduli);

    PlotSpec loss = moduli;
    loss.file = "loss_factors_vs_angle.png";
    loss.title = "Strain-energy loss factors of tube bending and torsion";
    loss.y = {"bending_loss_factor", "torsion_loss_factor"};
    loss.y_scales = {1.0, 1.0};
    loss.labels = {"bending (Nx)", "torsion (Nxy)"};
    loss.ylabel = "loss factor η [-]";
    loss.logy = false;
    context.output().AddPlot(loss);

    PlotSpec buck = moduli;
    buck.file = "buckling_vs_angle.png";
    buck.title = "Torsional buckling torque: shell vs Greenhill";
    buck.y = {"shell_buckling_Nm", "greenhill_buckling_Nm", "critical_buckling_Nm"};
    buck.y_scales = {1.0, 1.0, 1.0};
    buck.labels = {"shell (long tube)", "Greenhill (pinned)", "critical"};
    buck.ylabel = "torque [N·m]";
    buck.logy = true;
    if (std::isfinite(in_.design_torque_Nm)) {
      buck.hlines =
          nlohmann::json::array({{{"value", in_.design_torque_Nm}, {"label", "design torque"}}});
    }
    context.output().AddPlot(buck);

    PlotSpec freq = moduli;
    freq.file = "frequency_vs_angle.png";
    freq.title = "First pinned–pinned bending frequency of the tube";
    freq.y = {"first_pinned_bending_Hz"};
    freq.y_scales = {1.0};
    freq.labels = {"f1 (Euler–Bernoulli, E*)"};
    freq.ylabel = "frequency [Hz]";
    freq.logy = false;
    context.output().AddPlot(freq);
  }

  LaminateInputs in_;
};

class LaminateKind final : public StudyKind {
 public:
  std::string name() const override { return "laminate"; }
  std::string summary() const override {
    return "CLT moduli, loss factors, equivalent damping, temperature law and torsional "
           "buckling of a composite tube wall, with a ply-angle sweep";
  }
  std::string needs() const override {
    return "[ply] density_kg_m3, longitudinal_modulus_GPa, transverse_modulus_GPa,\n"
           "      shear_modulus_GPa, major_poisson_ratio, longitudinal_loss_factor,\n"
           "      transverse_loss_factor, shear_loss_factor\n"
           "[layup] angles_deg (inner to outer), ply_thickness_mm\n"
           "[tube] outer_diameter_m, length_m, edges?, long_tube_formula? (lower_of_both),\n"
           "      design_torque_Nm?\n"
           "[damping] reference_frequency_Hz? (10), deformation? (\"membrane\")\n"
           "[temperature]? nominal_temperature_degF, *_sensitivity_percent_per_degF,\n"
           "      deviation_degF (axis)\n"
           "[sweep]? plies (indices), angle_deg (axis); plies_2, angle_2_deg for a 2-D map";
  }

  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    LaminateInputs in;
    std::string error;

    const material::OrthotropicPly ply = ReadPly(root.Subtable("ply"));
    in.layup = ReadLayup(root.Subtable("layup"), ply);

    const Table tube = root.Subtable("tube");
    in.tube.outer_diameter_m = tube.Quantity("outer_diameter_m", unit::kMetre, Range::Positive());
    in.tube.wall_thickness_m = in.layup.Thickness();
    if (!in.tube.IsValid(&error)) {
      tube.Fail("outer_diameter_m", error + " (the wall is the layup, " +
                                        std::to_string(in.layup.Thickness() * 1e3) + " mm)");
    }
    in.buckling.length_m = tube.Quantity("length_m", unit::kMetre, Range::Positive());
    in.buckling.edges =
        tube.Choice("edges", {"simply_supported", "clamped"}, "simply_supported") == "clamped"
            ? section::ShellEdgeCondition::kClamped
            : section::ShellEdgeCondition::kSimplySupported;
    const std::string formula = tube.Choice(
        "long_tube_formula", {"drive_shaft_design", "classical", "lower_of_both"}, "lower_of_both");
    in.buckling.long_tube = formula == "classical" ? section::LongTubeFormula::kClassical
                            : formula == "lower_of_both"
                                ? section::LongTubeFormula::kLowerOfBoth
                                : section::LongTubeFormula::kDriveShaftDesign;
    if (tube.Has("design_torque_Nm")) {
      in.design_torque_Nm =
          tube.Quantity("design_torque_Nm", unit::kNewtonMetre, Range::Positive());
    }

    const auto damping = root.OptionalSubtable("damping");
    if (damping) {
      in.wall_options.damping_reference_frequency_Hz =
          damping->Quantity("reference_frequency_Hz", unit::kHertz, Range::Closed(1e-3, 1e6), 10.0);
      in.wall_options.deformation = damping->Choice("deformation", {"membrane", "free_curvature"},
                                                    "membrane") == "free_curvature"
                                        ? material::WallDeformation::kFreeCurvature
                                        : material::WallDeformation::kMembrane;
    }
    if (!in.wall_options.IsValid(&error)) damping->Fail("reference_frequency_Hz", error);

    if (const auto temp = root.OptionalSubtable("temperature")) {
      const TemperatureLaw law = ReadTemperatureLaw(*temp);
      in.nominal_temperature_K = law.nominal_temperature_K;
      in.sensitivity = law.sensitivity;
      in.deviations_K = ReadAxis(*temp, "deviation_degF", unit::kDegFDeviation,
                                 Range::Closed(-1000, 1000), "temperature_deviation_K")
                            .values;
      // Reject deviations at which the linear law makes a modulus or the damping vanish.
      material::TemperatureDependentMaterial probe;
      probe.density_kg_m3 = 1;
      probe.nominal_youngs_modulus_Pa = probe.nominal_shear_modulus_Pa = 1;
      probe.nominal_stiffness_damping_s = 1;
      probe.nominal_temperature_K = in.nominal_temperature_K;
      probe.sensitivity = in.sensitivity;
      const auto range = material::ValidTemperatureDeviationRange(probe);
      for (double dT : in.deviations_K) {
        if (!range.Contains(dT)) {
          temp->Fail("deviation_degF",
                     "deviation " + std::to_string(dT * 9 / 5) +
                         " °F makes the linear law (Eq. 5.3) non-positive: allowed (" +
                         std::to_string(range.lowest_K * 9 / 5) + ", " +
                         std::to_string(range.highest_K * 9 / 5) + ") °F");
        }
      }
    }

    if (const auto sweep = root.OptionalSubtable("sweep")) {
      auto read_axis = [&](const char* plies_key, const char* angle_key, const char* name) {
        AngleSweepAxis a;
        const auto idx = sweep->Numbers(plies_key, Range::Closed(0, 1e6), 1, in.layup.plies.size());
        for (double d : idx) {
          if (d != std::floor(d) || d >= static_cast<double>(in.layup.plies.size())) {
            sweep->Fail(plies_key, "ply index " + std::to_string(d) +
                                       " must be an integer in [0, " +
                                       std::to_string(in.layup.plies.size() - 1) + "]");
          }
          a.plies.push_back(static_cast<std::size_t>(d));
        }
        a.axis = ReadAxis(*sweep, angle_key, unit::kDegree, Range::Closed(0, 90), name);
        return a;
      };
      in.sweep.push_back(read_axis("plies", "angle_deg", "angle_rad"));
      if (sweep->Has("plies_2") || sweep->Has("angle_2_deg")) {
        in.sweep.push_back(read_axis("plies_2", "angle_2_deg", "angle_2_rad"));
      }
    }
    return std::make_unique<LaminateStudy>(std::move(in));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeLaminateStudyKind() { return std::make_unique<LaminateKind>(); }

}  // namespace design::study
