#include "ncv_amb_input.h"

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/study/amb_input.h"
#include "design/study/configuration_one.h"
#include "design/study/driveline_input.h"
#include "design/study/sweep.h"

namespace design::study {
namespace {

// Retained modes, torsion damping, load inertia, torque law and (with `temperature_law`) the
// linear temperature law.
void ReadModelOptions(const Table& t, bool temperature_law, robust::NcvAmbDrivelineSpec* spec) {
  if (t.Has("modes")) spec->num_modes = static_cast<int>(t.Integer("modes", 2, 60));
  spec->torsion_damping_ratio =
      t.Number("torsion_damping_ratio", Range::Closed(0, 1), spec->torsion_damping_ratio);
  if (t.Has("load_inertia_kg_m2")) {
    spec->load_inertia_kg_m2 =
        t.Quantity("load_inertia_kg_m2", unit::kKilogramSquareMetre, Range::Closed(0, 1e4));
  }
  spec->load_torque_speed_exponent =
      t.Number("load_torque_speed_exponent", Range::Closed(0, 3), spec->load_torque_speed_exponent);
  if (!temperature_law) return;
  // Linear temperature law (Eq. 5.3): sensitivities per °F of deviation, SI per kelvin inside.
  const Range r = Range::Closed(-10, 10);
  if (t.Has("bending_stiffness_percent_per_degF")) {
    spec->bending_stiffness_per_K =
        t.Quantity("bending_stiffness_percent_per_degF", unit::kPercentPerDegF, r);
  }
  if (t.Has("torsion_stiffness_percent_per_degF")) {
    spec->torsion_stiffness_per_K =
        t.Quantity("torsion_stiffness_percent_per_degF", unit::kPercentPerDegF, r);
  }
  if (t.Has("damping_percent_per_degF")) {
    spec->damping_per_K = t.Quantity("damping_percent_per_degF", unit::kPercentPerDegF, r);
  }
}

}  // namespace

robust::NcvAmbDrivelineSpec ReadNcvAmbDriveline(const Table& root,
                                                control::AxisControllerOptions* controller) {
  robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
  bool from_file = false;
  const auto d = root.OptionalSubtable("driveline");
  if (d && d->Has("segments")) {
    const AmbDrivelineInput a = ReadAmbDriveline(*d);
    if (a.ambs.empty()) d->Fail("ambs", "the closed loop needs [[driveline.ambs]]");
    const Table ncv = root.Subtable("ncv");
    spec = robust::NcvAmbDrivelineSpec{};
    spec.rotor = a.driveline.spec;
    spec.build = a.driveline.build;
    spec.ambs = a.ambs;
    // ReadAmbDriveline already put the AMB rotors and their stations into the spec.
    for (robust::AmbSite& site : spec.ambs) {
      site.amb.rotor_mass_kg = 0.0;
      site.amb.rotor_polar_inertia_kg_m2 = 0.0;
      site.amb.rotor_transverse_inertia_kg_m2 = 0.0;
    }
    ReadNcvChain(ncv, a.driveline, true, &spec);
    if (a.has_controller) {
      *controller = a.controller;
      from_file = true;
    }
  } else if (d) {
    ReadModelOptions(*d, true, &spec);
    if (d->Has("sensor_offset_mm")) {
      const double off =
          d->Quantity("sensor_offset_mm", unit::kMillimetre, Range::Closed(-200, 200));
      for (robust::AmbSite& s : spec.ambs) s.amb.sensor_offset_m = off;
    }
  }
  if (root.Has("controller") || !from_file) {
    *controller = ReadAxisController(root.Subtable("controller"));
  }
  std::string error;
  if (!spec.IsValid(&error)) root.Fail("driveline", error);
  // The checks that need the model itself (a modal truncation through a repeated frequency):
  // the model is built once here (tens of ms) so that they point at the study file's key.
  try {
    const robust::NcvAmbDriveline probe(spec);
  } catch (const InputError& e) {
    const std::string message = e.what();
    const std::optional<Table> options = d && d->Has("segments") ? root.OptionalSubtable("ncv") : d;
    if (options && options->Has("modes") && message.find("num_modes") != std::string::npos) {
      options->Fail("modes", message);
    }
    root.Fail("driveline", message);
  }
  return spec;
}

void ReadNcvCouplings(const Table& ncv, const DrivelineInput& input,
                      parametric::Driveline* driveline) {
  parametric::NcvCouplings couplings;
  ReadNcvChain(ncv, input, false, &couplings.chain);
  driveline->ncv = couplings;
  try {
    const robust::NcvAmbDriveline probe(parametric::NcvSpecAt(*driveline));
  } catch (const InputError& e) {
    const std::string m = e.what();
    ncv.Fail(m.find("num_modes") != std::string::npos && ncv.Has("modes") ? "modes" : "joints", m);
  }
}

void ReadNcvChain(const Table& ncv, const DrivelineInput& driveline, bool temperature_law,
                  robust::NcvAmbDrivelineSpec* spec) {
  for (const Table& j : ncv.TableArray("joints")) {
    robust::NcvJointSite site;
    site.name = j.String("name", "joint " + std::to_string(spec->joints.size()));
    if (j.Has("input_end")) site.input_end = ReadStation(j.Subtable("input_end"), driveline);
    if (j.Has("output_end")) site.output_end = ReadStation(j.Subtable("output_end"), driveline);
    if (j.Has("phase_deg")) {
      site.phase_rad = j.Quantity("phase_deg", unit::kDegree, Range::Closed(-360, 360));
    }
    site.influence_v = j.Number("influence_v", Range::Closed(-10, 10), 0.0);
    site.influence_w = j.Number("influence_w", Range::Closed(-10, 10), 0.0);
    spec->joints.push_back(site);
  }
  if (spec->joints.empty()) ncv.Fail("joints", "at least one [[ncv.joints]] is needed");
  ReadModelOptions(ncv, temperature_law, spec);
}

robust::OperatingBox ReadOperatingBox(const Table& b, bool* refine) {
  robust::OperatingBox box;
  box.speeds_rad_s =
      ReadAxis(b, "speed_rpm", unit::kRpm, Range::Closed(0, 60000), "speed_rad_s").values;
  box.torques_N_m =
      ReadAxis(b, "load_torque_Nm", unit::kNewtonMetre, Range::Closed(0, 1e5), "load_torque_N_m")
          .values;
  box.misalignments_rad =
      ReadAxis(b, "misalignment_deg", unit::kDegree, Range::Closed(0, 30), "misalignment_rad")
          .values;
  if (b.Has("misalignment_plane_deg")) {
    box.misalignment_plane_rad =
        b.Quantity("misalignment_plane_deg", unit::kDegree, Range::Closed(-180, 180));
  }
  if (b.Has("temperature_deviation_degF")) {
    box.temperature_deviations_K = ReadAxis(b, "temperature_deviation_degF", unit::kDegFDeviation,
                                            Range::Closed(-300, 300), "temperature_deviation_K")
                                       .values;
  }
  *refine = b.Boolean("refine_speeds", true);
  std::string error;
  if (!box.IsValid(&error)) b.Fail("speed_rpm", error);
  return box;
}

void ReadFloquetOptions(const Table& f, floquet::FloquetOptions* options) {
  options->multiplier_tolerance =
      f.Number("multiplier_tolerance", Range::Closed(1e-12, 1e-3), options->multiplier_tolerance);
  floquet::MethodFromName(f.Choice("method", floquet::MethodNames(), "automatic"),
                          &options->method);
}

}  // namespace design::study

