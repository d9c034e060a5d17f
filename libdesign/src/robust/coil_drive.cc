#include "design/robust/coil_drive.h"

#include <algorithm>
#include <cmath>

#include "design/core/error.h"
#include "design/robust/harmonic_response.h"

namespace design::robust {

CoilDriveLevels CoilDrive(const Eigen::VectorXd& current, int na, int nh, double speed_rad_s,
                          const std::vector<control::AmbOptions>& axis_ambs) {
  DESIGN_THROW_UNLESS(
      na >= 1 && nh >= 0 && current.size() == static_cast<Eigen::Index>(na) * (2 * nh + 1),
      "CoilDrive: the stacked current must have (2 n_h + 1) n_a entries");
  DESIGN_THROW_UNLESS(axis_ambs.size() == static_cast<std::size_t>(na),
                      "CoilDrive: one AMB per control axis is needed");
  DESIGN_THROW_UNLESS(std::isfinite(speed_rad_s) && speed_rad_s > 0,
                      "CoilDrive: the speed must be > 0");
  CoilDriveLevels out;
  out.peak_slew_rate_A_s.resize(na);
  out.peak_voltage_V.resize(na);
  out.peak_power_W.resize(na);
  out.limit_ratio.resize(na);
  const int samples = 64 * std::max(1, nh);
  for (int a = 0; a < na; ++a) {
    const control::AmbOptions& amb = axis_ambs[static_cast<std::size_t>(a)];
    const double L = control::CoilInductance(amb);  // validates amb
    const double R = amb.coil.resistance_ohm, bias = amb.bias_current_A;
    // i and di/dt at shaft phase φ = Ωt.
    auto current_at = [&](double phase) {
      double i = current(a);
      for (int k = 1; k <= nh; ++k) {
        i += current((2 * k - 1) * na + a) * std::sin(k * phase) +
             current(2 * k * na + a) * std::cos(k * phase);
      }
      return i;
    };
    auto rate_at = [&](double phase) {
      double r = 0.0;
      for (int k = 1; k <= nh; ++k) {
        r += k * speed_rad_s *
             (current((2 * k - 1) * na + a) * std::cos(k * phase) -
              current(2 * k * na + a) * std::sin(k * phase));
      }
      return r;
    };
    out.peak_slew_rate_A_s(a) = PeriodPeak([&](double p) { return std::abs(rate_at(p)); }, samples);
    out.peak_voltage_V(a) =
        R * bias +
        PeriodPeak([&](double p) { return std::abs(R * current_at(p) + L * rate_at(p)); }, samples);
    out.peak_power_W(a) = PeriodPeak(
        [&](double p) {
          const double i = current_at(p), r = rate_at(p);
          const double plus = (R * (bias + i) + L * r) * (bias + i);
          const double minus = (R * (bias - i) - L * r) * (bias - i);
          return std::max(std::abs(plus), std::abs(minus));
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
  return out;
}

}  // namespace design::robust
