#include "design/parametric/evaluators.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <optional>
#include <tuple>

#include "design/analysis/modes.h"
#include "design/analysis/synchronous_excitation.h"
#include "design/control/amb.h"
#include "design/control/closed_loop.h"
#include "design/control/closed_loop_modes.h"
#include "design/control/frequency_response.h"
#include "design/control/levitation.h"
#include "design/core/error.h"
#include "design/core/golden_section.h"
#include "design/core/units.h"
#include "design/material/lamination.h"
#include "design/material/ply_strain.h"
#include "design/model/mode_energy.h"
#include "design/parametric/config2_hinf.h"
#include "design/parametric/config2_savc.h"
#include "design/parametric/model_parameters.h"
#include "design/robust/avc_simulation_case.h"
#include "design/robust/static_alignment.h"

namespace design::parametric {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Str(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// "<speed> rpm, <torque> N m, <misalignment> deg": where a box evaluator's value comes from.
std::string PointLabel(const robust::DrivelineOperatingPoint& p) {
  return Str(p.speed_rad_s / units::kRpmToRadPerS) + " rpm, " + Str(p.load_torque_N_m) + " N m, " +
         Str(std::hypot(p.misalignment_v_rad, p.misalignment_w_rad) * 180 / units::kPi) + " deg";
}

EvaluatorValue Ok(double value, std::string message) { return {value, true, std::move(message)}; }
EvaluatorValue Failed(std::string message) { return {kNaN, false, std::move(message)}; }

// The design of the grid's model m (EvaluatorSettings::NumModels): `d` itself when nothing is
// perturbed, else a copy in `storage` with the perturbations applied.
const Design& DesignOfModel(const Design& d, const EvaluatorSettings& s, std::size_t m,
                            Design* storage) {
  if (s.perturbations.empty()) return d;
  *storage = PerturbedDesign(d, s, m);
  return *storage;
}

// The structure at δT with the AMBs as PD bearings: what the structural modes are taken of.
model::RotorModel SupportedModel(const Design& d, double temperature_deviation_K) {
  model::RotorSpec spec = StructureAt(d.driveline, temperature_deviation_K, true);
  for (const model::BearingSpec& b :
       PdEquivalentBearings(d.driveline.ambs, AmbControllers(d.driveline))) {
    spec.bearings.push_back(b);
  }
  return model::BuildRotorModel(spec, d.driveline.build);
}

enum class Family { kLateral, kTorsional };

EvaluatorValue FirstMode(const Design& d, Family family) {
  const model::RotorModel model = SupportedModel(d, 0.0);
  const analysis::UndampedModesResult modes = analysis::UndampedModes(model);
  if (modes.status != analysis::Status::kSuccess) return Failed(modes.message);
  for (Eigen::Index i = 0; i < modes.frequencies_rad_s.size(); ++i) {
    if (modes.frequencies_rad_s(i) < 1e-6) continue;  // a rigid-body mode
    const model::ModeEnergySplit e =
        model::SplitModeEnergy(model, modes.shapes.col(i).cast<std::complex<double>>());
    const double fraction = family == Family::kLateral ? e.lateral : e.torsional;
    if (fraction > 0.5) {
      return Ok(modes.frequencies_rad_s(i) / units::kHzToRadPerS,
                "mode " + std::to_string(i + 1) + " (" + Str(100 * fraction) + " % " +
                    (family == Family::kLateral ? "lateral" : "torsional") + " energy)");
    }
  }
  return Failed(std::string("the model has no ") +
                (family == Family::kLateral ? "lateral" : "torsional") + " mode");
}

EvaluatorValue BucklingSafetyFactor(const Design& d, const EvaluatorSettings& s) {
  const Driveline& dl = d.driveline;
  double worst = std::numeric_limits<double>::infinity();
  std::string where;
  for (std::size_t k = 0; k < dl.walls.size(); ++k) {
    const SegmentWall& w = dl.walls[k];
    const model::SegmentSpec& seg = dl.structure.segments[k];
    if (w.material < 0 || !seg.rotating) continue;
    const material::ShaftMaterial& m = dl.materials[static_cast<std::size_t>(w.material)];
    const section::TubeSection tube = SegmentTube(dl, static_cast<int>(k));
    section::TorsionalBucklingOptions o;
    o.length_m = seg.length_m;
    o.edges = s.buckling_edges;
    section::TubeWall wall;
    if (m.IsLaminate()) {
      wall = section::LaminatedWall(material::ComputeLaminateStiffness(m.layup));
      o.long_tube = s.laminate_long_tube;
    } else {
      const material::ShaftMaterialState st = material::EvaluateShaftMaterial(m);
      wall = section::IsotropicWall(st.youngs_modulus_Pa, st.BeamPoissonRatio(),
                                    tube.wall_thickness_m);
      o.long_tube = s.isotropic_long_tube;
    }
    const section::TorsionalBucklingResult r = section::TorsionalBuckling(tube, wall, o);
    const double factor = r.critical_Nm / s.design_torque_N_m;
    if (factor < worst) {
      worst = factor;
      where = seg.name + ": " + r.message;
    }
  }
  if (!std::isfinite(worst)) return Failed("no rotating tube segment of a named material");
  return Ok(worst, where);
}

EvaluatorValue LevitationMargin(const Design& d) {
  if (d.driveline.ambs.empty()) return Failed("the driveline has no AMBs");
  double worst = std::numeric_limits<double>::infinity();
  std::string who;
  const std::vector<control::AxisControllerOptions> chains = AmbControllers(d.driveline);
  for (std::size_t j = 0; j < d.driveline.ambs.size(); ++j) {
    const robust::AmbSite& a = d.driveline.ambs[j];
    const control::AmbLinearization g = control::LinearizeAmb(a.amb);
    const double margin = g.current_gain_N_A * chains[j].pid.kp_A_m / g.position_stiffness_N_m;
    if (margin < worst) {
      worst = margin;
      who = a.name;
    }
  }
  return Ok(worst, who + ": k_i k_p / k_x");
}

// The FE closed loop of the design at δT and speed Ω: the plant and the AMB feedback.
struct FeLoop {
  model::RotorModel model;
  control::AmbFeedback feedback;
};

FeLoop BuildFeLoop(const Design& d, double temperature_deviation_K) {
  DESIGN_THROW_UNLESS(!d.driveline.ambs.empty(), "the driveline has no AMBs");
  model::RotorModel model = model::BuildRotorModel(
      StructureAt(d.driveline, temperature_deviation_K, true), d.driveline.build);
  control::AmbFeedback fb =
      DrivelineFeedback(d.driveline, robust::PlaceAmbs(model, d.driveline.ambs));
  return {std::move(model), std::move(fb)};
}

control::PlantAtSpeed PlantOf(const model::RotorModel& model) {
  return [&model](double speed_rad_s) {
    const model::SystemMatrices m = model.MatricesAt(speed_rad_s);
    return control::SecondOrderPlant{m.mass, m.damping, m.stiffness};
  };
}

// Closed-loop eigen-analysis over the temperature axis: the worst lateral damping ratio below
// the frequency limit and the worst spectral abscissa.
struct ClosedLoopSummary {
  double min_lateral_damping_ratio{std::numeric_limits<double>::infinity()};
  double spectral_abscissa_per_s{-std::numeric_limits<double>::infinity()};
  std::string damping_where, abscissa_where;
};

ClosedLoopSummary SummariseClosedLoop(const Design& d, const EvaluatorSettings& s,
                                      bool lateral_damping) {
  ClosedLoopSummary out;
  for (std::size_t m = 0; m < s.NumModels(); ++m) {
    Design storage;
    const FeLoop fe = BuildFeLoop(DesignOfModel(d, s, m, &storage), s.ModelTemperature(m));
    const model::RotorModel& model = fe.model;
    const control::ClosedLoop loop =
        control::AssembleClosedLoop(PlantOf(model)(s.speed_rad_s), fe.feedback);
    const Eigen::MatrixXd system = loop.E.partialPivLu().solve(loop.A);
    // Eigenvectors only when the modes must be classified (3x the cost of the values alone).
    const Eigen::EigenSolver<Eigen::MatrixXd> eig(system, lateral_damping);
    DESIGN_THROW_UNLESS(eig.info() == Eigen::Success, "closed-loop eigen-solve failed");
    const int n = model.num_dofs();
    const std::string at = s.ModelLabel(m);
    for (Eigen::Index k = 0; k < eig.eigenvalues().size(); ++k) {
      const std::complex<double> lambda = eig.eigenvalues()(k);
      if (lambda.real() > out.spectral_abscissa_per_s) {
        out.spectral_abscissa_per_s = lambda.real();
        out.abscissa_where =
            at + ", lambda = " + Str(lambda.real()) + " + " + Str(lambda.imag()) + "i";
      }
      if (!lateral_damping || lambda.imag() <= 0)
        continue;  // one of each pair; real poles
                   // are not oscillations
      const double fn = std::abs(lambda) / units::kHzToRadPerS;
      if (fn >= s.damping_max_frequency_Hz) continue;
      const model::ModeEnergySplit e =
          model::SplitModeEnergy(model, eig.eigenvectors().col(k).head(n));
      if (e.lateral <= 0.5) continue;
      const double zeta = -lambda.real() / std::abs(lambda);
      if (zeta < out.min_lateral_damping_ratio) {
        out.min_lateral_damping_ratio = zeta;
        out.damping_where = at + ", lateral mode at " + Str(fn) + " Hz";
      }
    }
  }
  return out;
}

// The largest |S| of any AMB axis over the temperature axis and the sensitivity speeds. A
// lightly damped mode's resonance is narrower than any practical log grid (2ζ relative), so the
// grid is augmented with the damped frequencies of the closed-loop poles inside it; the maximum
// of that grid is then refined by golden-section search between its two neighbours.
EvaluatorValue PeakSensitivity(const Design& d, const EvaluatorSettings& s) {
  const std::vector<double> speeds = s.sensitivity_speeds_rad_s.empty()
                                         ? std::vector<double>{s.speed_rad_s}
                                         : s.sensitivity_speeds_rad_s;
  const std::vector<double> grid =
      control::LogSpace(units::kHzToRadPerS * s.sensitivity_low_Hz,
                        units::kHzToRadPerS * s.sensitivity_high_Hz, s.sensitivity_points);
  double worst = -1.0;
  std::string where;
  for (std::size_t m = 0; m < s.NumModels(); ++m) {
    Design storage;
    const FeLoop fe = BuildFeLoop(DesignOfModel(d, s, m, &storage), s.ModelTemperature(m));
    for (double speed : speeds) {
      const control::ClosedLoop loop =
          control::AssembleClosedLoop(PlantOf(fe.model)(speed), fe.feedback);
      const control::RefinedSensitivityPeak r = control::FindSensitivityPeak(loop, grid);
      const double peak = r.magnitude, omega = r.omega_rad_s;
      const int axis = r.axis;
      const bool at_end = r.at_grid_end;
      if (peak > worst) {
        worst = peak;
        where = "axis " + std::to_string(axis) + " at " + Str(omega / units::kHzToRadPerS) +
                " Hz, speed " + Str(speed) + " rad/s, " + s.ModelLabel(m) +
                (at_end ? " (at the end of the frequency grid: widen it)" : "");
      }
    }
  }
  const char zone = control::IsoZoneLetter(control::IsoSensitivityZone(worst));
  return Ok(worst, "ISO 14839-3 zone " + std::string(1, zone) + ": " + where);
}

// Where an imbalance sweep's worst current (or force) is: the AMB, the peak, its limit, the speed.
std::string AmbPeakWhere(const Design& d, const control::SynchronousSweepResult& r, bool force) {
  const int k = force ? r.worst_force_amb : r.worst_current_amb;
  const control::AmbPeak& p = r.ambs[static_cast<std::size_t>(k)];
  const std::string who = d.driveline.ambs[static_cast<std::size_t>(k)].name;
  return force ? who + ": " + Str(p.peak_force_N) + " N of " + Str(p.force_limit_N) + " N at " +
                     Str(p.force_speed_rad_s) + " rad/s"
               : who + ": " + Str(p.peak_current_A) + " A of " + Str(p.current_limit_A) + " A at " +
                     Str(p.current_speed_rad_s) + " rad/s";
}

// Where a frequency placement's smallest separation is (its message when no mode is near a line).
std::string PlacementWhere(const control::FrequencyPlacementResult& r) {
  if (std::isinf(r.min_separation)) return r.message;
  return "mode at " + Str(r.worst.mode_frequency_hz) + " Hz (zeta " + Str(r.worst.damping_ratio) +
         ") vs " + std::to_string(r.worst.order) + "x at " + Str(r.worst.speed_rad_s) + " rad/s" +
         (r.worst.crossing ? ", crossing inside the band" : "");
}

// The peak AMB control current or force over the imbalance sweep, as a ratio to its limit.
EvaluatorValue ImbalanceRatio(const Design& d, const EvaluatorSettings& s, bool force) {
  if (s.imbalance_sweep.speeds_rad_s.empty()) {
    return Failed("no imbalance sweep speeds are set (settings.imbalance_sweep.speeds_rad_s)");
  }
  const FeLoop fe = BuildFeLoop(d, 0.0);
  const analysis::SynchronousExcitation excitation =
      robust::ReferenceExcitation(fe.model, s.imbalance);
  const model::RotorModel& model = fe.model;
  const control::SynchronousSweepResult r = control::SynchronousSweep(
      PlantOf(model), fe.feedback,
      [&](double speed) { return analysis::SynchronousForce(model, excitation, speed); },
      s.imbalance_sweep);
  if (!r.stable) return Failed("no steady state: " + r.message);
  return Ok(force ? r.max_force_ratio : r.max_current_ratio, AmbPeakWhere(d, r, force));
}

// The static alignment of the design's shaft under the settings' static misalignment.
enum class MisalignmentCriterion {
  kCurrent,
  kCoilPlaneOffset,
  kAmbCurvature,
  kSurfaceStrain,
  kPlyStrainRatio,
};

EvaluatorValue Misalignment(const Design& d, const EvaluatorSettings& s, MisalignmentCriterion c) {
  const FeLoop fe = BuildFeLoop(d, 0.0);
  const std::vector<robust::AmbSite>& sites = d.driveline.ambs;
  const robust::StaticAlignment a =
      robust::SolveStaticAlignment(fe.model, sites, fe.feedback.ambs,
                                   robust::MisalignedStators(sites, s.static_misalignment_angle_rad,
                                                             s.static_misalignment_offset_m));
  if (c == MisalignmentCriterion::kSurfaceStrain) {
    return Ok(a.max_surface_strain, "at x = " + Str(a.max_strain_x_m) + " m");
  }
  if (c == MisalignmentCriterion::kPlyStrainRatio) {
    // Every laminated rotating tube at its largest curvature (material/ply_strain.h).
    const Driveline& dl = d.driveline;
    material::PlyStrainResult worst;
    int worst_segment = -1;
    for (std::size_t seg = 0; seg < dl.walls.size(); ++seg) {
      const int m = dl.walls[seg].material;
      if (m < 0 || !dl.structure.segments[seg].rotating) continue;
      const material::ShaftMaterial& mat = dl.materials[static_cast<std::size_t>(m)];
      if (!mat.IsLaminate()) continue;
      const section::TubeSection tube = SegmentTube(dl, static_cast<int>(seg));
      const material::PlyStrainResult r =
          material::WorstPlyStrain(mat.layup, 0.5 * tube.outer_diameter_m,
                                   a.segment_max_curvature_per_m[seg], mat.ply_strain_allowables);
      if (worst_segment < 0 || r.ratio > worst.ratio) {
        worst = r;
        worst_segment = static_cast<int>(seg);
      }
    }
    if (worst_segment < 0) return Failed("the driveline has no laminated rotating tube");
    return Ok(worst.ratio, dl.structure.segments[static_cast<std::size_t>(worst_segment)].name +
                               ", ply " + std::to_string(worst.ply + 1) + " (" + worst.governing +
                               ")");
  }
  double worst = 0.0;
  std::size_t at = 0;
  for (std::size_t j = 0; j < a.ambs.size(); ++j) {
    const robust::AmbStaticState& st = a.ambs[j];
    const double v = c == MisalignmentCriterion::kCurrent
                         ? st.control_current_A.cwiseAbs().maxCoeff()
                     : c == MisalignmentCriterion::kCoilPlaneOffset ? st.coil_plane_offset_m.norm()
                                                                    : st.curvature_per_m;
    if (v > worst || j == 0) {
      worst = v;
      at = j;
    }
  }
  return Ok(worst, sites[at].name);
}

// S and the worst exponent of a design over settings.robust's box at every temperature of the
// settings' axis: one reduced AMB–NCV model per δT (materials at δT), the box's kinematics for
// that model, speeds refined at the design's combination speeds, verdicts first and the margin
// to full accuracy where it can be the worst (robust::EvaluateRobustStability). S integrates
// over temperature with the trapezoid weights of Eq. 4.29.
struct BoxStability {
  double index{0.0};
  double worst_exponent_per_s{-std::numeric_limits<double>::infinity()};
  std::string index_where, worst_where;
};

BoxStability RobustOverBox(const Design& d, const EvaluatorSettings& s) {
  const RobustStabilitySettings& rs = s.robust;
  DESIGN_THROW_UNLESS(!rs.box.speeds_rad_s.empty(),
                      "the Floquet evaluators need the uncertainty box (settings.robust.box)");
  BoxStability out;
  std::size_t points = 0, unstable = 0;
  robust::StabilityWorkspace workspace;
  for (std::size_t t = 0; t < s.NumModels(); ++t) {
    Design storage;
    const Design& dm = DesignOfModel(d, s, t, &storage);
    const robust::NcvAmbDriveline model(NcvSpecAt(dm.driveline, s.ModelTemperature(t)));
    const control::AmbFeedback feedback = DrivelineFeedback(dm.driveline, model.ambs());
    robust::OperatingBoxKinematics kinematics =
        robust::ComputeBoxKinematics(model, rs.box, parallel::Parallelism::None());
    if (rs.refine_speeds) {
      kinematics = robust::DesignBoxKinematics(model, feedback, kinematics, rs.box.speeds_rad_s,
                                               rs.refinement);
    }
    robust::RobustStabilityOptions options;
    options.floquet = rs.floquet;
    options.decide_verdicts_first = true;
    const robust::RobustStabilityResult r =
        robust::EvaluateRobustStability(model, kinematics, feedback, options, &workspace);
    out.index += s.ModelWeight(t) * r.index;
    points += r.evaluated;
    unstable += r.unstable_count;
    if (r.worst_exponent_per_s > out.worst_exponent_per_s) {
      out.worst_exponent_per_s = r.worst_exponent_per_s;
      const robust::DrivelineOperatingPoint p = kinematics.box.Point(r.worst_point);
      out.worst_where = "worst at " + PointLabel(p) + ", " + s.ModelLabel(t);
    }
  }
  out.index_where = std::to_string(unstable) + " of " + std::to_string(points) +
                    " operating points unstable or marginal";
  return out;
}

// The per-point form of worst_floquet_exponent_per_s (EvaluatorInfo::grid). Its grid is
// RobustOverBox's: per temperature of the settings' axis one reduced model, the box's speeds
// refined at the design's combination speeds, every kinematic case.
//
// What a thread keeps while only controller variables change: per temperature the reduced model
// and the kinematic cases (which depend on neither speed nor controller), built on first use.
struct NcvModelCache final : GridCache {
  std::vector<std::unique_ptr<robust::NcvAmbDriveline>> models;
  /// The last design's box results (GridWorkspace::design as key; empty: none kept).
  std::vector<double> memo_design;
  std::optional<BoxStability> box;
  std::optional<robust::AvcBoxResult> avc;
  /// The time-domain runs of the box's points (by index in `avc`'s points) of that design.
  std::map<std::size_t, robust::SimulatedAvcState> avc_simulated;
  /// Configuration II: the temperature model and H-infinity design (thesis Ch. 5.4).
  std::shared_ptr<const Config2TemperatureModel> config2_model;
  std::shared_ptr<const Config2HinfDesign> config2_hinf;
  /// The static-corrected twins the imbalance evaluators use, and the reference excitation on
  /// the FE model of the imbalance's model (the twin, or the model itself without static
  /// correction; both built on first use).
  std::vector<std::unique_ptr<robust::NcvAmbDriveline>> corrected;
  std::vector<std::optional<analysis::SynchronousExcitation>> excitations;
  std::vector<robust::OperatingBoxKinematics> kinematics;  // empty box: not computed yet
  std::vector<double> levitation_kp_A_m;                   // NaN: not computed yet
  robust::StabilityWorkspace workspace;
};

void RequireBox(const EvaluatorSettings& s) {
  DESIGN_THROW_UNLESS(!s.robust.box.speeds_rad_s.empty(),
                      "the Floquet evaluators need the uncertainty box (settings.robust.box)");
}

// The thread's cache of reduced models for the design's structure (a fresh one in `local` when
// the caller keeps no workspace), rebuilt when the structure changed.
NcvModelCache& ModelCache(const EvaluatorSettings& s, GridWorkspace* ws, GridWorkspace* local) {
  if (ws == nullptr) ws = local;
  if (!ws->Holds() || dynamic_cast<NcvModelCache*>(ws->cache.get()) == nullptr) {
    auto cache = std::make_unique<NcvModelCache>();
    const std::size_t n = s.NumModels();
    cache->models.resize(n);
    cache->corrected.resize(n);
    cache->excitations.resize(n);
    cache->kinematics.resize(n);
    cache->levitation_kp_A_m.assign(n, kNaN);
    ws->cache = std::move(cache);
    ws->cached_structure = ws->structure;
  }
  return static_cast<NcvModelCache&>(*ws->cache);
}

// The reduced AMB-NCV specification of the grid's model m (temperature and perturbations).
robust::NcvAmbDrivelineSpec ModelSpec(const Design& d, const EvaluatorSettings& s, std::size_t m) {
  if (s.perturbations.empty()) return NcvSpecAt(d.driveline, s.ModelTemperature(m));
  return NcvSpecAt(PerturbedDesign(d, s, m).driveline, s.ModelTemperature(m));
}

// The reduced model of the grid's model m, built on first use.
const robust::NcvAmbDriveline& ModelAt(const Design& d, const EvaluatorSettings& s, std::size_t t,
                                       NcvModelCache* c) {
  DESIGN_THROW_UNLESS(t < c->models.size(), "grid point: model index " + std::to_string(t) +
                                                " is outside the grid's models");
  if (!c->models[t]) c->models[t] = std::make_unique<robust::NcvAmbDriveline>(ModelSpec(d, s, t));
  return *c->models[t];
}

std::vector<double> FloquetAtPoints(const Design& d, const EvaluatorSettings& s,
                                    const std::vector<GridPoint>& points, GridWorkspace* ws) {
  RequireBox(s);
  GridWorkspace local;
  NcvModelCache& c = ModelCache(s, ws, &local);
  const RobustStabilitySettings& rs = s.robust;
  const bool track = rs.track_critical_points && rs.refine_speeds;
  // Per temperature: the design's refined speeds that are not base speeds (tracking only).
  std::vector<std::optional<std::vector<double>>> own(s.NumModels());
  std::vector<double> out;
  out.reserve(points.size());
  for (const GridPoint& p : points) {
    const std::size_t t = p.model_index;
    const robust::NcvAmbDriveline& model = ModelAt(d, s, t, &c);
    if (c.kinematics[t].cases.empty()) {
      c.kinematics[t] = robust::ComputeBoxKinematics(model, rs.box, parallel::Parallelism::None());
    }
    const robust::OperatingBoxKinematics& kin = c.kinematics[t];
    DESIGN_THROW_UNLESS(p.case_index < kin.cases.size(),
                        "grid point: case " + std::to_string(p.case_index) + " is outside the box");
    const control::AmbFeedback feedback = DrivelineFeedback(d.driveline, model.ambs());
    double speed = p.speed_rad_s;
    if (track) {
      const std::vector<double>& base = rs.box.speeds_rad_s;
      if (!own[t]) {
        own[t] = ZoneSpeeds(
            robust::RefineSpeedsAtCombinations(model, feedback, base, rs.refinement), base);
      }
      speed = TrackedSpeed(speed, base, *own[t], rs.track_fraction);
    }
    robust::OperatingBox one = kin.box;
    one.speeds_rad_s = {speed};
    const robust::DrivelinePeriodicPlant plant =
        model.Plant(one.Point(p.case_index), kin.cases[p.case_index]);
    out.push_back(robust::EvaluatePointStability(plant, feedback, s.robust.floquet, &c.workspace)
                      .max_real_exponent_per_s);
  }
  return out;
}

// FloquetOverGrid's points in its order (speed fastest, then case, then temperature), from the
// same refinement of the box's speeds, without the kinematics or any Floquet analysis.
std::vector<GridPoint> FloquetGridPoints(const Design& d, const EvaluatorSettings& s) {
  RequireBox(s);
  const RobustStabilitySettings& rs = s.robust;
  std::vector<GridPoint> points;
  for (std::size_t t = 0; t < s.NumModels(); ++t) {
    const robust::NcvAmbDriveline model(ModelSpec(d, s, t));
    const control::AmbFeedback feedback = DrivelineFeedback(d.driveline, model.ambs());
    const std::vector<double> speeds =
        rs.refine_speeds ? robust::RefineSpeedsAtCombinations(model, feedback, rs.box.speeds_rad_s,
                                                              rs.refinement)
                         : rs.box.speeds_rad_s;
    for (std::size_t c = 0; c < rs.box.num_cases(); ++c) {
      for (double speed : speeds) points.push_back({speed, c, t});
    }
  }
  return points;
}

GridVerification FloquetOverGrid(const Design& d, const EvaluatorSettings& s,
                                 const parallel::Parallelism& parallelism) {
  RequireBox(s);
  const RobustStabilitySettings& rs = s.robust;
  GridVerification v;
  v.worst = -std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < s.NumModels(); ++t) {
    const robust::NcvAmbDriveline model(ModelSpec(d, s, t));
    const control::AmbFeedback feedback = DrivelineFeedback(d.driveline, model.ambs());
    robust::OperatingBoxKinematics kinematics =
        robust::ComputeBoxKinematics(model, rs.box, parallelism);
    if (rs.refine_speeds) {
      kinematics = robust::DesignBoxKinematics(model, feedback, kinematics, rs.box.speeds_rad_s,
                                               rs.refinement);
    }
    const robust::RobustStabilityResult r = robust::EvaluateRobustStabilityParallel(
        model, kinematics, feedback, rs.floquet, parallelism);
    const robust::OperatingBox& box = kinematics.box;
    for (std::size_t i = 0; i < box.size(); ++i) {
      v.points.push_back({box.speeds_rad_s[i % box.speeds_rad_s.size()], box.CaseOf(i), t});
      const double g = r.exponents_per_s[i];
      v.values.push_back(g);
      if (!std::isnan(v.worst) && !(g <= v.worst)) v.worst = g;  // NaN is the worst, and stays
    }
  }
  v.complete = true;
  return v;
}

// The model the imbalance sweep of the grid's model t runs on: its static-corrected twin (one
// static correction mode per AMB axis: the plain basis is ~10 % off at the AMBs against the full
// FE model, the corrected one 1e-4; tests/robust/amb_imbalance_test.cc) or, without
// EvaluatorSettings::imbalance_static_correction, the model itself; the reference excitation on
// its FE model is c->excitations[t].
const robust::NcvAmbDriveline& ImbalanceModelAt(const Design& d, const EvaluatorSettings& s,
                                                std::size_t t, NcvModelCache* c) {
  const robust::NcvAmbDriveline* model = nullptr;
  if (!s.imbalance_static_correction) {
    model = &ModelAt(d, s, t, c);
  } else {
    if (!c->corrected[t]) {
      robust::NcvAmbDrivelineSpec spec = ModelSpec(d, s, t);
      if (spec.static_correction) {
        c->corrected[t] = std::make_unique<robust::NcvAmbDriveline>(ModelAt(d, s, t, c).spec());
      } else {
        spec.static_correction = true;
        c->corrected[t] = std::make_unique<robust::NcvAmbDriveline>(spec);
      }
    }
    model = c->corrected[t].get();
  }
  if (!c->excitations[t]) {
    c->excitations[t] = robust::ReferenceExcitation(model->fe_model(), s.imbalance);
  }
  return *model;
}

enum class NcvCriterion {
  kLevitation,
  kBendingDamping,
  kPeakSensitivity,
  kCurrentRatio,
  kForceRatio,
  kFrequencySeparation
};

// The nominal criteria of the reduced model (the ncv_* evaluators): worst over the grid's models
// (temperatures and perturbations), the models from the thread's cache.
EvaluatorValue NcvNominal(const Design& d, const EvaluatorSettings& s, GridWorkspace* ws,
                          NcvCriterion which) {
  GridWorkspace local;
  NcvModelCache& c = ModelCache(s, ws, &local);
  const bool larger_is_worse = which == NcvCriterion::kPeakSensitivity ||
                               which == NcvCriterion::kCurrentRatio ||
                               which == NcvCriterion::kForceRatio;
  std::string where;
  double worst = larger_is_worse ? -std::numeric_limits<double>::infinity()
                                 : std::numeric_limits<double>::infinity();
  std::size_t worst_t = 0;
  for (std::size_t t = 0; t < s.NumModels(); ++t) {
    const robust::NcvAmbDriveline& model = ModelAt(d, s, t, &c);
    const control::AmbFeedback fb = DrivelineFeedback(d.driveline, model.ambs());
    double v = 0.0;
    if (which == NcvCriterion::kLevitation) {
      if (std::isnan(c.levitation_kp_A_m[t])) {
        c.levitation_kp_A_m[t] =
            control::FindLevitationLimit(model.NominalPlant(0.0).stiffness, model.ambs()).kp_A_m;
      }
      // The limit is of a uniform k_p; with per-AMB gains the smallest one over it (k_p,j ≥
      // the limit at every AMB is sufficient for a positive definite static stiffness).
      double kp = std::numeric_limits<double>::infinity();
      for (const control::AxisControllerOptions& chain : AmbControllers(d.driveline)) {
        kp = std::min(kp, chain.pid.kp_A_m);
      }
      v = kp / c.levitation_kp_A_m[t];
    } else if (which == NcvCriterion::kBendingDamping) {
      v = std::numeric_limits<double>::infinity();
      for (const robust::NominalMode& mode : robust::NominalModalSummary(model, fb)) {
        if (mode.kind == "bending") v = std::min(v, mode.damping_ratio);
      }
      if (std::isinf(v)) v = 1.0;  // every bending mode overdamped: meets any bound
    } else if (which == NcvCriterion::kCurrentRatio || which == NcvCriterion::kForceRatio) {
      // The synchronous sweep at the reference imbalance, on the box's speeds unless the
      // settings give the sweep's own (the PID study's criterion).
      const robust::NcvAmbDriveline& twin = ImbalanceModelAt(d, s, t, &c);
      const analysis::SynchronousExcitation& excitation = *c.excitations[t];
      control::SynchronousSweepOptions sweep = s.imbalance_sweep;
      if (sweep.speeds_rad_s.empty()) sweep.speeds_rad_s = s.robust.box.speeds_rad_s;
      if (sweep.speeds_rad_s.empty()) {
        return Failed(
            "no imbalance sweep speeds: give the uncertainty box or "
            "settings.imbalance_sweep.speeds_rad_s");
      }
      const control::SynchronousSweepResult r = robust::EvaluateAmbImbalance(
          twin, DrivelineFeedback(d.driveline, twin.ambs()), excitation, sweep);
      if (!r.stable) return Failed("no steady state: " + r.message);
      const bool force = which == NcvCriterion::kForceRatio;
      v = force ? r.max_force_ratio : r.max_current_ratio;
      if (!(v <= worst)) where = AmbPeakWhere(d, r, force);
    } else if (which == NcvCriterion::kFrequencySeparation) {
      const control::FrequencyPlacementResult r =
          robust::EvaluateFrequencyPlacement(model, fb, s.frequency_placement);
      v = std::min(r.min_separation, kNoModeSeparation);
      if (!(v >= worst)) where = PlacementWhere(r);
    } else {
      const std::vector<double> omegas =
          control::LogSpace(2 * units::kPi * s.sensitivity_low_Hz,
                            2 * units::kPi * s.sensitivity_high_Hz, s.sensitivity_points);
      std::vector<double> speeds = s.sensitivity_speeds_rad_s;
      if (speeds.empty()) speeds = {s.speed_rad_s};
      for (double speed : speeds) {
        const control::ClosedLoop loop = control::AssembleClosedLoop(model.NominalPlant(speed), fb);
        v = std::max(v, control::AxisSensitivities(loop, omegas).worst_peak_magnitude);
      }
    }
    if (larger_is_worse ? !(v <= worst) : !(v >= worst)) {
      worst = v;
      worst_t = t;
    }
  }
  return Ok(worst, "reduced model, " + s.ModelLabel(worst_t) + (where.empty() ? "" : ": " + where));
}

// The MHAVC over settings.robust's box (its speeds refined at the design's forced resonances
// with avc_refine_speeds) at every temperature of the settings' axis (one model per δT), under
// the design's PID chain and AVC weights; the points of every temperature summarised together.
robust::AvcBoxResult AvcOverBox(const Design& d, const EvaluatorSettings& s) {
  DESIGN_THROW_UNLESS(!s.robust.box.speeds_rad_s.empty(),
                      "the AVC evaluators need the uncertainty box (settings.robust.box)");
  robust::AvcBoxOptions options = s.avc;
  options.weights = {d.avc};
  // Each point's stability check (no steady state without it) under the problem's Floquet
  // options, as the Floquet evaluators judge the same points.
  options.harmonic.floquet = s.robust.floquet;
  std::vector<robust::AvcPoint> points;
  for (std::size_t m = 0; m < s.NumModels(); ++m) {
    const robust::NcvAmbDriveline model(ModelSpec(d, s, m));
    const control::AmbFeedback feedback = DrivelineFeedback(d.driveline, model.ambs());
    robust::OperatingBoxKinematics kinematics =
        robust::ComputeBoxKinematics(model, s.robust.box, parallel::Parallelism::None());
    if (s.avc_refine_speeds) {
      kinematics.box.speeds_rad_s =
          robust::RefineSpeedsAtResonances(model, feedback, s.robust.box.speeds_rad_s,
                                           s.avc.harmonic.num_harmonics, s.robust.refinement);
    }
    const robust::AvcBoxResult r = robust::EvaluateAvcOverBox(
        model, kinematics, feedback, robust::ReferenceExcitation(model.fe_model(), s.imbalance),
        options, parallel::Parallelism::None());
    for (robust::AvcPoint p : r.points) {
      if (!p.steady && s.NumModels() > 1) p.message = s.ModelLabel(m) + ", " + p.message;
      points.push_back(std::move(p));
    }
  }
  return robust::SummarizeAvc(std::move(points), 1);
}

// The cache's memo for the workspace's design: cleared when the design changed (a structure
// change already replaced the whole cache). Null when the caller keeps no design key.
NcvModelCache* DesignMemo(const EvaluatorSettings& s, GridWorkspace* ws) {
  if (ws == nullptr || ws->design.empty()) return nullptr;
  GridWorkspace unused;
  NcvModelCache& c = ModelCache(s, ws, &unused);
  if (c.memo_design != ws->design) {
    c.memo_design = ws->design;
    c.box.reset();
    c.avc.reset();
    c.avc_simulated.clear();
    c.config2_model.reset();
    c.config2_hinf.reset();
  }
  return &c;
}

// RobustOverBox, kept per design in the workspace.
const BoxStability& RobustOverBoxIn(const Design& d, const EvaluatorSettings& s, GridWorkspace* ws,
                                    BoxStability* local) {
  NcvModelCache* memo = DesignMemo(s, ws);
  if (memo == nullptr) return *local = RobustOverBox(d, s);
  if (!memo->box) memo->box = RobustOverBox(d, s);
  return *memo->box;
}

// What the avc_* evaluators report of the box.
enum class AvcCriterion {
  kSigma,
  kRmsVibration,
  kRmsCurrent,
  kPeakCurrent,
  kPeakForceRatio,
  kCoilVoltage,
  kSlewRate,
  kCoilPower,
  kAmplifierRatio,
};

// A criterion's level of one converged state (weight 0 of a box point, or a simulated state).
double LevelOf(const robust::AvcLevelSet& l, AvcCriterion which) {
  switch (which) {
    case AvcCriterion::kRmsVibration:
      return l.vibration.overall_rms;
    case AvcCriterion::kRmsCurrent:
      return l.current.overall_rms;
    case AvcCriterion::kPeakCurrent:
      return l.current.overall_peak;
    case AvcCriterion::kPeakForceRatio:
      return l.force_ratio.overall_peak;
    case AvcCriterion::kCoilVoltage:
      return l.coil_drive.overall_peak_voltage_V;
    case AvcCriterion::kSlewRate:
      return l.coil_drive.overall_peak_slew_rate_A_s;
    case AvcCriterion::kCoilPower:
      return l.coil_drive.overall_peak_power_W;
    case AvcCriterion::kAmplifierRatio:
      return l.coil_drive.overall_limit_ratio;
    case AvcCriterion::kSigma:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The time-domain form (AvcTimeDomainSettings): the box's worst points by the harmonic balance
// (`r`, every model's points in model order), each simulated once per design (`runs`).
EvaluatorValue AvcTimeDomainValue(const Design& d, const EvaluatorSettings& s,
                                  const robust::AvcBoxResult& r, AvcCriterion which,
                                  std::map<std::size_t, robust::SimulatedAvcState>* runs) {
  if (which == AvcCriterion::kSigma) {
    return Failed(
        "avc_robust_convergence is a property of the update map, not a simulated level: "
        "evaluate it without avc_time_domain");
  }
  const AvcTimeDomainSettings& td = s.avc_time_domain;
  auto box_levels = [&](const robust::AvcPoint& p) {
    return robust::AvcLevelSet{p.vibration[0], p.current[0], p.force_ratio[0], p.coil_drive[0]};
  };
  std::vector<std::size_t> order(r.points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return LevelOf(box_levels(r.points[a]), which) > LevelOf(box_levels(r.points[b]), which);
  });
  order.resize(std::min(order.size(), static_cast<std::size_t>(td.worst_points)));
  const std::size_t per_model = r.points.size() / s.NumModels();
  double worst = -std::numeric_limits<double>::infinity();
  std::string where;
  for (std::size_t i : order) {
    const robust::AvcPoint& p = r.points[i];
    auto run = runs->find(i);
    if (run == runs->end()) {
      const std::size_t m = i / per_model;
      const robust::NcvAmbDriveline model(ModelSpec(d, s, m));
      robust::AvcSimulationCase c;
      c.point = p.point;
      c.imbalance = s.imbalance;
      c.num_harmonics = s.avc.harmonic.num_harmonics;
      c.estimate = s.avc.estimate;
      c.harmonic = s.avc.harmonic;
      c.harmonic.floquet = s.robust.floquet;
      c.start_on_orbit = true;
      robust::AvcSimulationOptions& o = c.simulation;
      o.duration_s = td.start_s + td.updates * td.update_period_s;
      o.sample_rate_Hz = td.sample_rate_Hz;
      o.avc_start_s = td.start_s;
      o.update_period_s = td.update_period_s;
      o.weights = d.avc;
      o.saturation = td.saturation;
      o.contact.enabled = td.contact;
      run = runs->emplace(i, robust::SimulateConvergedAvc(
                                 model, DrivelineFeedback(d.driveline, model.ambs()), c,
                                 td.convergence_tolerance))
                .first;
    }
    const robust::SimulatedAvcState& sim = run->second;
    const std::string label = PointLabel(p.point) + ", " + s.ModelLabel(i / per_model);
    if (!sim.converged) return Failed(label + ": " + sim.message);
    const double v = LevelOf(sim.simulated, which);
    if (!(v <= worst)) {
      worst = v;
      where = "time domain at " + label + " (" + std::to_string(order.size()) +
              " worst of the box by harmonic balance): simulated " + Str(v) +
              ", harmonic balance with the hold " + Str(LevelOf(sim.predicted, which)) +
              ", continuous " + Str(LevelOf(sim.predicted_continuous, which)) + " (PID alone " +
              Str(LevelOf(sim.pid_alone, which)) + "); " + sim.message;
    }
  }
  return Ok(worst, where);
}

EvaluatorValue AvcValue(const Design& d, const EvaluatorSettings& s, GridWorkspace* ws,
                        AvcCriterion which) {
  // The time-domain form finds a point's model from its index: every model must have the same
  // points, which per-design resonance refinement does not promise with several models.
  if (s.avc_time_domain.enabled && s.avc_refine_speeds && s.NumModels() > 1) {
    return Failed(
        "avc_time_domain with refine_speeds over several models (temperatures or perturbations) "
        "is not supported: verify with refine_speeds = false or one model");
  }
  robust::AvcBoxResult local;
  NcvModelCache* memo = DesignMemo(s, ws);
  if (memo != nullptr && !memo->avc) memo->avc = AvcOverBox(d, s);
  const robust::AvcBoxResult& r = memo != nullptr ? *memo->avc : (local = AvcOverBox(d, s));
  if (r.unsteady_points > 0) {
    // Name the first such point and which loop failed there (the point's own or the estimate's),
    // so that a disagreement with the Floquet evaluators can be followed to one point.
    const robust::AvcPoint& first =
        *std::find_if(r.points.begin(), r.points.end(), [](const auto& p) { return !p.steady; });
    return Failed(std::to_string(r.unsteady_points) + " of " + std::to_string(r.points.size()) +
                  " operating points have no steady state; the first at " +
                  PointLabel(first.point) + ": " + first.message);
  }
  if (s.avc_time_domain.enabled) {
    std::map<std::size_t, robust::SimulatedAvcState> runs;
    return AvcTimeDomainValue(d, s, r, which, memo != nullptr ? &memo->avc_simulated : &runs);
  }
  const std::string where =
      std::to_string(r.points.size()) + " operating points, sigma = " + Str(r.sigma[0]);
  switch (which) {
    case AvcCriterion::kSigma:
      return Ok(r.sigma[0], where);
    case AvcCriterion::kRmsVibration:
      return Ok(r.worst_rms_vibration_m[0], where);
    case AvcCriterion::kRmsCurrent:
      return Ok(r.worst_rms_current_A[0], where);
    case AvcCriterion::kPeakCurrent:
      return Ok(r.worst_peak_current_A[0], where);
    case AvcCriterion::kCoilVoltage:
      return Ok(r.worst_peak_coil_voltage_V[0], where);
    case AvcCriterion::kSlewRate:
      return Ok(r.worst_peak_slew_rate_A_s[0], where);
    case AvcCriterion::kCoilPower:
      return Ok(r.worst_peak_coil_power_W[0], where);
    case AvcCriterion::kAmplifierRatio:
      return Ok(r.worst_amplifier_limit_ratio[0], where);
    case AvcCriterion::kPeakForceRatio:
      break;
  }
  return Ok(r.worst_peak_force_ratio[0], where);
}

EvaluatorValue FrequencySeparation(const Design& d, const EvaluatorSettings& s) {
  const FeLoop fe = BuildFeLoop(d, 0.0);
  const control::FrequencyPlacementResult r =
      control::EvaluateFrequencyPlacement(PlantOf(fe.model), fe.feedback, s.frequency_placement);
  return Ok(std::min(r.min_separation, kNoModeSeparation), PlacementWhere(r));
}

}  // namespace

namespace {
// Trapezoid weights of an ascending axis (Eq. 4.29), through the operating box's own rule.
double AxisWeight(const std::vector<double>& axis, std::size_t i) {
  robust::OperatingBox one;
  one.speeds_rad_s = one.torques_N_m = one.misalignments_rad = {0.0};
  one.temperature_deviations_K = axis;
  return one.Weight(i);
}

// Model m's index on each axis: temperature first, then the perturbation axes in order.
std::vector<std::size_t> ModelIndices(const EvaluatorSettings& s, std::size_t m) {
  std::vector<std::size_t> at;
  at.push_back(m % s.temperature_deviations_K.size());
  m /= s.temperature_deviations_K.size();
  for (const ParameterAxis& a : s.perturbations) {
    at.push_back(m % a.relative.size());
    m /= a.relative.size();
  }
  return at;
}
}  // namespace

std::size_t EvaluatorSettings::NumModels() const {
  std::size_t n = temperature_deviations_K.size();
  for (const ParameterAxis& a : perturbations) n *= a.relative.size();
  return n;
}

double EvaluatorSettings::ModelTemperature(std::size_t m) const {
  return temperature_deviations_K[m % temperature_deviations_K.size()];
}

std::vector<double> EvaluatorSettings::ModelPerturbations(std::size_t m) const {
  const std::vector<std::size_t> at = ModelIndices(*this, m);
  std::vector<double> out;
  for (std::size_t k = 0; k < perturbations.size(); ++k) {
    out.push_back(perturbations[k].relative[at[k + 1]]);
  }
  return out;
}

double EvaluatorSettings::ModelWeight(std::size_t m) const {
  const std::vector<std::size_t> at = ModelIndices(*this, m);
  double w = AxisWeight(temperature_deviations_K, at[0]);
  for (std::size_t k = 0; k < perturbations.size(); ++k) {
    w *= AxisWeight(perturbations[k].relative, at[k + 1]);
  }
  return w;
}

std::string EvaluatorSettings::ModelLabel(std::size_t m) const {
  std::string label = "dT = " + Str(ModelTemperature(m)) + " K";
  const std::vector<double> d = ModelPerturbations(m);
  for (std::size_t k = 0; k < perturbations.size(); ++k) {
    label +=
        ", " + perturbations[k].parameter + " " + (d[k] >= 0 ? "+" : "") + Str(100 * d[k]) + " %";
  }
  return label;
}

std::vector<double> ZoneSpeeds(const std::vector<double>& refined,
                               const std::vector<double>& base) {
  std::vector<double> zones;
  for (double w : refined) {
    if (std::find(base.begin(), base.end(), w) == base.end()) zones.push_back(w);
  }
  return zones;
}

double TrackedSpeed(double speed, const std::vector<double>& base, const std::vector<double>& zones,
                    double fraction) {
  if (zones.empty() || std::find(base.begin(), base.end(), speed) != base.end()) return speed;
  double nearest = zones.front();
  for (double w : zones) {
    if (std::abs(w - speed) < std::abs(nearest - speed)) nearest = w;
  }
  return std::abs(nearest - speed) <= fraction * speed ? nearest : speed;
}

Design PerturbedDesign(const Design& design, const EvaluatorSettings& settings, std::size_t m) {
  Design out = design;
  // A perturbed AMB stiffness or mass moves the modes past each other: where the reduced model's
  // N modes would split a pair of repeated frequencies it keeps the pair (N + 1), as for a moved
  // AMB, rather than refusing the model (every model of the grid alike).
  if (out.driveline.ncv && !settings.perturbations.empty()) {
    out.driveline.ncv->chain.complete_repeated_groups = true;
  }
  const std::vector<double> delta = settings.ModelPerturbations(m);
  for (std::size_t k = 0; k < settings.perturbations.size(); ++k) {
    const ModelParameter p = FindModelParameter(design, settings.perturbations[k].parameter);
    DESIGN_THROW_UNLESS(p.relative, "perturbation of " + p.name +
                                        ": an absolute parameter is not a relative grid axis");
    p.set(&out, p.nominal * (1.0 + delta[k]));
  }
  return out;
}

bool EvaluatorSettings::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(std::isfinite(design_torque_N_m) && design_torque_N_m > 0)) {
    return fail("design_torque_N_m must be finite and > 0");
  }
  if (temperature_deviations_K.empty()) return fail("temperature_deviations_K is empty");
  for (double t : temperature_deviations_K) {
    if (!std::isfinite(t)) return fail("temperature_deviations_K must be finite");
  }
  if (!(std::isfinite(speed_rad_s) && speed_rad_s >= 0)) {
    return fail("speed_rad_s must be finite and >= 0");
  }
  for (std::size_t k = 0; k < perturbations.size(); ++k) {
    const ParameterAxis& a = perturbations[k];
    const std::string name =
        std::string("perturbations[") + std::to_string(k) + "] (" + a.parameter + ")";
    if (a.parameter.empty()) return fail(name + ": no parameter named");
    if (a.relative.empty()) return fail(name + ": no values");
    for (std::size_t i = 0; i < a.relative.size(); ++i) {
      if (!(std::isfinite(a.relative[i]) && a.relative[i] > -1.0)) {
        return fail(name + ": every relative value must be finite and > -1");
      }
      if (i > 0 && !(a.relative[i] > a.relative[i - 1])) {
        return fail(name + ": the values must be ascending");
      }
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (perturbations[j].parameter == a.parameter) return fail(name + ": given twice");
    }
  }
  if (!std::isfinite(static_misalignment_angle_rad) ||
      !std::isfinite(static_misalignment_offset_m)) {
    return fail("static_misalignment_angle_rad and static_misalignment_offset_m must be finite");
  }
  if (!(std::isfinite(damping_max_frequency_Hz) && damping_max_frequency_Hz > 0)) {
    return fail("damping_max_frequency_Hz must be finite and > 0");
  }
  if (!(placement.min_joint_clearance_m >= 0 && placement.min_amb_spacing_m >= 0)) {
    return fail("placement limits must be >= 0");
  }
  for (double w : sensitivity_speeds_rad_s) {
    if (!(std::isfinite(w) && w >= 0)) return fail("sensitivity_speeds_rad_s must be >= 0");
  }
  if (!(sensitivity_low_Hz > 0 && sensitivity_high_Hz > sensitivity_low_Hz &&
        std::isfinite(sensitivity_high_Hz))) {
    return fail("sensitivity grid: need 0 < sensitivity_low_Hz < sensitivity_high_Hz");
  }
  if (sensitivity_points < 10) return fail("sensitivity_points must be >= 10");
  std::string sub;
  if (!robust.box.speeds_rad_s.empty()) {
    if (!robust.box.IsValid(&sub)) return fail("robust.box: " + sub);
    if (robust.box.temperature_deviations_K != std::vector<double>{0.0}) {
      return fail(
          "robust.box: its temperature axis must be {0} (temperature_deviations_K is "
          "the temperature axis)");
    }
    if (!robust.refinement.IsValid(&sub)) return fail("robust.refinement: " + sub);
  }
  if (!frequency_placement.IsValid(&sub)) return fail("frequency_placement." + sub);
  if (!avc.harmonic.IsValid(&sub)) return fail("avc.harmonic." + sub);
  if (avc_time_domain.enabled && !avc_time_domain.IsValid(&sub)) {
    return fail("avc_time_domain." + sub);
  }
  if (!imbalance_sweep.speeds_rad_s.empty() && !imbalance_sweep.IsValid(&sub)) {
    return fail("imbalance_sweep." + sub);
  }
  return true;
}