namespace design::study {

void ReadReferenceImbalance(const Table& im, double top_speed,
                            robust::ReferenceImbalance* reference,
                            control::SynchronousSweepOptions* sweep, bool* static_correction) {
  const bool by_ecc = im.Has("midspan_eccentricity_m"), by_grade = im.Has("grade_mm_s");
  if (by_ecc && by_grade) {
    im.Fail("grade_mm_s", "give either midspan_eccentricity_m or grade_mm_s, not both");
  }
  if (by_ecc) {
    reference->midspan_eccentricity_m =
        im.Quantity("midspan_eccentricity_m", unit::kMetre, Range::Closed(0, 0.01));
  } else if (by_grade) {
    // ISO 21940-11 grade at the maximum service speed (default: the top speed given).
    const double grade = im.Number("grade_mm_s", Range::Closed(0, 4000));
    const double service = im.Quantity("service_speed_rpm", unit::kRpm, Range::Positive(),
                                       top_speed > 0 ? top_speed / unit::kRpm.scale : 5000.0);
    reference->midspan_eccentricity_m = robust::MidspanEccentricityForBalanceGrade(grade, service);
  }
  if (im.Has("segment_phases_deg")) {
    reference->segment_phases_rad =
        im.Quantities("segment_phases_deg", unit::kDegree, Range::Closed(-360, 360));
  }
  sweep->uniform_points =
      static_cast<int>(im.Integer("uniform_speeds", 0, 10000, sweep->uniform_points));
  if (static_correction != nullptr) {
    *static_correction = im.Boolean("static_correction", *static_correction);
  }
}

void ReadFrequencyPlacement(const Table& fp, control::FrequencyPlacementOptions* o) {
  o->operating_speed_rad_s =
      fp.Quantity("operating_speed_rpm", unit::kRpm, Range::Closed(1, 1e6), 4815.0);
  o->band_fraction =
      0.01 * fp.Number("band_percent", Range::Closed(0, 99), 100.0 * o->band_fraction);
  o->band_points = static_cast<int>(fp.Integer("band_points", 1, 1000, o->band_points));
  if (fp.Has("orders")) {
    o->orders.clear();
    for (double k : fp.Numbers("orders", Range::Closed(1, 100))) {
      if (k != std::floor(k)) fp.Fail("orders", "orders must be whole numbers (1, 2, 4, ...)");
      o->orders.push_back(static_cast<int>(k));
    }
  }
  o->max_frequency_hz =
      fp.Quantity("max_frequency_Hz", unit::kHertz, Range::Closed(0, 1e6), o->max_frequency_hz);
  o->max_damping_ratio = fp.Number("max_damping_ratio", Range::Closed(0, 1), o->max_damping_ratio);
}

// The table (CPU seconds per point of the Fig. 4.3 model, load torques 0 and 2500 N m averaged)
// was measured with scripts/measure-point-cost.sh on 24 Dec 2026; docs/performance.md ("Sizing a
// cluster job") has it with the check against a whole 4275-point box (predicted +12 %).
double ConfigurationOnePointCost(const robust::DrivelineOperatingPoint& p) {
  constexpr std::size_t kS = 6, kM = 3;
  constexpr double kSpeedsRpm[kS] = {0, 102, 510, 1020, 2551, 5000};
  constexpr double kMisalignmentsDeg[kM] = {0, 4, 8};
  constexpr double kSeconds[kS][kM] = {{0.0106, 0.0166, 0.017},   {0.019, 0.0798, 0.216},
                                       {0.00413, 0.056, 0.0901},  {0.00272, 0.0251, 0.0666},
                                       {0.00183, 0.0129, 0.0151}, {0.00178, 0.00741, 0.0105}};
  // Position of x in `axis` as (cell, weight of the upper end), clamped to the table.
  auto locate = [](const double* axis, std::size_t n, double x) {
    if (x <= axis[0]) return std::pair<std::size_t, double>{0, 0.0};
    for (std::size_t k = 1; k < n; ++k) {
      if (x <= axis[k])
        return std::pair<std::size_t, double>{k - 1, (x - axis[k - 1]) / (axis[k] - axis[k - 1])};
    }
    return std::pair<std::size_t, double>{n - 2, 1.0};
  };
  const auto [i, u] = locate(kSpeedsRpm, kS, p.speed_rad_s * 60.0 / (2 * units::kPi));
  const auto [j, w] =
      locate(kMisalignmentsDeg, kM,
             std::hypot(p.misalignment_v_rad, p.misalignment_w_rad) * 180.0 / units::kPi);
  return (1 - u) * ((1 - w) * kSeconds[i][j] + w * kSeconds[i][j + 1]) +
         u * ((1 - w) * kSeconds[i + 1][j] + w * kSeconds[i + 1][j + 1]);
}

robust::RobustStabilityResult JournalledRobustStability(
    const robust::NcvAmbDriveline& driveline, const robust::OperatingBoxKinematics& kinematics,
    const control::AmbFeedback& feedback, const robust::RobustStabilityOptions& options,
    robust::StabilityWorkspace* workspace, PointParts* parts) {
  const robust::OperatingBox& box = kinematics.box;
  return robust::EvaluateRobustStability(
      box, options, [&](std::size_t i, int pass, const floquet::FloquetOptions& fo) {
        const std::vector<double> v = parts->Get(2 * i + static_cast<std::size_t>(pass), [&] {
          const robust::PointStability s = robust::EvaluatePointStability(
              driveline.Plant(box.Point(i), kinematics.cases[box.CaseOf(i)]), feedback, fo,
              workspace);
          return std::vector<double>{s.max_real_exponent_per_s, s.exponent_error_per_s,
                                     static_cast<double>(s.verdict), s.converged ? 1.0 : 0.0,
                                     s.decided_early ? 1.0 : 0.0};
        });
        DESIGN_THROW_UNLESS(v.size() == 5, "a journalled box point has " +
                                               std::to_string(v.size()) +
                                               " values, 5 expected: use a fresh --out folder");
        robust::PointStability s;
        s.max_real_exponent_per_s = v[0];
        s.exponent_error_per_s = v[1];
        s.verdict = static_cast<floquet::Verdict>(static_cast<int>(v[2]));
        s.converged = v[3] != 0.0;
        s.decided_early = v[4] != 0.0;
        return s;
      });
}

}  // namespace design::study
