// The `floquet` study: Floquet stability of a user's linear periodic system
// E(t) x' = A(t) x written in the study file as Fourier coefficient matrices (issue 5).

#include <cmath>
#include <cstdio>

#include "design/core/units.h"
#include "design/floquet/floquet.h"
#include "design/study/kinds.h"
#include "design/study/results/floquet.h"

namespace design::study {
namespace {

using floquet::FourierMatrix;

using units::kPi;

FourierMatrix ReadFourierMatrix(const Table& t, const std::string& name) {
  FourierMatrix f;
  f.mean = t.Matrix(name + "_mean", Range::Any());
  if (f.mean.rows() != f.mean.cols()) t.Fail(name + "_mean", "must be square");
  for (const Table& h : t.TableArray(name + "_harmonics")) {
    floquet::MatrixHarmonic mh;
    mh.order = static_cast<int>(h.Integer("order", 1, 10000));
    if (h.Has("sine")) mh.sine = h.Matrix("sine", Range::Any());
    if (h.Has("cosine")) mh.cosine = h.Matrix("cosine", Range::Any());
    for (const auto* m : {&mh.sine, &mh.cosine}) {
      if (m->size() && (m->rows() != f.mean.rows() || m->cols() != f.mean.cols())) {
        h.Fail(m == &mh.sine ? "sine" : "cosine", "must have the size of " + name + "_mean (" +
                                                      std::to_string(f.mean.rows()) + "x" +
                                                      std::to_string(f.mean.cols()) + ")");
      }
    }
    if (!mh.sine.size() && !mh.cosine.size()) h.Fail("order", "give sine and/or cosine");
    f.harmonics.push_back(std::move(mh));
  }
  return f;
}

class FloquetStudy final : public PreparedStudy {
 public:
  FloquetStudy(floquet::PeriodicSystem system, floquet::FloquetOptions options, bool frozen)
      : system_(std::move(system)), options_(options), frozen_(frozen) {}

  StudyStatus Run(RunContext& context) const override {
    FloquetStudyResults results;
    results.states = system_.num_states();
    results.period_s = system_.period_s;
    if (frozen_) {
      const floquet::PreparedSystem prepared(system_);
      results.frozen_phase = floquet::AnalyzeFrozenPhase(prepared);
      context.results() = ToJson(results);
      return {StudyStatus::Code::kComplete,
              "frozen-phase verdict: " + FloquetVerdictName(results.frozen_phase->verdict)};
    }
    const floquet::FloquetResult& r =
        results.floquet.emplace(floquet::AnalyzeFloquet(system_, options_));
    context.results() = ToJson(results);
    CsvTable t;
    t.comment = "Floquet multipliers mu (eigenvalues of the monodromy) and exponents ln(mu)/T";
    t.columns = {"multiplier_re",     "multiplier_im",   "multiplier_abs", "exponent_re_per_s",
                 "exponent_im_rad_s", "frequency_rad_s", "nominal_mode",   "participation"};
    for (const auto& m : r.multipliers) {
      t.rows.push_back({m.multiplier.real(), m.multiplier.imag(), std::abs(m.multiplier),
                        m.exponent_per_s.real(), m.exponent_per_s.imag(), m.frequency_rad_s,
                        static_cast<double>(m.nominal_mode), m.participation});
    }
    context.output().WriteTable("multipliers.csv", t);
    PlotSpec p;
    p.kind = "complex_plane";
    p.file = "multipliers.png";
    p.title = "Floquet multipliers (stable inside the unit circle)";
    p.csv = "multipliers.csv";
    p.x = "multiplier_re";
    p.y = {"multiplier_im"};
    p.xlabel = "Re μ";
    p.ylabel = "Im μ";
    context.output().AddPlot(p);
    return {StudyStatus::Code::kComplete,
            "Floquet verdict: " + FloquetVerdictName(r.verdict) + " (" + r.BriefReport() + ")"};
  }

 private:
  floquet::PeriodicSystem system_;
  floquet::FloquetOptions options_;
  bool frozen_;
};

class FloquetKind final : public StudyKind {
 public:
  std::string name() const override { return "floquet"; }
  std::string summary() const override {
    return "Floquet multipliers, exponents and verdict of a periodic system E(t)x' = A(t)x "
           "given as Fourier coefficient matrices";
  }
  std::string needs() const override {
    return "[system] period_s (or speed_rpm + periods_per_revolution), A_mean,\n"
           "      [[system.A_harmonics]] order, sine?, cosine?; E_mean?, [[system.E_harmonics]]\n"
           "[analysis]? method (automatic | exponential_rk4 | magnus4 | lawson4 | rk4 | dopri54),\n"
           "      multiplier_tolerance, frozen (zero-speed worst case over the frozen angle)";
  }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    const Table s = root.Subtable("system");
    floquet::PeriodicSystem system;
    if (s.Has("period_s") == s.Has("speed_rpm")) {
      s.Fail("period_s", "give exactly one of period_s or speed_rpm");
    }
    // A period outside [1 ns, 1e9 s] has no meaning for a drive and, far below it, the
    // exponents ln(mu)/T lose their digits ("marginal, error 0" for a stable system at 1e-20 s,
    // NaN at 1e-320 s): refused here, where the line is known (the library refuses below
    // floquet::kMinPeriodS as well).
    const Range period_range = Range::Closed(1e-9, 1e9);
    if (s.Has("period_s")) {
      system.period_s = s.Quantity("period_s", unit::kSecond, period_range);
    } else {
      const double omega = s.Quantity("speed_rpm", unit::kRpm, Range::Positive());
      // NCV couplings repeat twice per revolution: T = 2 pi / (2 Omega).
      const double per_rev = s.Number("periods_per_revolution", Range::Closed(1, 1000), 2);
      system.period_s = 2 * kPi / (per_rev * omega);
      if (!period_range.Contains(system.period_s)) {
        char period[32];
        std::snprintf(period, sizeof period, "%.6g", system.period_s);
        s.Fail("speed_rpm", std::string("gives a period T = 2 pi / (periods_per_revolution x ") +
                                "speed) = " + period + " s outside the allowed " +
                                period_range.ToString() + " s");
      }
    }
    system.A = ReadFourierMatrix(s, "A");
    if (s.Has("E_mean")) system.E = ReadFourierMatrix(s, "E");
    std::string error;
    if (!system.IsValid(&error)) s.Fail("A_mean", error);

    floquet::FloquetOptions options;
    bool frozen = false;
    if (const auto a = root.OptionalSubtable("analysis")) {
      std::vector<std::string> names = floquet::MethodNames();
      names.push_back("dormand_prince");  // the name this kind used before "dopri54"
      floquet::MethodFromName(a->Choice("method", names, "automatic"), &options.method);
      options.multiplier_tolerance = a->Number("multiplier_tolerance", Range::Closed(1e-14, 1e-1),
                                               options.multiplier_tolerance);
      frozen = a->Boolean("frozen", false);
    }
    if (!options.IsValid(&error)) root.Fail("analysis", error);
    return std::make_unique<FloquetStudy>(std::move(system), options, frozen);
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeFloquetStudyKind() { return std::make_unique<FloquetKind>(); }

}  // namespace design::study
