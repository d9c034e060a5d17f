// The `hinf` study: H∞ synthesis of a user's generalised plant written in the study file as
// matrices (arrays of rows), issue 18. The study edge reads the plant, calls
// hinf::SynthesizeHinf once, checks the closed loop's norm by the two independent methods and
// writes γ, the controller and the closed loop's singular values.

#include <algorithm>
#include <cmath>

#include "design/hinf/norm.h"
#include "design/hinf/synthesis.h"
#include "design/hinf/zeros.h"
#include "design/study/kinds.h"
#include "design/study/results/hinf.h"

namespace design::study {
namespace {

// Reads matrix `key` of `rows` x `cols` (a negative size: any, and returned through it); an
// absent optional matrix is zero.
Eigen::MatrixXd ReadBlock(const Table& t, const std::string& key, Eigen::Index rows,
                          Eigen::Index cols, bool required) {
  if (!t.Has(key)) {
    if (required) t.Fail(key, "is required (an array of rows)");
    return Eigen::MatrixXd::Zero(rows, cols);
  }
  const Eigen::MatrixXd m = t.Matrix(key, Range::Any());
  if ((rows >= 0 && m.rows() != rows) || (cols >= 0 && m.cols() != cols)) {
    t.Fail(key, "must be " + std::to_string(rows) + "x" + std::to_string(cols) + " (is " +
                    std::to_string(m.rows()) + "x" + std::to_string(m.cols()) + ")");
  }
  return m;
}

class HinfStudy final : public PreparedStudy {
 public:
  HinfStudy(hinf::GeneralizedPlant plant, hinf::HinfSynthesisOptions options, double w_min,
            double w_max, int num_w)
      : plant_(std::move(plant)), options_(options), w_min_(w_min), w_max_(w_max), num_w_(num_w) {}

  StudyStatus Run(RunContext& context) const override {
    HinfStudyResults results;
    results.states = plant_.system.num_states();
    results.disturbances = plant_.num_disturbances();
    results.controls = plant_.num_controls;
    results.performance_outputs = plant_.num_performance();
    results.measurements = plant_.num_measurements;
    results.synthesis = hinf::SynthesizeHinf(plant_, options_);
    results.relative_tolerance = options_.relative_tolerance;
    const hinf::HinfSynthesisResult& r = results.synthesis;
    // Transmission zeros of the control path u -> y (G22): what feedback cannot move.
    const hinf::StateSpace g22{plant_.system.A, plant_.B2(), plant_.C2(), plant_.D22()};
    results.control_path_zeros = hinf::TransmissionZeros(g22);
    if (!HasController(r)) {
      context.results() = ToJson(results);
      return {StudyStatus::Code::kComplete, "H-infinity synthesis failed: " + r.message};
    }
    context.output().WriteTable("controller_A.csv", MatrixTable(r.controller.A, "controller Ak"));
    context.output().WriteTable("controller_B.csv", MatrixTable(r.controller.B, "controller Bk"));
    context.output().WriteTable("controller_C.csv", MatrixTable(r.controller.C, "controller Ck"));
    context.output().WriteTable("controller_D.csv", MatrixTable(r.controller.D, "controller Dk"));

    // The check: the loop as synthesised (with any regularising channels) by AB13DD and by the
    // Eigen Hamiltonian bisection; both must lie in [gamma_lower, gamma].
    const hinf::StateSpace loop = hinf::LowerLft(r.synthesized_plant, r.controller);
    HinfClosedLoopNormCheck& check = results.closed_loop_norm.emplace();
    check.ab13dd = hinf::HinfNorm(loop);
    check.hamiltonian_bisection = hinf::HinfNormByHamiltonianBisection(loop);
    check.plant_as_given = hinf::HinfNorm(r.closed_loop);
    const double slicot = check.ab13dd.norm;
    check.relative_difference = std::abs(slicot - check.hamiltonian_bisection.norm) / slicot;
    check.within_gamma_bracket =
        slicot <= r.gamma * (1 + 1e-9) && slicot >= r.gamma_lower * (1 - 1e-9);
    context.results() = ToJson(results);

    // Singular values of the closed loop over frequency, with gamma as a reference line.
    std::vector<double> w(static_cast<std::size_t>(num_w_));
    for (int k = 0; k < num_w_; ++k) {
      w[static_cast<std::size_t>(k)] =
          w_min_ * std::pow(w_max_ / w_min_, static_cast<double>(k) / (num_w_ - 1));
    }
    const Eigen::MatrixXd sv = hinf::SingularValuesOverFrequency(r.closed_loop, w);
    CsvTable t;
    t.comment = "singular values of the closed loop w -> z (plant as given) vs frequency";
    t.columns = {"frequency_rad_s"};
    PlotSpec p;
    for (Eigen::Index c = 0; c < sv.cols(); ++c) {
      t.columns.push_back("sigma_" + std::to_string(c + 1));
      p.y.push_back(t.columns.back());
    }
    for (std::size_t k = 0; k < w.size(); ++k) {
      std::vector<double> row{w[k]};
      for (Eigen::Index c = 0; c < sv.cols(); ++c) {
        row.push_back(sv(static_cast<Eigen::Index>(k), c));
      }
      t.rows.push_back(row);
    }
    context.output().WriteTable("closed_loop_sigma.csv", t);
    p.kind = "line";
    p.file = "closed_loop_sigma.png";
    p.title = "Closed-loop singular values (H-infinity controller)";
    p.csv = "closed_loop_sigma.csv";
    p.x = "frequency_rad_s";
    p.xlabel = "frequency [rad/s]";
    p.ylabel = "singular value [-]";
    p.logx = true;
    p.logy = true;
    p.hlines = nlohmann::json::array({{{"value", r.gamma}, {"label", "gamma"}}});
    context.output().AddPlot(p);
    const std::string verdict = "gamma = " + std::to_string(r.gamma) + " (" + r.BriefReport() +
                                "); closed-loop norm " + std::to_string(check.ab13dd.norm);
    return {StudyStatus::Code::kComplete, verdict};
  }

