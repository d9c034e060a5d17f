// The `ncv_stability` study: the non-dimensional two-segment driveline of thesis Ch. 3
// (design/robust/two_segment_driveline.h) — the nominal whirl speeds against the external/internal
// damping ratio (Fig. 3.2, Eq. 3.27) and Floquet stability maps over misalignment or load torque
// and shaft speed (Figs. 3.3–3.8), on speed axes refined around the combination speeds of
// Eq. 3.31.

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "design/core/units.h"
#include "design/robust/two_segment_driveline.h"
#include "design/study/kinds.h"
#include "design/study/results/ncv_stability.h"
#include "design/study/sweep.h"

namespace design::study {
namespace {

using units::kPi;
constexpr double kRadToDeg = 180.0 / kPi;

struct WhirlInputs {
  bool enabled{false};
  std::vector<double> damping_ratio_ratios;  // c_d/(2ζ)
  double max_speed{7.0};
};

struct MapInputs {
  std::string name;
  std::string title;
  std::vector<double> dampers;            // c_d
  std::vector<double> torque_fractions;   // τ/τmax
  std::vector<double> misalignments_rad;  // δ = −γ
  robust::SpeedAxisOptions speed;
};

struct NcvInputs {
  robust::TwoSegmentDrivelineParameters driveline;
  floquet::FloquetOptions floquet;
  double harmonic_tolerance{1e-9};
  coupling::NcvFourierOptions fourier = robust::TwoSegmentFourierOptions();
  WhirlInputs whirl;
  std::vector<MapInputs> maps;
};

// Shortest "%g" text of a number (names files and labels).
std::string G(double x) { return ShortestG(x); }

// "(f1_fw + f_phi)/2" → "(f1 + f_phi)/2": the thesis labels the zones by the non-rotating
// frequencies (Eq. 3.32–3.33).
std::string ThesisLabel(std::string label) {
  for (const char* tag : {"_bw", "_fw"}) {
    for (std::size_t p = label.find(tag); p != std::string::npos; p = label.find(tag)) {
      label.erase(p, 3);
    }
  }
  return label;
}

// Unstable intervals of one line of the map (speed ascending): [first, last] unstable speeds
// and the edges half-way to the neighbouring stable points.
std::vector<NcvUnstableInterval> UnstableIntervals(const std::vector<double>& speeds,
                                                   const std::vector<double>& unstable) {
  std::vector<NcvUnstableInterval> zones;
  const std::size_t n = speeds.size();
  std::size_t i = 0;
  while (i < n) {
    if (unstable[i] < 0.75) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < n && unstable[j + 1] > 0.75) ++j;
    const double lo = i == 0 ? speeds[0] : 0.5 * (speeds[i - 1] + speeds[i]);
    const double hi = j + 1 == n ? speeds[n - 1] : 0.5 * (speeds[j] + speeds[j + 1]);
    zones.push_back({speeds[i], speeds[j], lo, hi, j - i + 1});
    i = j + 1;
  }
  return zones;
}

class NcvStabilityStudy final : public PreparedStudy {
 public:
  explicit NcvStabilityStudy(NcvInputs in) : in_(std::move(in)) {}

  StudyStatus Run(RunContext& context) const override {
    NcvStabilityStudyResults results;
    results.model = robust::BuildTwoSegmentModalModel(in_.driveline);
    results.static_windup_at_max_torque_rad =
        results.model.max_torque / results.model.torsion_stiffness;
    std::string done;
    // The whirl sweep and the maps are independent: a shard does its slice of each in one go.
    StudyStatus pending;
    if (in_.whirl.enabled) {
      const StudyStatus s = RunWhirl(context, &results);
      if (!ContinueAfter(context, s, &pending)) return pending;
      done += "nominal whirl speeds";
    }
    for (const MapInputs& map : in_.maps) {
      const StudyStatus s = RunMap(context, map, &results);
      if (!ContinueAfter(context, s, &pending)) return pending;
      done += (done.empty() ? "" : ", ") + std::string("map ") + map.name;
    }
    if (pending.code != StudyStatus::Code::kComplete) return pending;
    context.results() = ToJson(results);
    return {StudyStatus::Code::kComplete, done.empty() ? "model written" : done};
  }

 private:
  robust::TwoSegmentModalModel ModelWithDamper(double cd) const {
    robust::TwoSegmentDrivelineParameters p = in_.driveline;
    p.damper_coefficient = cd;
    return robust::BuildTwoSegmentModalModel(p);
  }

