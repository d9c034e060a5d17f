#include "design/study/amb_input.h"

#include <string>

#include "design/control/amb.h"
#include "design/core/error.h"
#include "design/parametric/evaluators.h"

namespace design::study {

namespace {

std::string Str(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

robust::AmbSite ReadAmbSite(const Table& t, const DrivelineInput& d, std::size_t index) {
  robust::AmbSite site;
  site.name = t.String("name", "AMB" + std::to_string(index + 1));
  site.at = ReadStation(t, d);
  if (!d.spec.segments[static_cast<std::size_t>(site.at.segment)].rotating) {
    t.Fail("segment", "an AMB acts on a rotating segment (a shaft), not on a foundation beam");
  }
  const control::AmbOptions def;
  control::AmbOptions& a = site.amb;
  a.gap_m = t.Quantity("gap_um", unit::kMicrometre, Range::Positive(), def.gap_m * 1e6);
  a.backup_gap_m =
      t.Quantity("backup_gap_um", unit::kMicrometre, Range::Positive(), def.backup_gap_m * 1e6);
  if (a.backup_gap_m > a.gap_m) {
    t.Fail("backup_gap_um",
           "the backup gap " + Str(a.backup_gap_m * 1e6) + " um exceeds the magnetic gap " +
               Str(a.gap_m * 1e6) +
               " um: the rotor would touch the stator first (allowed (0, gap_um])");
  }
  a.bias_current_A =
      t.Quantity("bias_current_A", unit::kAmpere, Range::Positive(), def.bias_current_A);
  a.saturation_current_A = t.Quantity("saturation_current_A", unit::kAmpere, Range::Positive(),
                                      def.saturation_current_A);
  if (!(a.saturation_current_A > a.bias_current_A)) {
    t.Fail("saturation_current_A", "must exceed bias_current_A = " + Str(a.bias_current_A) +
                                       " A (allowed (bias_current_A, inf))");
  }
  a.force_constant_N_m2_A2 =
      t.Number("force_constant_N_m2_A2", Range::Positive(), def.force_constant_N_m2_A2);
  a.peak_force_N = t.Quantity("peak_force_N", unit::kNewton, Range::Positive(), def.peak_force_N);
  a.rms_force_N = t.Quantity("rms_force_N", unit::kNewton, Range::Positive(), def.rms_force_N);
  a.control_axis_angle_rad =
      t.Quantity("control_axis_angle_deg", unit::kDegree, Range::Closed(-360, 360),
                 def.control_axis_angle_rad / units::kDegToRad);
  a.sensor_offset_m =
      t.Quantity("sensor_offset_mm", unit::kMillimetre, Range::Any(), def.sensor_offset_m * 1e3);
  // A bearing rotor (lamination stack) between 1 g and 10 t, or none (0: the loop sees the
  // shaft alone): 1e-320 or 9.2e18 kg used to validate and then fail the run's modal
  // reduction ("num_modes splits the repeated natural frequency").
  a.rotor_mass_kg =
      t.Quantity("rotor_mass_kg", unit::kKilogram, Range::NonNegative(), def.rotor_mass_kg);
  if (a.rotor_mass_kg != 0 && !Range::Closed(1e-3, 1e4).Contains(a.rotor_mass_kg)) {
    t.Fail("rotor_mass_kg", "value " + Str(a.rotor_mass_kg) +
                                " is out of range: allowed 0 (no rotor) or [0.001, 10000] "
                                "(kilograms)");
  }
  a.rotor_length_m = t.Quantity("rotor_length_mm", unit::kMillimetre, Range::NonNegative(),
                                def.rotor_length_m * 1e3);
  a.rotor_polar_inertia_kg_m2 = t.Quantity("rotor_polar_inertia_kg_m2", unit::kKilogramSquareMetre,
                                           Range::NonNegative(), def.rotor_polar_inertia_kg_m2);
  a.rotor_transverse_inertia_kg_m2 =
      t.Quantity("rotor_transverse_inertia_kg_m2", unit::kKilogramSquareMetre, Range::NonNegative(),
                 def.rotor_transverse_inertia_kg_m2);
  // The coils and amplifier of each axis (not in Table 4.2: the defaults are stated
  // assumptions, control::AmbCoilOptions). Without coil_inductance_mH the inductance follows
  // the force law, 2 G_b / h_gap, and moves with the gap and force constant given here.
  control::AmbCoilOptions& c = a.coil;
  c.inductance_H = t.Has("coil_inductance_mH") ? t.Quantity("coil_inductance_mH", unit::kMillihenry,
                                                            Range::Closed(1e-3, 1e4))
                                               : 0.0;
  c.resistance_ohm =
      t.Quantity("coil_resistance_ohm", unit::kOhm, Range::Closed(0, 1e3), def.coil.resistance_ohm);
  c.supply_voltage_V = t.Quantity("supply_voltage_V", unit::kVolt, Range::Closed(1e-3, 1e5),
                                  def.coil.supply_voltage_V);
  c.slew_rate_limit_A_s = t.Quantity("slew_rate_limit_A_per_ms", unit::kAmpPerMillisecond,
                                     Range::Closed(1e-6, 1e6), def.coil.slew_rate_limit_A_s * 1e-3);
  c.control_power_limit_W = t.Quantity("control_power_limit_W", unit::kWatt,
                                       Range::Closed(1e-3, 1e7), def.coil.control_power_limit_W);
  std::string error;
  if (!site.IsValid(d.spec, &error)) {
    // The field checks above leave only the sensor plane falling off the segment, which two
    // keys decide; when an including file overrides one of them the two sit in different
    // files: name both, and point at the position (the key an override usually moves).
    if (!t.Has("sensor_offset_mm")) t.Fail("x_m", error);
    const SourceLocation at = t.Location("x_m"), off = t.Location("sensor_offset_mm");
    if (at.file == off.file) t.Fail("sensor_offset_mm", error);
    t.Fail("x_m",
           error + " (x_m at " + at.ToString() + ", sensor_offset_mm at " + off.ToString() + ")");
  }
  return site;
}

}  // namespace

control::AxisControllerOptions ReadAxisController(const Table& t,
                                                  const control::AxisControllerOptions* base) {
  // One reader for every study kind that takes a feedback chain (the Floquet studies and the
  // frequency-response study alike), and for an AMB's own chain over the shared one (`base`).
  control::AxisControllerOptions c = base ? *base : control::AxisControllerOptions{};
  // The gains are required unless a base chain gives them.
  auto gain = [&](const char* key, const Range& range, double* value) {
    *value = base ? t.Number(key, range, *value) : t.Number(key, range);
  };
  gain("kp_A_m", Range::Positive(), &c.pid.kp_A_m);
  gain("kd_A_s_m", Range::Closed(0, 1e6), &c.pid.kd_A_s_m);
  gain("ki_A_m_s", Range::Closed(0, 1e9), &c.pid.ki_A_m_s);
  c.pid.derivative_rolloff_hz = t.Quantity("derivative_rolloff_Hz", unit::kHertz,
                                           Range::NonNegative(), c.pid.derivative_rolloff_hz);
  if (const auto s = t.OptionalSubtable("delay")) {
    control::PadeDelayOptions o;
    const bool rate = s->Has("sample_rate_Hz");
    const bool tau = s->Has("delay_s");
    if (rate == tau) s->Fail("delay_s", "give either sample_rate_Hz or delay_s (exactly one)");
    if (rate) {
      // A digital controller samples at 1 Hz to 1 GHz and computes within 1000 samples: the
      // delay (n + 1/2) / fs stays finite (sample_rate_Hz = 1e-320 made it inf and tripped the
      // invariant below, aborting validate).
      const double fs = s->Quantity("sample_rate_Hz", unit::kHertz, Range::Closed(1, 1e9));
      const double n = s->Number("computation_samples", Range::Closed(0, 1000), 1.0);
      o.delay_s = control::PadeDelayOptions::DigitalControllerDelay(fs, n);
    } else {
      o.delay_s = s->Quantity("delay_s", unit::kSecond, Range::Closed(0, 1));
    }
    o.order = static_cast<int>(s->Integer("pade_order", 1, 10, o.order));
    c.delay = o;
  }
  if (const auto s = t.OptionalSubtable("low_pass")) {
    control::SecondOrderLowPassOptions o;
    o.natural_frequency_hz = s->Quantity("corner_Hz", unit::kHertz, Range::Positive());
    o.damping_ratio = s->Number("damping_ratio", Range::Positive(), o.damping_ratio);
    c.low_pass = o;
  }
  if (const auto s = t.OptionalSubtable("lead_lag")) {
    control::LeadLagOptions o;
    o.zero_hz = s->Quantity("zero_Hz", unit::kHertz, Range::Positive());
    o.pole_hz = s->Quantity("pole_Hz", unit::kHertz, Range::Positive());
    c.lead_lag = o;
  }
  if (const auto s = t.OptionalSubtable("amplifier")) {
    control::FirstOrderLowPassOptions o;
    o.bandwidth_hz = s->Quantity("bandwidth_Hz", unit::kHertz, Range::Positive());
    c.amplifier = o;
  }
  std::string error;
  DESIGN_DEMAND(c.IsValid(&error));  // every field was range-checked above
  return c;
}

AmbDrivelineInput ReadAmbDriveline(const Table& t, AmbChains chains) {
  AmbDrivelineInput in;
  in.driveline = ReadDriveline(t);
  const std::vector<Table> ambs = t.TableArray("ambs");
  bool own_chains = false;
  for (std::size_t k = 0; k < ambs.size(); ++k) {
    robust::AmbSite site = ReadAmbSite(ambs[k], in.driveline, k);
    for (const robust::AmbSite& other : in.ambs) {
      if (other.name == site.name) ambs[k].Fail("name", "AMB \"" + site.name + "\" given twice");
    }
    in.ambs.push_back(std::move(site));
    if (ambs[k].Has("controller")) {
      if (chains == AmbChains::kShared) {
        ambs[k].Fail("controller",
                     "this study kind applies one feedback chain to every AMB: give it in "
                     "[driveline.controller] (a chain per AMB is read by design_optimization, "
                     "rotordynamics and amb_frequency_response)");
      }
      own_chains = true;
    }
  }
  if (const auto c = t.OptionalSubtable("controller")) {
    in.controller = ReadAxisController(*c);
    in.has_controller = true;
  }
  if (own_chains) {
    // Each AMB's chain: its own table over the shared chain (keys it gives replace the shared
    // chain's, a filter block replaces the shared block), or the shared chain itself.
    for (std::size_t k = 0; k < ambs.size(); ++k) {
      const auto own = ambs[k].OptionalSubtable("controller");
      if (!own && !in.has_controller) {
        ambs[k].Fail("controller",
                     "AMB \"" + in.ambs[k].name +
                         "\" has no chain: give [driveline.ambs.controller] here or a "
                         "shared [driveline.controller]");
      }
      in.amb_controllers.push_back(
          own ? ReadAxisController(*own, in.has_controller ? &in.controller : nullptr)
              : in.controller);
    }
  } else if (!in.ambs.empty() && !in.has_controller) {
    t.Fail("controller",
           "[driveline.controller] is required with [[driveline.ambs]] (kp_A_m, kd_A_s_m, "
           "ki_A_m_s, optional delay, low_pass, lead_lag, amplifier)");
  }
  robust::AddAmbsToSpec(in.ambs, &in.driveline.spec);  // sites validated above: cannot throw
  in.driveline.baseline.ambs = in.ambs;
  in.driveline.baseline.controller = in.controller;
  in.driveline.baseline.amb_controllers = in.amb_controllers;
  return in;
}

std::vector<model::BearingSpec> AmbEquivalentBearings(const AmbDrivelineInput& input) {
  // From the input's own fields, not from driveline.baseline: a kind may have moved the
  // structure out (rotordynamics keeps the AMBs and chains and takes the driveline).
  if (input.amb_controllers.empty()) {
    return parametric::PdEquivalentBearings(input.ambs, input.controller);
  }
  return parametric::PdEquivalentBearings(input.ambs, input.amb_controllers);
}

}  // namespace design::study
