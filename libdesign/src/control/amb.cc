#include "design/control/amb.h"

#include <algorithm>
#include <cmath>

#include "design/core/error.h"
#include "design/core/validation.h"

namespace design::control {
namespace {

void ThrowUnlessValid(const AmbOptions& amb) {
  std::string error;
  DESIGN_THROW_UNLESS(amb.IsValid(&error), "AmbOptions: " + error);
}
}  // namespace

bool AmbOptions::IsValid(std::string* error) const {
  if (!Positive(gap_m)) return Fail(error, "gap_m must be positive");
  if (!Positive(backup_gap_m) || backup_gap_m > gap_m) {
    return Fail(error, "backup_gap_m must be positive and not larger than gap_m");
  }
  if (!Positive(bias_current_A)) return Fail(error, "bias_current_A must be positive");
  if (!Positive(saturation_current_A) || saturation_current_A <= bias_current_A) {
    return Fail(error, "saturation_current_A must be larger than bias_current_A");
  }
  if (!Positive(force_constant_N_m2_A2)) {
    return Fail(error, "force_constant_N_m2_A2 must be positive");
  }
  if (!Positive(peak_force_N)) return Fail(error, "peak_force_N must be positive");
  if (!Positive(rms_force_N)) return Fail(error, "rms_force_N must be positive");
  if (!std::isfinite(control_axis_angle_rad)) {
    return Fail(error, "control_axis_angle_rad must be finite");
  }
  if (!std::isfinite(sensor_offset_m)) return Fail(error, "sensor_offset_m must be finite");
  if (!NonNegative(rotor_mass_kg)) return Fail(error, "rotor_mass_kg must be non-negative");
  if (!NonNegative(rotor_length_m)) return Fail(error, "rotor_length_m must be non-negative");
  if (!NonNegative(rotor_transverse_inertia_kg_m2)) {
    return Fail(error, "rotor_transverse_inertia_kg_m2 must be non-negative");
  }
  if (!NonNegative(rotor_polar_inertia_kg_m2)) {
    return Fail(error, "rotor_polar_inertia_kg_m2 must be non-negative");
  }
  std::string why;
  if (!coil.IsValid(&why)) return Fail(error, "coil." + why);
  return true;
}

bool AmbCoilOptions::IsValid(std::string* error) const {
  if (!NonNegative(inductance_H)) return Fail(error, "inductance_H must be non-negative");
  if (!NonNegative(resistance_ohm)) return Fail(error, "resistance_ohm must be non-negative");
  if (!Positive(supply_voltage_V)) return Fail(error, "supply_voltage_V must be positive");
  if (!Positive(slew_rate_limit_A_s)) return Fail(error, "slew_rate_limit_A_s must be positive");
  if (!Positive(control_power_limit_W)) {
    return Fail(error, "control_power_limit_W must be positive");
  }
  return true;
}

double CoilInductance(const AmbOptions& amb) {
  ThrowUnlessValid(amb);
  if (amb.coil.inductance_H > 0) return amb.coil.inductance_H;
  return 2.0 * amb.force_constant_N_m2_A2 / amb.gap_m;
}

double AmbForce(const AmbOptions& amb, double displacement_m, double control_current_A) {
  ThrowUnlessValid(amb);
  const double h = amb.gap_m;
  DESIGN_THROW_UNLESS(std::abs(displacement_m) < h,
                      "AmbForce: |displacement_m| must be smaller than the gap");
  const double ip = amb.bias_current_A + control_current_A;
  const double im = amb.bias_current_A - control_current_A;
  const double gp = h - displacement_m;
  const double gm = h + displacement_m;
  return amb.force_constant_N_m2_A2 * (ip * ip / (gp * gp) - im * im / (gm * gm));
}

AmbLinearization LinearizeAmbAt(const AmbOptions& amb, double displacement_m,
                                double control_current_A) {
  ThrowUnlessValid(amb);
  const double h = amb.gap_m;
  DESIGN_THROW_UNLESS(std::abs(displacement_m) < h,
                      "LinearizeAmbAt: |displacement_m| must be smaller than the gap");
  const double g = amb.force_constant_N_m2_A2;
  const double ip = amb.bias_current_A + control_current_A;
  const double im = amb.bias_current_A - control_current_A;
  const double gp = h - displacement_m;
  const double gm = h + displacement_m;
  AmbLinearization lin;
  lin.force_N = g * (ip * ip / (gp * gp) - im * im / (gm * gm));
  // d/dx of i²/(h∓x)² is ±2 i²/(h∓x)³; d/di of (i_b ± i)² is ±2 (i_b ± i).
  lin.position_stiffness_N_m = 2.0 * g * (ip * ip / (gp * gp * gp) + im * im / (gm * gm * gm));
  lin.current_gain_N_A = 2.0 * g * (ip / (gp * gp) + im / (gm * gm));
  return lin;
}

AmbLinearization LinearizeAmb(const AmbOptions& amb) {
  ThrowUnlessValid(amb);
  const double g = amb.force_constant_N_m2_A2;
  const double ib = amb.bias_current_A;
  const double h = amb.gap_m;
  AmbLinearization lin;
  lin.force_N = 0.0;
  lin.position_stiffness_N_m = 4.0 * g * ib * ib / (h * h * h);  // Eq. 2.72
  lin.current_gain_N_A = 4.0 * g * ib / (h * h);                 // Eq. 2.72
  return lin;
}

double MaxForceAtBias(const AmbOptions& amb) {
  ThrowUnlessValid(amb);
  const double ib = amb.bias_current_A;
  return 4.0 * amb.force_constant_N_m2_A2 * ib * ib / (amb.gap_m * amb.gap_m);  // Eq. 7.1
}

double MaxControlCurrent(const AmbOptions& amb) {
  ThrowUnlessValid(amb);
  return std::min(amb.bias_current_A, amb.saturation_current_A - amb.bias_current_A);
}

Eigen::Matrix2d ControlAxisRotation(double control_axis_angle_rad) {
  DESIGN_THROW_UNLESS(std::isfinite(control_axis_angle_rad),
                      "ControlAxisRotation: the angle must be finite");
  const double c = std::cos(control_axis_angle_rad);
  const double s = std::sin(control_axis_angle_rad);
  Eigen::Matrix2d r;
  r << c, s, -s, c;
  return r;
}

}  // namespace design::control
