#include "design/robust/coil_drive.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "design/core/error.h"
#include "design/robust/harmonic_response.h"

namespace design::robust {
namespace {

void CheckInputs(const Eigen::VectorXd& current, const Eigen::VectorXd& displacement, int na,
                 int nh, double speed_rad_s) {
  DESIGN_THROW_UNLESS(
      na >= 1 && nh >= 0 && current.size() == static_cast<Eigen::Index>(na) * (2 * nh + 1),
      "CoilDrive: the stacked current must have (2 n_h + 1) n_a entries");
  DESIGN_THROW_UNLESS(displacement.size() == current.size(),
                      "CoilDrive: the stacked coil-plane displacement must have as many entries "
                      "as the current");
  DESIGN_THROW_UNLESS(std::isfinite(speed_rad_s) && speed_rad_s > 0,
                      "CoilDrive: the speed must be > 0");
}

// The value and the time derivative of axis a's stacked harmonics `s` at phase φ = Ωt.
struct ValueAndRate {
  double value{0.0}, rate{0.0};
};
ValueAndRate At(const Eigen::VectorXd& s, int na, int nh, double omega, int a, double phase) {
  ValueAndRate out{s(a), 0.0};
  for (int k = 1; k <= nh; ++k) {
    const double sk = s((2 * k - 1) * na + a), ck = s(2 * k * na + a);
    const double sin_k = std::sin(k * phase), cos_k = std::cos(k * phase);
    out.value += sk * sin_k + ck * cos_k;
    out.rate += k * omega * (sk * cos_k - ck * sin_k);
  }
  return out;
}

// The coils of one axis, the AMB's data already checked: L, R, c, bias.
struct Coil {
  double L{0.0}, R{0.0}, c{0.0}, bias{0.0};
};
CoilInstant State(const Coil& coil, const ValueAndRate& i, const ValueAndRate& x) {
  CoilInstant out;
  out.current_plus_A = coil.bias + i.value;
  out.current_minus_A = coil.bias - i.value;
  out.current_rate_A_s = i.rate;
  const double emf = coil.L * i.rate + coil.c * x.rate;  // of coil "+"; coil "−" has −emf
  out.voltage_plus_V = coil.R * out.current_plus_A + emf;
  out.voltage_minus_V = coil.R * out.current_minus_A - emf;
  return out;
}

Coil CoilOf(const control::AmbOptions& amb) {
  return {control::CoilInductance(amb) /* validates amb */, amb.coil.resistance_ohm,
          CoilMotionalCoefficient(amb), amb.bias_current_A};
}

}  // namespace

double CoilMotionalCoefficient(const control::AmbOptions& amb) {
  std::string why;
  DESIGN_THROW_UNLESS(amb.IsValid(&why), "CoilDrive: AMB data: " + why);
  return 0.5 * control::LinearizeAmb(amb).current_gain_N_A;
}

CoilInstant CoilStateAt(const Eigen::VectorXd& current, const Eigen::VectorXd& displacement, int na,
                        int nh, double speed_rad_s, const control::AmbOptions& amb, int axis,
                        double phase_rad) {
  CheckInputs(current, displacement, na, nh, speed_rad_s);
  DESIGN_THROW_UNLESS(axis >= 0 && axis < na, "CoilStateAt: the axis is out of range");
  return State(CoilOf(amb), At(current, na, nh, speed_rad_s, axis, phase_rad),
               At(displacement, na, nh, speed_rad_s, axis, phase_rad));
}

CoilDriveLevels CoilDrive(const Eigen::VectorXd& current, const Eigen::VectorXd& displacement,
                          int na, int nh, double speed_rad_s,
                          const std::vector<control::AmbOptions>& axis_ambs) {
  CheckInputs(current, displacement, na, nh, speed_rad_s);
  DESIGN_THROW_UNLESS(axis_ambs.size() == static_cast<std::size_t>(na),
                      "CoilDrive: one AMB per control axis is needed");
  CoilDriveLevels out;
  out.peak_slew_rate_A_s.resize(na);
  out.peak_voltage_V.resize(na);
  out.peak_power_W.resize(na);
  out.limit_ratio.resize(na);
  out.peak_motional_voltage_V.resize(na);
  const int samples = 64 * std::max(1, nh);
  for (int a = 0; a < na; ++a) {
    const control::AmbOptions& amb = axis_ambs[static_cast<std::size_t>(a)];
    const Coil coil = CoilOf(amb);
    auto state_at = [&](double phase) {
      return State(coil, At(current, na, nh, speed_rad_s, a, phase),
                   At(displacement, na, nh, speed_rad_s, a, phase));
    };
    out.peak_slew_rate_A_s(a) = PeriodPeak(
        [&](double p) { return std::abs(At(current, na, nh, speed_rad_s, a, p).rate); }, samples);
    // max(|v+|, |v−|) = R i_bias + max |R i + L di/dt + c dx/dt| (see the header).
    out.peak_voltage_V(a) =
        coil.R * coil.bias +
        PeriodPeak(
            [&](double p) {
              const ValueAndRate i = At(current, na, nh, speed_rad_s, a, p);
              const ValueAndRate x = At(displacement, na, nh, speed_rad_s, a, p);
              return std::abs(coil.R * i.value + coil.L * i.rate + coil.c * x.rate);
            },
            samples);
    out.peak_power_W(a) = PeriodPeak(
        [&](double p) {
          const CoilInstant s = state_at(p);
          return std::max(std::abs(s.voltage_plus_V * s.current_plus_A),
                          std::abs(s.voltage_minus_V * s.current_minus_A));
        },
        samples);
    out.peak_motional_voltage_V(a) = PeriodPeak(
        [&](double p) {
          return std::abs(coil.c * At(displacement, na, nh, speed_rad_s, a, p).rate);
        },
        samples);
    out.limit_ratio(a) = std::max({out.peak_voltage_V(a) / amb.coil.supply_voltage_V,
                                   out.peak_slew_rate_A_s(a) / amb.coil.slew_rate_limit_A_s,
                                   out.peak_power_W(a) / amb.coil.control_power_limit_W});
  }
  out.overall_peak_slew_rate_A_s = out.peak_slew_rate_A_s.maxCoeff();
  out.overall_peak_voltage_V = out.peak_voltage_V.maxCoeff();
  out.overall_peak_power_W = out.peak_power_W.maxCoeff();
  out.overall_limit_ratio = out.limit_ratio.maxCoeff();
  out.overall_peak_motional_voltage_V = out.peak_motional_voltage_V.maxCoeff();
  return out;
}

}  // namespace design::robust