 private:
  hinf::GeneralizedPlant plant_;
  hinf::HinfSynthesisOptions options_;
  double w_min_, w_max_;
  int num_w_;
};

class HinfKind final : public StudyKind {
 public:
  std::string name() const override { return "hinf"; }
  std::string summary() const override {
    return "H-infinity output-feedback synthesis of a generalised plant (SLICOT SB10FD, "
           "gamma-iteration), the controller, and the closed-loop norm checked two ways";
  }
  std::string needs() const override {
    return "[plant] A, B1, B2, C1, C2 (arrays of rows), D11?, D12?, D21?, D22? (default 0)\n"
           "[synthesis]? relative_tolerance, initial_gamma (0: automatic), max_gamma,\n"
           "      regularization (automatic | always | never), control_weight,\n"
           "      measurement_noise_weight, stability_margin_per_s\n"
           "[output]? frequency_min_rad_s, frequency_max_rad_s, num_frequencies";
  }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    const Table s = root.Subtable("plant");
    const Eigen::MatrixXd A = ReadBlock(s, "A", -1, -1, true);
    if (A.rows() != A.cols() || A.rows() == 0) s.Fail("A", "must be square and not empty");
    const Eigen::Index n = A.rows();
    const Eigen::MatrixXd B1 = ReadBlock(s, "B1", n, -1, true);
    const Eigen::MatrixXd B2 = ReadBlock(s, "B2", n, -1, true);
    const Eigen::MatrixXd C1 = ReadBlock(s, "C1", -1, n, true);
    const Eigen::MatrixXd C2 = ReadBlock(s, "C2", -1, n, true);
    const Eigen::Index m1 = B1.cols(), m2 = B2.cols(), p1 = C1.rows(), p2 = C2.rows();
    const Eigen::MatrixXd D11 = ReadBlock(s, "D11", p1, m1, false);
    const Eigen::MatrixXd D12 = ReadBlock(s, "D12", p1, m2, false);
    const Eigen::MatrixXd D21 = ReadBlock(s, "D21", p2, m1, false);
    const Eigen::MatrixXd D22 = ReadBlock(s, "D22", p2, m2, false);
    hinf::GeneralizedPlant plant =
        hinf::MakeGeneralizedPlant(A, B1, B2, C1, C2, D11, D12, D21, D22);
    std::string error;
    if (!plant.IsValid(&error)) s.Fail("A", error);

    hinf::HinfSynthesisOptions o;
    if (const auto t = root.OptionalSubtable("synthesis")) {
      o.relative_tolerance =
          t->Number("relative_tolerance", Range::Closed(1e-9, 0.5), o.relative_tolerance);
      o.initial_gamma = t->Number("initial_gamma", Range::NonNegative(), o.initial_gamma);
      o.max_gamma = t->Number("max_gamma", Range::Positive(), o.max_gamma);
      const std::string reg =
          t->Choice("regularization", {"automatic", "always", "never"}, "automatic");
      o.regularization = reg == "always"  ? hinf::Regularization::kAlways
                         : reg == "never" ? hinf::Regularization::kNever
                                          : hinf::Regularization::kAutomatic;
      o.control_weight = t->Number("control_weight", Range::Positive(), o.control_weight);
      o.measurement_noise_weight =
          t->Number("measurement_noise_weight", Range::Positive(), o.measurement_noise_weight);
      o.stability_margin_per_s =
          t->Number("stability_margin_per_s", Range::NonNegative(), o.stability_margin_per_s);
    }
    if (!o.IsValid(&error)) root.Fail("synthesis", error);
    double w_min = 1e-2, w_max = 1e4;
    int num_w = 400;
    if (const auto t = root.OptionalSubtable("output")) {
      w_min = t->Number("frequency_min_rad_s", Range::Positive(), w_min);
      w_max = t->Number("frequency_max_rad_s", Range::Positive(), w_max);
      if (!(w_max > w_min)) t->Fail("frequency_max_rad_s", "must exceed frequency_min_rad_s");
      num_w = static_cast<int>(t->Integer("num_frequencies", 2, 100000, num_w));
    }
    return std::make_unique<HinfStudy>(std::move(plant), o, w_min, w_max, num_w);
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeHinfStudyKind() { return std::make_unique<HinfKind>(); }

}  // namespace design::study
