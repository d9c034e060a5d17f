#include "design/control/frequency_placement.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::control {
namespace {
constexpr double kTwoPi = 2 * units::kPi;
}  // namespace

bool FrequencyPlacementOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(operating_speed_rad_s > 0 && std::isfinite(operating_speed_rad_s))) {
    return fail("operating_speed_rad_s must be > 0 and finite");
  }
  if (!(band_fraction >= 0 && band_fraction < 1)) return fail("band_fraction must be in [0, 1)");
  if (band_points < 1) return fail("band_points must be >= 1");
  if (orders.empty()) return fail("orders must hold at least one order");
  for (std::size_t i = 0; i < orders.size(); ++i) {
    if (orders[i] < 1) return fail("orders[" + std::to_string(i) + "] must be >= 1");
  }
  if (!(max_frequency_hz >= 0 && std::isfinite(max_frequency_hz))) {
    return fail("max_frequency_hz must be >= 0 and finite");
  }
  if (!(max_damping_ratio >= 0 && max_damping_ratio <= 1)) {
    return fail("max_damping_ratio must be in [0, 1]");
  }
  return true;
}

std::vector<double> BandSpeeds(const FrequencyPlacementOptions& o) {
  std::string error;
  DESIGN_THROW_UNLESS(o.IsValid(&error), "FrequencyPlacementOptions." + error);
  if (o.band_points == 1 || o.band_fraction == 0) return {o.operating_speed_rad_s};
  std::vector<double> s(o.band_points);
  const double lo = o.operating_speed_rad_s * (1 - o.band_fraction);
  const double hi = o.operating_speed_rad_s * (1 + o.band_fraction);
  for (int i = 0; i < o.band_points; ++i) s[i] = lo + (hi - lo) * i / (o.band_points - 1.0);
  return s;
}

FrequencyPlacementResult FrequencyPlacement(const std::vector<double>& speeds,
                                            const std::vector<std::vector<ClosedLoopMode>>& modes,
                                            const FrequencyPlacementOptions& o) {
  const std::vector<double> band = BandSpeeds(o);  // validates o
  DESIGN_THROW_UNLESS(speeds.size() == band.size() && modes.size() == band.size(),
                      "FrequencyPlacement: need the modes at the " + std::to_string(band.size()) +
                          " band speeds of BandSpeeds(options)");
  FrequencyPlacementResult r;
  r.speeds_rad_s = speeds;
  const int max_order = *std::max_element(o.orders.begin(), o.orders.end());
  r.max_frequency_hz =
      o.max_frequency_hz > 0 ? o.max_frequency_hz : (max_order + 1) * speeds.back() / kTwoPi;
  // Qualifying modes per sample, sorted by damped frequency.
  std::vector<std::vector<ClosedLoopMode>> q(speeds.size());
  for (std::size_t s = 0; s < speeds.size(); ++s) {
    for (const ClosedLoopMode& m : modes[s]) {
      if (m.frequency_hz > 0 && m.frequency_hz <= r.max_frequency_hz &&
          m.damping_ratio <= o.max_damping_ratio) {
        q[s].push_back(m);
      }
    }
    std::sort(q[s].begin(), q[s].end(), [](const ClosedLoopMode& a, const ClosedLoopMode& b) {
      return a.frequency_hz < b.frequency_hz;
    });
  }
  r.modes_considered = static_cast<int>(q[speeds.size() / 2].size());
  r.min_separation = HUGE_VAL;
  auto consider = [&](const OrderSeparation& c) {
    if (c.separation < r.min_separation) {
      r.min_separation = c.separation;
      r.worst = c;
    }
  };
  for (int k : o.orders) {
    for (std::size_t s = 0; s < speeds.size(); ++s) {
      const double f_run = k * speeds[s] / kTwoPi;
      for (std::size_t i = 0; i < q[s].size(); ++i) {
        const ClosedLoopMode& m = q[s][i];
        consider({k, speeds[s], m.frequency_hz, m.damping_ratio,
                  std::abs(m.frequency_hz - f_run) / m.frequency_hz, false});
        // A sign change of f_mode − k f_run between this sample and the next (same rank).
        if (s + 1 < speeds.size() && q[s + 1].size() == q[s].size()) {
          const double d0 = m.frequency_hz - f_run;
          const double d1 = q[s + 1][i].frequency_hz - k * speeds[s + 1] / kTwoPi;
          if ((d0 > 0) != (d1 > 0)) {
            consider(
                {k, 0.5 * (speeds[s] + speeds[s + 1]), m.frequency_hz, m.damping_ratio, 0.0, true});
          }
        }
      }
    }
  }
  std::ostringstream msg;
  if (std::isinf(r.min_separation)) {
    msg << "no mode with damping ratio <= " << o.max_damping_ratio << " below "
        << r.max_frequency_hz << " Hz";
  } else {
    msg << "smallest separation " << r.min_separation << " (mode " << r.worst.mode_frequency_hz
        << " Hz, zeta " << r.worst.damping_ratio << ", order " << r.worst.order << " at "
        << r.worst.speed_rad_s << " rad/s" << (r.worst.crossing ? ", crossing in the band" : "")
        << ")";
  }
  r.message = msg.str();
  return r;
}

FrequencyPlacementResult EvaluateFrequencyPlacement(const PlantAtSpeed& plant,
                                                    const AmbFeedback& feedback,
                                                    const FrequencyPlacementOptions& options) {
  DESIGN_THROW_UNLESS(static_cast<bool>(plant),
                      "EvaluateFrequencyPlacement: plant must be callable");
  const std::vector<double> band = BandSpeeds(options);
  std::vector<std::vector<ClosedLoopMode>> modes;
  modes.reserve(band.size());
  for (double w : band) modes.push_back(ClosedLoopModes(AssembleClosedLoop(plant(w), feedback)));
  return FrequencyPlacement(band, modes, options);
}

}  // namespace design::control
