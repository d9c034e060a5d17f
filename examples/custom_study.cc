// Writing a study kind of your own against the library API, and running it with the same
// machinery as `design run`: validated input with units in the keys, a journaled parallel sweep
// that resumes, CSV and plots, results.json.
//
// The study sizes an aluminium tube: for each wall thickness, mass per metre and the critical
// torsional buckling torque (shell vs Greenhill).
//
//   ./build/examples/example_custom_study OUT_DIR

#include <cstdio>
#include <fstream>

#include "design/section/torsional_buckling.h"
#include "design/section/tube.h"
#include "design/study/runner.h"
#include "design/study/sweep.h"

namespace {

using namespace design;
using namespace design::study;

class TubeSizing final : public PreparedStudy {
 public:
  TubeSizing(double diameter, double length, double E, double nu, double rho, GridAxis walls)
      : diameter_(diameter), length_(length), E_(E), nu_(nu), rho_(rho), walls_(std::move(walls)) {}

  StudyStatus Run(RunContext& context) const override {
    SweepSpec spec{"walls", Grid({walls_}), {"mass_per_length_kg_m", "critical_torque_Nm"}};
    struct Scratch {};
    const SweepResult r = Sweep<Scratch>(
        context, spec, [] { return Scratch{}; },
        [this](const std::vector<double>& p, std::size_t, Scratch&) {
          const section::TubeSection tube{diameter_, p[0]};
          section::TorsionalBucklingOptions o;
          o.length_m = length_;
          const auto b = section::TorsionalBuckling(tube, section::IsotropicWall(E_, nu_, p[0]), o);
          return std::vector<double>{section::MassPerLength(tube, rho_), b.critical_Nm};
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    context.output().WriteTable("sizing.csv", r.table);
    PlotSpec plot;
    plot.file = "sizing.png";
    plot.title = "Critical torsional buckling torque vs wall thickness";
    plot.csv = "sizing.csv";
    plot.x = "wall_thickness_m";
    plot.x_scale = 1e3;
    plot.xlabel = "wall thickness [mm]";
    plot.y = {"critical_torque_Nm"};
    plot.ylabel = "torque [N·m]";
    context.output().AddPlot(plot);
    return {StudyStatus::Code::kComplete, "tube sized"};
  }

 private:
  double diameter_, length_, E_, nu_, rho_;
  GridAxis walls_;
};

class TubeSizingKind final : public StudyKind {
 public:
  std::string name() const override { return "tube_sizing"; }
  std::string summary() const override { return "mass and buckling torque vs wall thickness"; }
  std::string needs() const override { return "[tube] outer_diameter_m, length_m, wall_mm (axis)"; }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    const Table t = root.Subtable("tube");
    return std::make_unique<TubeSizing>(
        t.Quantity("outer_diameter_m", unit::kMetre, Range::Positive()),
        t.Quantity("length_m", unit::kMetre, Range::Positive()),
        t.Quantity("youngs_modulus_GPa", unit::kGigapascal, Range::Positive(), 75),
        t.Number("poisson_ratio", Range::Closed(0, 0.5), 0.389),
        t.Quantity("density_kg_m3", unit::kDensity, Range::Positive(), 2800),
        ReadAxis(t, "wall_mm", unit::kMillimetre, Range::Closed(0.1, 20), "wall_thickness_m"));
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "tube_sizing_out";
  // A registry of your own: the toolkit's kinds plus yours. No global registration.
  StudyRegistry registry = BuiltinStudies();
  registry.Add(std::make_unique<TubeSizingKind>());

  const std::string file = out + ".toml";
  std::ofstream(file) << "kind = \"tube_sizing\"\n[tube]\nouter_diameter_m = 0.1143\n"
                         "length_m = 3.335\nwall_mm = { from = 0.8, to = 3.0, count = 23 }\n";
  RunOptions options;
  options.output_dir = out;
  options.parallelism.num_threads = 2;
  SilentProgress progress;
  try {
    const RunReport report = RunStudyFile(registry, file, options, progress);
    std::printf("%s; %s; results in %s\n", report.status.message.c_str(),
                report.plots.message.c_str(), report.results_json.c_str());
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