  // The whirl sweep and each map, once complete, add their part to `results`.
  StudyStatus RunWhirl(RunContext& context, NcvStabilityStudyResults* results) const {
    const double zeta = in_.driveline.bending_damping_ratio;
    SweepSpec spec{
        "whirl",
        Grid({GridAxis{"damping_ratio_ratio", in_.whirl.damping_ratio_ratios}}),
        {"damper_cd", "whirl_speed_mode1", "whirl_speed_mode2", "whirl_speed_overall",
         "closed_form_mode1", "closed_form_mode2", "thesis_eq3_27_mode1", "thesis_eq3_27_mode2"}};
    struct NoWorkspace {};
    const double max_speed = in_.whirl.max_speed;
    const SweepResult r = Sweep<NoWorkspace>(
        context, spec, [] { return NoWorkspace{}; },
        [&](const std::vector<double>& p, std::size_t, NoWorkspace&) {
          const double cd = 2.0 * zeta * p[0];
          const robust::TwoSegmentModalModel m = ModelWithDamper(cd);
          const int modes = std::min(2, m.bending_modes);
          auto finite = [](double x) { return std::isfinite(x) ? x : std::nan(""); };
          std::vector<double> out{cd};
          for (int mode = 1; mode <= 2; ++mode) {
            out.push_back(mode <= modes ? finite(robust::NominalWhirlSpeed(m, mode, max_speed))
                                        : std::nan(""));
          }
          out.push_back(finite(robust::NominalWhirlSpeed(m, 0, max_speed)));
          for (int mode = 1; mode <= 2; ++mode) {
            out.push_back(mode <= modes ? finite(robust::ClosedFormWhirlSpeed(m, mode))
                                        : std::nan(""));
          }
          out.push_back(m.bending_frequency_1 * (1.0 + p[0]));  // Eq. 3.27 as printed
          out.push_back(m.bending_frequency_2);
          return out;
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    CsvTable t = r.table;
    t.comment =
        "Nominal system whirl speeds (thesis Fig. 3.2, Eq. 3.27): lowest shaft speed f0 with a "
        "positive eigenvalue real part, per bending mode (block of shaft 1) and overall; "
        "closed form sqrt(k/(r(m r - g))), r = c_i/(c_i + c_e); Eq. 3.27 f1(1 + c_d/(2 zeta)), f2";
    context.output().WriteTable("whirl_speed.csv", t);
    PlotSpec p;
    p.file = "fig3_2_whirl_speed.png";
    p.title = "Nominal whirl speed vs external/internal damping ratio (thesis Fig. 3.2)";
    p.csv = "whirl_speed.csv";
    p.x = "damping_ratio_ratio";
    p.xlabel = "c_d / (2ζ)";
    p.y = {"whirl_speed_mode1", "whirl_speed_mode2", "whirl_speed_overall", "thesis_eq3_27_mode1"};
    p.labels = {"1st mode whirl speed (Floquet-free eigenvalues)", "2nd mode whirl speed",
                "overall whirl speed f_w (unstable above)", "Eq. 3.27: f1(1 + c_d/2ζ)"};
    p.ylabel = "N.D. shaft speed f0";
    p.hlines = nlohmann::json::array();
    const robust::TwoSegmentModalModel m0 = ModelWithDamper(0.0);
    p.hlines.push_back({{"value", m0.bending_frequency_1}, {"label", "f1"}});
    p.hlines.push_back({{"value", m0.bending_frequency_2}, {"label", "f2"}});
    context.output().AddPlot(p);
    // Headline numbers: onset without damper and at c_d = 0.003 (Fig. 3.3c: f_w = 1.75).
    for (double cd : {0.0, 0.003}) {
      const robust::TwoSegmentModalModel m = ModelWithDamper(cd);
      results->whirl.push_back({cd, robust::NominalWhirlSpeed(m, 1, max_speed),
                                robust::ClosedFormWhirlSpeed(m, 1),
                                m.bending_frequency_1 * (1.0 + cd / (2 * zeta))});
    }
    return {StudyStatus::Code::kComplete, "whirl"};
  }

  StudyStatus RunMap(RunContext& context, const MapInputs& map,
                     NcvStabilityStudyResults* results) const {
    std::vector<robust::TwoSegmentModalModel> models;
    for (double cd : map.dampers) models.push_back(ModelWithDamper(cd));
    std::vector<robust::CombinationSpeed> centres;
    const std::vector<double> speeds = robust::BuildSpeedAxis(models, map.speed, &centres);
    const double tau_max = models.front().max_torque;

    SweepSpec spec{
        map.name,
        Grid({GridAxis{"damper_cd", map.dampers}, GridAxis{"torque_fraction", map.torque_fractions},
              GridAxis{"misalignment_rad", map.misalignments_rad}, GridAxis{"speed_f0", speeds}}),
        {"max_real_exponent", "spectral_radius", "unstable", "dominant_frequency",
         "dominant_nominal_mode", "steps", "floquet_status"}};

    // Per thread: the kinematics of the last (misalignment, torque) seen — the sweep's last
    // axis is the speed, so consecutive points share it — and the Floquet workspace. Both are
    // caches of deterministic functions of the point: results do not depend on the order.
    struct Workspace {
      std::map<std::pair<double, double>, robust::TwoSegmentKinematics> kinematics;
      robust::TwoSegmentStabilityWorkspace stability;
    };
    const SweepResult r = Sweep<Workspace>(
        context, spec, [] { return Workspace{}; },
        [&](const std::vector<double>& p, std::size_t, Workspace& ws) {
          const std::size_t damper_index = static_cast<std::size_t>(
              std::find(map.dampers.begin(), map.dampers.end(), p[0]) - map.dampers.begin());
          const robust::TwoSegmentModalModel& model = models[damper_index];
          const std::pair<double, double> key{p[2], p[1]};
          auto it = ws.kinematics.find(key);
          if (it == ws.kinematics.end()) {
            if (ws.kinematics.size() > 64) ws.kinematics.clear();
            it = ws.kinematics
                     .emplace(key, robust::ComputeTwoSegmentKinematics(model, p[2], p[1] * tau_max,
                                                                       in_.fourier))
                     .first;
          }
          const floquet::FloquetResult f = robust::AnalyzeTwoSegmentStability(
              model, it->second, p[3], in_.floquet, &ws.stability, in_.harmonic_tolerance);
          const floquet::FloquetMultiplier& top = f.multipliers.front();
          const double unstable = f.verdict == floquet::Verdict::kUnstable ? 1.0
                                  : f.verdict == floquet::Verdict::kStable ? 0.0
                                                                           : 0.5;
          return std::vector<double>{f.max_real_exponent_per_s,
                                     f.spectral_radius,
                                     unstable,
                                     std::abs(top.frequency_rad_s),
                                     static_cast<double>(top.nominal_mode),
                                     static_cast<double>(f.steps),
                                     static_cast<double>(static_cast<int>(f.status))};
        });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    results->maps[map.name] = WriteMap(context, map, speeds, centres, r.table);
    return {StudyStatus::Code::kComplete, map.name};
  }

  // Writes the map's tables and plots and returns what results.json reports of it.
  NcvMapResults WriteMap(RunContext& context, const MapInputs& map,
                         const std::vector<double>& speeds,
                         const std::vector<robust::CombinationSpeed>& centres,
                         const CsvTable& all) const {
    NcvMapResults result;
    result.title = map.title;
    result.speed_points = speeds.size();
    result.combination_speeds = centres;
    // One labelled line per distinct thesis label (the backward/forward splits are ~1e-4).
    nlohmann::json vlines = nlohmann::json::array();
    std::map<std::string, double> first_of_label;
    for (const auto& c : centres) {
      const std::string label = ThesisLabel(c.label);
      if (c.sum && c.speed >= map.speed.min_speed && c.speed <= map.speed.max_speed &&
          first_of_label.emplace(label, c.speed).second) {
        vlines.push_back({{"value", c.speed}, {"label", label}});
      }
    }
    CsvTable whole = all;
    whole.comment = "Floquet stability map " + map.name + ": " + map.title;
    context.output().WriteTable(map.name + ".csv", whole);

    const bool misalignment_is_y =
        map.misalignments_rad.size() > 1 || map.torque_fractions.size() == 1;
    const std::size_t n_speed = speeds.size();
    const std::size_t n_mis = map.misalignments_rad.size();
    const std::size_t n_tau = map.torque_fractions.size();
    const std::size_t col_unstable = all.Column("unstable");
    const std::size_t col_exp = all.Column("max_real_exponent");
    auto row_of = [&](std::size_t d, std::size_t t, std::size_t m, std::size_t s) {
      return ((d * n_tau + t) * n_mis + m) * n_speed + s;
    };
    // One slice per (damper, torque) with misalignment as y, or per damper with torque as y.
    const std::size_t outer = misalignment_is_y ? n_tau : n_mis;
    for (std::size_t d = 0; d < map.dampers.size(); ++d) {
      for (std::size_t o = 0; o < outer; ++o) {
        const double cd = map.dampers[d];
        const double tau = misalignment_is_y ? map.torque_fractions[o] : -1;
        const double mis = misalignment_is_y ? -1 : map.misalignments_rad[o];
        std::string tag = map.name + "_cd" + G(cd);
        tag += misalignment_is_y ? "_tau" + G(tau) : "_mis" + G(mis * kRadToDeg) + "deg";
        CsvTable t;
        t.columns = all.columns;
        const std::size_t n_y = misalignment_is_y ? n_mis : n_tau;
        NcvMapSlice slice;
        slice.csv = tag + ".csv";
        slice.damper_cd = cd;
        if (misalignment_is_y) {
          slice.torque_fraction = tau;
        } else {
          slice.misalignment_deg = mis * kRadToDeg;
        }
        for (std::size_t y = 0; y < n_y; ++y) {
          std::vector<double> unstable;
          for (std::size_t s = 0; s < n_speed; ++s) {
            const std::size_t row = misalignment_is_y ? row_of(d, o, y, s) : row_of(d, y, o, s);
            t.rows.push_back(all.rows[row]);
            unstable.push_back(all.rows[row][col_unstable]);
          }
          const double yv = misalignment_is_y ? map.misalignments_rad[y] : map.torque_fractions[y];
          NcvMapLine& line = slice.lines.emplace_back();
          if (misalignment_is_y) {
            line.misalignment_deg = yv * kRadToDeg;
          } else {
            line.torque_fraction = yv;
          }
          line.unstable_intervals = UnstableIntervals(speeds, unstable);
        }
        t.comment = "Slice of map " + map.name + " at c_d = " + G(cd) +
                    (misalignment_is_y ? ", tau/tau_max = " + G(tau)
                                       : ", misalignment = " + G(mis * kRadToDeg) + " deg");
        context.output().WriteTable(tag + ".csv", t);
        result.slices.push_back(std::move(slice));
        PlotSpec p;
        p.kind = "heatmap";
        p.file = tag + ".png";
        p.title = map.title + " — c_d = " + G(cd) +
                  (misalignment_is_y ? ", τ = " + G(tau) + " τmax"
                                     : ", δ = −γ = " + G(mis * kRadToDeg) + "°");
        p.csv = tag + ".csv";
        p.x = "speed_f0";
        p.xlabel = "N.D. shaft speed f0";
        if (misalignment_is_y) {
          p.y = {"misalignment_rad", "unstable"};
          p.y_scales = {kRadToDeg, 1.0};
          p.ylabel = "offset misalignment δ = −γ [deg]";
        } else {
          p.y = {"torque_fraction", "unstable"};
          p.y_scales = {1.0, 1.0};
          p.ylabel = "τ / τmax";
        }
        p.clabel = "unstable (1) / stable (0)";
        p.categories = nlohmann::json::array(
            {{{"value", 0}, {"label", "stable"}, {"color", "#2ca02c"}},
             {{"value", 0.5}, {"label", "inconclusive"}, {"color", "#bcbd22"}},
             {{"value", 1}, {"label", "unstable"}, {"color", "#d62728"}}});
        p.vlines = vlines;
        context.output().AddPlot(p);
        PlotSpec e = p;
        e.file = tag + "_exponent.png";
        e.title = "max Re λ (Floquet) — " + p.title;
        e.y[1] = "max_real_exponent";
        e.clabel = "max Re λ [1/N.D. time]";
        e.categories = nlohmann::json::array();
        e.center = 0.0;  // stable below zero
        context.output().AddPlot(e);
      }
    }
    (void)col_exp;

    // Threshold lines (the thesis overlays the boundaries of several c_d): the lowest y at which
    // each speed is unstable, one column per damper value (NaN where stable throughout).
    for (std::size_t o = 0; o < outer; ++o) {
      CsvTable th;
      th.columns = {"speed_f0"};
      for (double cd : map.dampers) th.columns.push_back("threshold_cd" + G(cd));
      const std::size_t n_y = misalignment_is_y ? n_mis : n_tau;
      for (std::size_t s = 0; s < n_speed; ++s) {
        std::vector<double> row{speeds[s]};
        for (std::size_t d = 0; d < map.dampers.size(); ++d) {
          double threshold = std::nan("");
          for (std::size_t y = 0; y < n_y; ++y) {
            const std::size_t rr = misalignment_is_y ? row_of(d, o, y, s) : row_of(d, y, o, s);
            if (all.rows[rr][col_unstable] > 0.75) {
              const double yv = misalignment_is_y ? map.misalignments_rad[y] * kRadToDeg
                                                  : map.torque_fractions[y];
              threshold = yv;
              break;
            }
          }
          row.push_back(threshold);
        }
        th.rows.push_back(row);
      }
      std::string tag =
          map.name + (misalignment_is_y ? "_tau" + G(map.torque_fractions[o])
                                        : "_mis" + G(map.misalignments_rad[o] * kRadToDeg) + "deg");
      th.comment = "Lowest " +
                   std::string(misalignment_is_y ? "misalignment [deg]" : "tau/tau_max") +
                   " at which each speed is unstable, per damper value (NaN: stable throughout)";
      context.output().WriteTable(tag + "_threshold.csv", th);
      PlotSpec p;
      p.file = tag + "_threshold.png";
      p.title = map.title + " — instability threshold per c_d";
      p.csv = tag + "_threshold.csv";
      p.x = "speed_f0";
      p.xlabel = "N.D. shaft speed f0";
      for (double cd : map.dampers) {
        p.y.push_back("threshold_cd" + G(cd));
        p.labels.push_back("c_d = " + G(cd));
      }
      p.ylabel =
          misalignment_is_y ? "lowest unstable misalignment [deg]" : "lowest unstable τ/τmax";
      p.vlines = vlines;
      context.output().AddPlot(p);
    }
    return result;
  }

  NcvInputs in_;
};

class NcvStabilityKind final : public StudyKind {
 public:
  std::string name() const override { return "ncv_stability"; }
  std::string summary() const override {
    return "thesis Ch. 3: nominal whirl speeds and Floquet misalignment/torque-speed stability "
           "maps of the non-dimensional two-segment U-joint driveline";
  }
  std::string needs() const override {
    return "[driveline]? slenderness (0.012), bending_damping_ratio (0.002),\n"
           "      torsion_damping_ratio (0.002), shear_yield_strain (2.7e-3), poisson_ratio "
           "(0.3),\n"
           "      load_inertia (0.253), bending_modes_per_shaft (2), joint_phases_deg ([0, 90, "
           "0]),\n"
           "      rotary_inertia (true), gyroscopic (true)\n"
           "[floquet]? method (automatic | exponential_rk4 | magnus4 | lawson4 | rk4 | dopri54),\n"
           "      multiplier_tolerance (1e-6), harmonic_tolerance (1e-9)\n"
           "[whirl]? damping_ratio_ratio (axis of c_d/(2 zeta)), max_speed (7)\n"
           "[[map]]* name, title?, damper (axis of c_d), torque_fraction (axis of tau/tau_max),\n"
           "      misalignment_deg (axis of delta = -gamma)\n"
           "  [map.speed] from, to, count, refine? (true), max_harmonic? (2),\n"
           "      include_difference? (true), cluster_half_width? (0.03),\n"
           "      cluster_points_per_side? (8)\n"
           "Axes are [v0, v1, ...] or { from, to, count }; all values are non-dimensional\n"
           "(Eq. 3.22-3.25) except the angles.";
  }

  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    NcvInputs in;
    std::string error;
    if (const auto d = root.OptionalSubtable("driveline")) {
      auto& p = in.driveline;
      p.slenderness = d->Number("slenderness", Range{0, 0.2, true, true}, p.slenderness);
      p.bending_damping_ratio =
          d->Number("bending_damping_ratio", Range{0, 1, false, true}, p.bending_damping_ratio);
      p.torsion_damping_ratio =
          d->Number("torsion_damping_ratio", Range{0, 1, false, true}, p.torsion_damping_ratio);
      p.shear_yield_strain =
          d->Number("shear_yield_strain", Range{0, 1, true, true}, p.shear_yield_strain);
      p.poisson_ratio = d->Number("poisson_ratio", Range{-1, 0.5, true, false}, p.poisson_ratio);
      p.load_inertia = d->Number("load_inertia", Range::Positive(), p.load_inertia);
      p.bending_modes_per_shaft =
          static_cast<int>(d->Integer("bending_modes_per_shaft", 1, 6, p.bending_modes_per_shaft));
      if (d->Has("joint_phases_deg")) {
        p.joint_phases_rad =
            d->Quantities("joint_phases_deg", unit::kDegree, Range::Closed(-360, 360), 3, 3);
      }
      p.rotary_inertia = d->Boolean("rotary_inertia", p.rotary_inertia);
      p.gyroscopic = d->Boolean("gyroscopic", p.gyroscopic);
      if (!p.IsValid(&error)) d->Fail("", error);
    }
    if (const auto f = root.OptionalSubtable("floquet")) {
      floquet::MethodFromName(f->Choice("method", floquet::MethodNames(), "automatic"),
                              &in.floquet.method);
      in.floquet.multiplier_tolerance =
          f->Number("multiplier_tolerance", Range{0, 1e-2, true, false}, 1e-6);
      in.harmonic_tolerance = f->Number("harmonic_tolerance", Range::Closed(0, 1e-3), 1e-9);
    } else {
      in.floquet.multiplier_tolerance = 1e-6;
    }
    if (!in.floquet.IsValid(&error)) root.Fail("floquet", error);

    if (const auto w = root.OptionalSubtable("whirl")) {
      in.whirl.enabled = true;
      in.whirl.damping_ratio_ratios = ReadAxis(*w, "damping_ratio_ratio", unit::kDimensionless,
                                               Range::Closed(0, 1e4), "damping_ratio_ratio")
                                          .values;
      in.whirl.max_speed = w->Number("max_speed", Range{0, 100, true, false}, 7.0);
    }

    for (const Table& t : root.TableArray("map", 0, 100)) {
      MapInputs m;
      m.name = t.String("name");
      if (m.name.empty() ||
          m.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
        t.Fail("name", "map names are lower-case letters, digits and '_' (they name files)");
      }
      for (const MapInputs& other : in.maps) {
        if (other.name == m.name) t.Fail("name", "map name '" + m.name + "' is used twice");
      }
      m.title = t.String("title", m.name);
      m.dampers =
          ReadAxis(t, "damper", unit::kDimensionless, Range::Closed(0, 100), "damper_cd").values;
      m.torque_fractions = ReadAxis(t, "torque_fraction", unit::kDimensionless,
                                    Range::Closed(0, 10), "torque_fraction")
                               .values;
      m.misalignments_rad =
          ReadAxis(t, "misalignment_deg", unit::kDegree, Range::Closed(-30, 30), "misalignment_rad")
              .values;
      const Table s = t.Subtable("speed");
      // Non-dimensional speeds (units of the first bending frequency): 1e-320 used to validate
      // and fail the run after a sweep ("period_s must be finite").
      const Range speed_range = Range::Closed(1e-6, 1e6);
      m.speed.min_speed = s.Number("from", speed_range);
      m.speed.max_speed = s.Number("to", speed_range);
      m.speed.uniform_points = static_cast<int>(s.Integer("count", 2, 100000));
      m.speed.refine = s.Boolean("refine", true);
      m.speed.max_harmonic = static_cast<int>(s.Integer("max_harmonic", 1, 10, 2));
      m.speed.include_difference = s.Boolean("include_difference", true);
      m.speed.cluster_half_width =
          s.Number("cluster_half_width", Range{0, 0.5, true, true}, m.speed.cluster_half_width);
      m.speed.cluster_points_per_side =
          static_cast<int>(s.Integer("cluster_points_per_side", 1, 1000, 8));
      if (!m.speed.IsValid(&error)) s.Fail("to", error);
      in.maps.push_back(std::move(m));
    }
    if (!in.whirl.enabled && in.maps.empty()) {
      root.Fail("map", "nothing to compute: give a [whirl] table and/or [[map]] tables");
    }
    return std::make_unique<NcvStabilityStudy>(std::move(in));
  }
};

}  // namespace

std::unique_ptr<StudyKind> MakeNcvStabilityStudyKind() {
  return std::make_unique<NcvStabilityKind>();
}

}  // namespace design::study