bool AvcTimeDomainSettings::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (worst_points < 1) return fail("worst_points must be >= 1");
  if (!(std::isfinite(sample_rate_Hz) && sample_rate_Hz > 0))
    return fail("sample_rate_Hz must be > 0");
  if (!(std::isfinite(start_s) && start_s >= 0)) return fail("start_s must be >= 0");
  if (!(std::isfinite(update_period_s) && update_period_s > 0))
    return fail("update_period_s must be > 0");
  if (updates < 2) return fail("updates must be >= 2 (convergence is judged on the last step)");
  if (!(std::isfinite(convergence_tolerance) && convergence_tolerance > 0))
    return fail("convergence_tolerance must be > 0");
  return true;
}

void EvaluatorRegistry::Add(EvaluatorInfo info) {
  DESIGN_THROW_UNLESS(!info.name.empty(), "an evaluator needs a name");
  DESIGN_THROW_UNLESS(static_cast<bool>(info.evaluate),
                      "evaluator " + info.name + " has no function");
  DESIGN_THROW_UNLESS(Find(info.name) == nullptr,
                      "evaluator " + info.name + " is registered twice");
  evaluators_.push_back(std::move(info));
}

const EvaluatorInfo* EvaluatorRegistry::Find(const std::string& name) const {
  for (const EvaluatorInfo& e : evaluators_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

const EvaluatorInfo& EvaluatorRegistry::Get(const std::string& name) const {
  const EvaluatorInfo* e = Find(name);
  if (e == nullptr) {
    std::string known;
    for (const EvaluatorInfo& i : evaluators_) known += (known.empty() ? "" : ", ") + i.name;
    throw InputError("unknown evaluator \"" + name + "\" (known: " + known + ")");
  }
  return *e;
}

std::vector<std::string> EvaluatorRegistry::Names() const {
  std::vector<std::string> names;
  for (const EvaluatorInfo& e : evaluators_) names.push_back(e.name);
  return names;
}

std::vector<model::BearingSpec> PdEquivalentBearings(const std::vector<robust::AmbSite>& ambs,
                                                     const control::AxisControllerOptions& chain) {
  return PdEquivalentBearings(ambs,
                              std::vector<control::AxisControllerOptions>(ambs.size(), chain));
}

std::vector<model::BearingSpec> PdEquivalentBearings(
    const std::vector<robust::AmbSite>& ambs,
    const std::vector<control::AxisControllerOptions>& chains) {
  DESIGN_THROW_UNLESS(chains.size() == ambs.size(), "PdEquivalentBearings: one chain per AMB");
  std::vector<model::BearingSpec> out;
  for (std::size_t j = 0; j < ambs.size(); ++j) {
    const robust::AmbSite& site = ambs[j];
    const control::AxisControllerOptions& chain = chains[j];
    const control::AmbLinearization g = control::LinearizeAmb(site.amb);
    const double k = g.current_gain_N_A * chain.pid.kp_A_m - g.position_stiffness_N_m;
    const double c = g.current_gain_N_A * chain.pid.kd_A_s_m;
    DESIGN_THROW_UNLESS(k > 0, "AMB '" + site.name + "': k_i kp - k_x = " + Str(k) +
                                   " N/m is not positive: the PD-equivalent bearing cannot "
                                   "levitate (need kp_A_m > " +
                                   Str(g.position_stiffness_N_m / g.current_gain_N_A) + ")");
    model::BearingSpec b;
    b.at = site.at;
    b.stiffness_N_m = Eigen::Matrix2d::Identity() * k;
    b.damping_N_s_m = Eigen::Matrix2d::Identity() * c;
    out.push_back(b);
  }
  return out;
}

// The Configuration II H∞ feedback of the design at the settings' speed (thesis Ch. 5.4,
// design/parametric/config2_hinf.h, default options but the design's regularising weights,
// Design::hinf): what the three hinf_* evaluators report.
enum class HinfCriterion { kGamma, kStabilityBound, kExactMargin };

// The Configuration II model and H-infinity design of `d` at the settings' speed, kept per design
// in the workspace (the hinf_* and savc_* evaluators of one design share one synthesis).
struct Config2Loop {
  std::shared_ptr<const Config2TemperatureModel> model;
  std::shared_ptr<const Config2HinfDesign> hinf;
};

Config2Loop Config2LoopOf(const Design& d, const EvaluatorSettings& s, GridWorkspace* ws) {
  NcvModelCache* memo = DesignMemo(s, ws);
  if (memo != nullptr && memo->config2_hinf) return {memo->config2_model, memo->config2_hinf};
  Config2Loop l;
  l.model = std::make_shared<const Config2TemperatureModel>(d.driveline);
  Config2HinfOptions options;
  options.synthesis.control_weight = d.hinf.control;
  options.synthesis.measurement_noise_weight = d.hinf.measurement_noise;
  l.hinf = std::make_shared<const Config2HinfDesign>(
      DesignConfig2Hinf(*l.model, s.speed_rad_s, options));
  if (memo != nullptr) {
    memo->config2_model = l.model;
    memo->config2_hinf = l.hinf;
  }
  return l;
}

EvaluatorValue Config2HinfCriterion(const Design& d, const EvaluatorSettings& s, GridWorkspace* ws,
                                    HinfCriterion which) {
  if (d.driveline.ambs.empty()) return Failed("the driveline has no AMBs");
  try {
    const Config2Loop loop = Config2LoopOf(d, s, ws);
    const Config2HinfDesign& h = *loop.hinf;
    if (!h.synthesis.ok()) return Failed("H-infinity synthesis: " + h.synthesis.message);
    const std::string at = " at " + Str(s.speed_rad_s) + " rad/s";
    switch (which) {
      case HinfCriterion::kGamma:
        return Ok(h.synthesis.gamma, "gamma of the regularised plant" + at);
      case HinfCriterion::kStabilityBound:
        return Ok(h.margins.stability_bound_degF, "1/||G_qp|| (SVD-balanced)" + at);
      case HinfCriterion::kExactMargin:
        if (!h.margins.confirmed) return Failed("margins not confirmed: " + h.margins.message);
        return h.margins.lft.upper_margin <= h.margins.lft.lower_margin
                   ? Ok(h.margins.lft.upper_margin, "hot side" + at)
                   : Ok(h.margins.lft.lower_margin, "cold side" + at);
    }
  } catch (const InputError& e) {
    return Failed(e.what());
  }
  return Failed("unknown criterion");
}

// The SAVC on that loop (thesis Ch. 5.5–5.6, design/parametric/config2_savc.h, default
// options but w_eff = the design's Design::avc.effort and the band ΔT = the largest |δT| of the
// settings' temperature axis): what the savc_* and transmission-zero evaluators report.
enum class SavcCriterion {
  kConvergence,
  kMaxMargin,
  kWorstFb,
  kWorstFbavc,
  kWorstFbavcCurrent,
  kZeroDistance,
  kMinMarginOverSpeeds
};

EvaluatorValue Config2SavcCriterion(const Design& d, const EvaluatorSettings& s, GridWorkspace* ws,
                                    SavcCriterion which) {
  if (d.driveline.ambs.empty()) return Failed("the driveline has no AMBs");
  if (!(s.speed_rad_s > 0)) return Failed("the SAVC needs a speed > 0 (settings speed_rad_s)");
  try {
    const Config2Loop loop = Config2LoopOf(d, s, ws);
    const Config2TemperatureModel& model = *loop.model;
    const Config2HinfDesign& h = *loop.hinf;
    if (!h.synthesis.ok()) return Failed("H-infinity synthesis: " + h.synthesis.message);
    const std::string at = " at " + Str(s.speed_rad_s) + " rad/s";
    if (which == SavcCriterion::kZeroDistance) {
      const auto speeds =
          TransmissionZeroCriticalSpeeds(model, h.controller_si, s.speed_rad_s, 2 * s.speed_rad_s);
      double best = s.speed_rad_s;
      std::string where = "no transmission-zero critical speed below 2 Omega" + at;
      for (const auto& c : speeds) {
        if (std::abs(c.speed_rad_s - s.speed_rad_s) < best) {
          best = std::abs(c.speed_rad_s - s.speed_rad_s);
          where = "zero speed " + Str(c.speed_rad_s) + " rad/s (damping ratio " +
                  Str(c.damping_ratio) + ")" + at;
        }
      }
      return Ok(best, where);
    }
    if (which == SavcCriterion::kMinMarginOverSpeeds) {
      // The design speed's controller at every speed of the envelope: δT_max on the LFT loop
      // (the direct checks, one FE rebuild per margin, are savc_temperature_margin_degF's).
      if (s.savc_speeds_rad_s.empty()) {
        return Failed("no speeds: settings savc_speeds_rad_s (the run-up envelope)");
      }
      Config2SavcOptions o;
      o.effort_weights_m2_A2 = {d.avc.effort};
      o.performance_bound_degF = 0.0;  // the band's indices are not asked for
      o.performance_points = 2;
      o.direct_checks = false;
      // The grid, plus every transmission-zero critical speed inside its range (as the
      // config2_hinf kind's SAVC sweep): there T̂ is nearly singular and δT_conv dips (to ~0
      // with w_eff = 0), which a grid between them would step over.
      std::vector<double> speeds = s.savc_speeds_rad_s;
      for (double w : speeds) {
        if (!(w > 0)) return Failed("savc_speeds_rad_s: every speed must be > 0");
      }
      const auto [lo, hi] = std::minmax_element(speeds.begin(), speeds.end());
      const double low = *lo, high = *hi;
      for (const TransmissionZeroSpeed& c :
           TransmissionZeroCriticalSpeeds(model, h.controller_si, s.speed_rad_s, high)) {
        if (c.speed_rad_s >= low && c.speed_rad_s <= high) speeds.push_back(c.speed_rad_s);
      }
      double worst = std::numeric_limits<double>::infinity();
      std::string where;
      for (double w : speeds) {
        const Config2SavcPoint pt = EvaluateConfig2Savc(model, w, h.controller_si, o);
        if (!pt.nominal_stable) {
          return Failed("the H-infinity loop designed at " + Str(s.speed_rad_s) +
                        " rad/s is unstable at " + Str(w) + " rad/s");
        }
        if (pt.margins[0].max_degF < worst) {
          worst = pt.margins[0].max_degF;
          where = "at " + Str(w) + " rad/s (" +
                  (pt.margins[0].max_degF < pt.stability_bound_degF ? "dT_conv" : "dT_stab") +
                  " governs; w_eff " + Str(d.avc.effort) + " m^2/A^2, controller of " +
                  Str(s.speed_rad_s) + " rad/s)";
        }
      }
      return Ok(worst, where);
    }
    Config2SavcOptions o;
    o.effort_weights_m2_A2 = {d.avc.effort};
    double band_K = 0.0;
    for (double t : s.temperature_deviations_K) band_K = std::max(band_K, std::abs(t));
    o.performance_bound_degF = band_K / kKelvinPerDegF;
    o.direct_checks = which == SavcCriterion::kConvergence || which == SavcCriterion::kMaxMargin;
    const Config2SavcPoint pt = EvaluateConfig2Savc(model, s.speed_rad_s, h.controller_si, o);
    if (!pt.nominal_stable) return Failed("the nominal H-infinity loop is unstable" + at);
    const SavcConvergenceMargin& m = pt.margins[0];
    const std::string w = " (w_eff " + Str(d.avc.effort) + " m^2/A^2" + at + ")";
    switch (which) {
      case SavcCriterion::kConvergence:
        if (!m.confirmed) return Failed("SAVC margin not confirmed by the direct checks" + w);
        if (!std::isfinite(m.conv_degF)) {
          return Ok(std::min(o.max_deviation_degF, pt.stability_bound_degF),
                    "converges up to the scan's end min(1000 degF, dT_stab)" + w);
        }
        return Ok(m.conv_degF, (m.hot_degF <= m.cold_degF ? "hot side" : "cold side") + w);
      case SavcCriterion::kMaxMargin:
        if (!m.confirmed) return Failed("SAVC margin not confirmed by the direct checks" + w);
        return Ok(m.max_degF,
                  std::string(m.max_degF < pt.stability_bound_degF ? "dT_conv governs"
                                                                   : "dT_stab governs") +
                      w);
      case SavcCriterion::kWorstFb:
        if (!std::isfinite(pt.worst_fb_rms_vibration_m)) {
          return Failed("the band exceeds dT_stab" + w);
        }
        return Ok(pt.worst_fb_rms_vibration_m,
                  "sup over |dT| <= " + Str(o.performance_bound_degF) + " degF" + w);
      case SavcCriterion::kWorstFbavc:
        if (!std::isfinite(pt.worst_fbavc_rms_vibration_m[0])) {
          return Failed("the SAVC does not converge over |dT| <= " + Str(o.performance_bound_degF) +
                        " degF" + w);
        }
        return Ok(pt.worst_fbavc_rms_vibration_m[0],
                  "sup over |dT| <= " + Str(o.performance_bound_degF) + " degF" + w);
      case SavcCriterion::kWorstFbavcCurrent:
        if (!std::isfinite(pt.worst_fbavc_peak_current_A[0])) {
          return Failed("the SAVC does not converge over |dT| <= " + Str(o.performance_bound_degF) +
                        " degF" + w);
        }
        return Ok(pt.worst_fbavc_peak_current_A[0],
                  "largest axis, sup over |dT| <= " + Str(o.performance_bound_degF) + " degF" + w);
      case SavcCriterion::kZeroDistance:
      case SavcCriterion::kMinMarginOverSpeeds:
        break;
    }
  } catch (const InputError& e) {
    return Failed(e.what());
  }
  return Failed("unknown criterion");
}

// One member of an evaluator family: name, unit, criterion, description.
template <typename Criterion>
struct FamilyMember {
  const char* name;
  const char* unit;
  Criterion which;
  const char* description;
};

// Registers a family of evaluators that are one function fn(design, settings, workspace,
// criterion): each member gets the plain form (no workspace) and the workspace form.
template <typename Criterion, typename Fn>
void AddFamily(EvaluatorRegistry* r, std::initializer_list<FamilyMember<Criterion>> members,
               Fn fn) {
  for (const FamilyMember<Criterion>& m : members) {
    const Criterion w = m.which;
    r->Add({m.name, m.unit, m.description,
            [fn, w](const Design& d, const EvaluatorSettings& s) { return fn(d, s, nullptr, w); },
            [fn, w](const Design& d, const EvaluatorSettings& s, GridWorkspace* ws) {
              return fn(d, s, ws, w);
            }});
  }
}

EvaluatorRegistry BuiltinEvaluators() {
  EvaluatorRegistry r;
  r.Add({"shaft_mass_kg", "kg", "mass of the rotating tubes, sum of rho A L",
         [](const Design& d, const EvaluatorSettings&) {
           return Ok(ShaftMass(d.driveline), "rotating tube segments");
         }});
  r.Add({"torsional_buckling_safety_factor", "",
         "min over rotating tubes of the governing buckling torque / design torque",
         [](const Design& d, const EvaluatorSettings& s) { return BucklingSafetyFactor(d, s); }});
  r.Add({"first_bending_frequency_Hz", "Hz",
         "lowest mostly-lateral undamped mode, AMBs as PD-equivalent bearings, dT = 0",
         [](const Design& d, const EvaluatorSettings&) { return FirstMode(d, Family::kLateral); }});
  r.Add(
      {"first_torsion_frequency_Hz", "Hz",
       "lowest mostly-torsional undamped mode, AMBs as PD-equivalent bearings, dT = 0",
       [](const Design& d, const EvaluatorSettings&) { return FirstMode(d, Family::kTorsional); }});
  r.Add({"levitation_margin", "", "min over AMBs of k_i k_p / k_x (> 1 levitates)",
         [](const Design& d, const EvaluatorSettings&) { return LevitationMargin(d); }});
  r.Add({"amb_placement_clearance_m", "m",
         "smallest AMB distance to a joint/support or another AMB, minus its limit",
         [](const Design& d, const EvaluatorSettings& s) {
           if (d.driveline.ambs.empty()) return Failed("the driveline has no AMBs");
           return Ok(AmbPlacementClearance(d.driveline, s.placement), "actuator planes");
         }});
  r.Add({"min_lateral_damping_ratio", "",
         "worst damping ratio of the FE closed loop's lateral modes below the frequency limit, "
         "over the temperature axis",
         [](const Design& d, const EvaluatorSettings& s) {
           const ClosedLoopSummary c = SummariseClosedLoop(d, s, true);
           if (!std::isfinite(c.min_lateral_damping_ratio)) {
             return Failed("no lateral closed-loop mode below the frequency limit");
           }
           return Ok(c.min_lateral_damping_ratio, c.damping_where);
         }});
  r.Add({"peak_sensitivity", "",
         "largest |S| of any AMB axis of the FE closed loop (ISO 14839-3; zone in 'where'), "
         "over the temperature axis and the sensitivity speeds, grid maximum refined",
         [](const Design& d, const EvaluatorSettings& s) { return PeakSensitivity(d, s); }});
  r.Add({"max_amb_current_ratio", "",
         "peak synchronous control current at the reference imbalance / the AMB's limit, "
         "max over AMBs and the sweep (FE closed loop, dT = 0)",
         [](const Design& d, const EvaluatorSettings& s) { return ImbalanceRatio(d, s, false); }});
  r.Add({"max_amb_force_ratio", "",
         "peak synchronous AMB force at the reference imbalance / peak force capacity, max over "
         "AMBs and the sweep (FE closed loop, dT = 0)",
         [](const Design& d, const EvaluatorSettings& s) { return ImbalanceRatio(d, s, true); }});
  r.Add({"min_frequency_separation", "",
         "smallest |f_mode - k f_run| / f_mode of the lightly damped FE closed-loop modes from "
         "the order lines over the operating band (API 684/617 style; dT = 0)",
         [](const Design& d, const EvaluatorSettings& s) { return FrequencySeparation(d, s); }});
  for (const auto& [name, unit, which, description] :
       std::vector<std::tuple<std::string, std::string, MisalignmentCriterion, std::string>>{
           {"misalignment_max_static_current_A", "A", MisalignmentCriterion::kCurrent,
            "largest static control current of any AMB control axis holding the shaft bent by "
            "the static misalignment (sensor planes at the stators)"},
           {"misalignment_max_coil_plane_offset_m", "m", MisalignmentCriterion::kCoilPlaneOffset,
            "largest rotor-stator offset at a coil plane under the static misalignment, which "
            "the non-collocated sensors do not see (thesis Fig. 8.1)"},
           {"misalignment_max_amb_curvature_per_m", "1/m", MisalignmentCriterion::kAmbCurvature,
            "largest shaft curvature at an AMB under the static misalignment"},
           {"misalignment_max_surface_strain", "", MisalignmentCriterion::kSurfaceStrain,
            "largest surface bending strain kappa r_o on the rotating shaft under the static "
            "misalignment"},
           {"misalignment_max_ply_strain_ratio", "", MisalignmentCriterion::kPlyStrainRatio,
            "largest ply strain ratio (max-strain criterion: |eps1|, |eps2|, |gamma12| in ply "
            "axes over the stated allowables) of the laminated tubes at their largest static "
            "misalignment curvature (<= 1: within the allowables)"}}) {
    const MisalignmentCriterion w = which;
    r.Add({name, unit, description,
           [w](const Design& d, const EvaluatorSettings& s) { return Misalignment(d, s, w); }});
  }
  r.Add({"closed_loop_spectral_abscissa_per_s", "1/s",
         "max Re(lambda) of the FE closed loop over the temperature axis (< 0: stable)",
         [](const Design& d, const EvaluatorSettings& s) {
           const ClosedLoopSummary c = SummariseClosedLoop(d, s, false);
           return Ok(c.spectral_abscissa_per_s, c.abscissa_where);
         }});
  AddFamily<HinfCriterion>(
      &r,
      {{"hinf_gamma_per_degF", "1/degF", HinfCriterion::kGamma,
        "gamma of the Configuration II H-infinity feedback minimising ||G_qp|| of the "
        "temperature LFT at the settings' speed (regularised, thesis Ch. 5.4)"},
       {"hinf_temperature_margin_degF", "degF", HinfCriterion::kStabilityBound,
        "dT_stab = 1/||G_qp|| of that loop (small gain, SVD-balanced factorisation)"},
       {"hinf_exact_temperature_margin_degF", "degF", HinfCriterion::kExactMargin,
        "smaller of that loop's exact margins over dT (eigenvalue sweep of the LFT, each "
        "confirmed on the directly perturbed loop)"}},
      Config2HinfCriterion);
  AddFamily<SavcCriterion>(
      &r,
      {{"savc_convergence_margin_degF", "degF", SavcCriterion::kConvergence,
        "dT_conv: smallest |dT| where the SAVC's rho(Lambda) (Eq. 5.19, nominal estimate, "
        "w_eff = the design's AVC effort) reaches 1 on the Configuration II H-infinity loop "
        "at the settings' speed, both sides, confirmed on the directly perturbed model"},
       {"savc_temperature_margin_degF", "degF", SavcCriterion::kMaxMargin,
        "dT_max = min(dT_stab, dT_conv) of that loop (Eq. 5.24)"},
       {"savc_worst_fb_rms_vibration_m", "m", SavcCriterion::kWorstFb,
        "J_FB (Eq. 5.25): worst RMS 1x vibration over the 6 AMB sensors of the H-infinity "
        "loop under the Table 5.3 imbalance, sup over |dT| <= the largest |dT| of the "
        "settings' temperature axis"},
       {"savc_worst_fbavc_rms_vibration_m", "m", SavcCriterion::kWorstFbavc,
        "J_FBAVC (Eq. 5.25): the same with the converged SAVC (fails where it does not "
        "converge over the band)"},
       {"savc_worst_fbavc_peak_current_A", "A", SavcCriterion::kWorstFbavcCurrent,
        "largest 1x amplitude of the total control current over the 6 AMB axes with the "
        "converged SAVC under the Table 5.3 imbalance, sup over the same band (the swing about "
        "the bias; the static misalignment current adds to it)"},
       {"transmission_zero_speed_distance_rad_s", "rad/s", SavcCriterion::kZeroDistance,
        "distance of the nearest transmission-zero critical speed of the control path "
        "(u_SAVC -> y, damping ratio < 0.2) from the settings' speed (searched below 2 "
        "Omega; Omega itself when there is none)"},
       {"savc_min_temperature_margin_degF", "degF", SavcCriterion::kMinMarginOverSpeeds,
        "smallest dT_max = min(dT_stab, dT_conv) over the settings' savc_speeds_rad_s and the "
        "transmission-zero critical speeds between them, of the H-infinity controller "
        "synthesised at the settings' speed (a run-up envelope, Fig. 5.6; on the LFT loop, "
        "without the direct checks)"}},
      Config2SavcCriterion);
  r.Add({"robust_stability_index", "",
         "S of Eq. 4.29: weighted stable fraction of the uncertainty box, Floquet multipliers of "
         "the periodic AMB-NCV closed loop (speeds refined per design)",
         [](const Design& d, const EvaluatorSettings& s) {
           const BoxStability b = RobustOverBox(d, s);
           return Ok(b.index, b.index_where);
         },
         [](const Design& d, const EvaluatorSettings& s, GridWorkspace* ws) {
           BoxStability local;
           const BoxStability& b = RobustOverBoxIn(d, s, ws, &local);
           return Ok(b.index, b.index_where);
         }});
  r.Add({"worst_floquet_exponent_per_s",
         "1/s",
         "max Re(lambda) of the Floquet exponents over the uncertainty box (< 0: robustly "
         "stable), same model and box as robust_stability_index",
         [](const Design& d, const EvaluatorSettings& s) {
           const BoxStability b = RobustOverBox(d, s);
           return Ok(b.worst_exponent_per_s, b.worst_where);
         },
         [](const Design& d, const EvaluatorSettings& s, GridWorkspace* ws) {
           BoxStability local;
           const BoxStability& b = RobustOverBoxIn(d, s, ws, &local);
           return Ok(b.worst_exponent_per_s, b.worst_where);
         },
         {FloquetAtPoints, FloquetOverGrid, FloquetGridPoints}});
  AddFamily<NcvCriterion>(
      &r,
      {{"ncv_levitation_ratio", "", NcvCriterion::kLevitation,
        "k_p over the closed-loop levitation limit of the reduced NCV model (S = 0 below 1)"},
       {"ncv_min_bending_damping_ratio", "", NcvCriterion::kBendingDamping,
        "smallest damping ratio of the reduced model's underdamped bending modes at "
        "Omega = 0 (Table 4.6)"},
       {"ncv_peak_sensitivity", "", NcvCriterion::kPeakSensitivity,
        "largest ISO 14839-3 sensitivity of any AMB axis of the reduced model at the "
        "sensitivity speeds (maximum of the log grid)"},
       {"ncv_max_amb_current_ratio", "", NcvCriterion::kCurrentRatio,
        "peak synchronous control current at the reference imbalance / the AMB's limit, max "
        "over AMBs and the sweep (the box's speeds unless the sweep's own), on the reduced "
        "model with static correction"},
       {"ncv_max_amb_force_ratio", "", NcvCriterion::kForceRatio,
        "peak synchronous AMB force at the reference imbalance / peak force capacity, as "
        "ncv_max_amb_current_ratio"},
       {"ncv_min_frequency_separation", "", NcvCriterion::kFrequencySeparation,
        "smallest |f_mode - k f_run| / f_mode of the reduced model's lightly damped nominal "
        "closed-loop modes from the order lines over the operating band"}},
      NcvNominal);
  AddFamily<AvcCriterion>(
      &r,
      {{"avc_robust_convergence", "", AvcCriterion::kSigma,
        "sigma of Eq. 4.33: largest MHAVC convergence metric rho(Lambda) over the "
        "uncertainty box under the design's AVC weights (< 1 converges everywhere)"},
       {"avc_worst_rms_vibration_m", "m", AvcCriterion::kRmsVibration,
        "worst converged overall RMS shaft vibration at the AMB sensors over the box (PID + "
        "MHAVC, Eq. 4.34)"},
       {"avc_worst_rms_current_A", "A", AvcCriterion::kRmsCurrent,
        "worst converged overall RMS AMB control current over the box (Eq. 4.34)"},
       {"avc_worst_peak_force_ratio", "", AvcCriterion::kPeakForceRatio,
        "worst converged peak AMB force over the box, per AMB axis over its peak force "
        "capacity (F = k_x x + k_i i at the coil plane)"},
       {"avc_worst_peak_current_A", "A", AvcCriterion::kPeakCurrent,
        "worst converged peak AMB control current over the box (Eq. 4.35)"},
       {"avc_worst_peak_coil_voltage_V", "V", AvcCriterion::kCoilVoltage,
        "worst converged peak coil voltage R (i_bias +- i) +- L di/dt over the box, one period "
        "sampled and refined (the AMBs' stated coil data)"},
       {"avc_worst_peak_slew_rate_A_per_s", "A/s", AvcCriterion::kSlewRate,
        "worst converged peak |di/dt| of the AMB control current over the box"},
       {"avc_worst_peak_coil_power_W", "W", AvcCriterion::kCoilPower,
        "worst converged peak instantaneous power |v i| an amplifier delivers to one coil "
        "(bias included) over the box"},
       {"avc_worst_amplifier_limit_ratio", "", AvcCriterion::kAmplifierRatio,
        "worst over the box and the AMB axes of the largest of coil voltage / supply voltage, "
        "slew rate / slew-rate limit and coil power / control-power limit (<= 1: within the "
        "amplifier's stated limits)"}},
      AvcValue);
  return r;
}

}  // namespace design::parametric
