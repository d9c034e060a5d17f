#include "design/analysis/campbell.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "design/core/error.h"

namespace design::analysis {

bool CampbellOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (num_branches < 1) return fail("num_branches must be >= 1");
  if (extra_candidates < 0) return fail("extra_candidates must be >= 0");
  for (int k : orders) {
    if (k < 1) return fail("orders must be >= 1");
  }
  std::string sub;
  if (!modes.IsValid(&sub)) {
    if (error) *error = "modes." + sub;
    return false;
  }
  return true;
}

double Mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  const double aa = a.squaredNorm(), bb = b.squaredNorm();
  if (aa == 0 || bb == 0) return 0.0;
  return std::norm(a.dot(b)) / (aa * bb);
}

CampbellResult CampbellDiagram(const model::RotorModel& model, const Eigen::VectorXd& speeds,
                               const CampbellOptions& options,
                               const parallel::Parallelism& parallelism) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "CampbellOptions." + error);
  DESIGN_THROW_UNLESS(parallelism.IsValid(&error), "Parallelism." + error);
  DESIGN_THROW_UNLESS(speeds.size() >= 2, "CampbellDiagram: need at least two speeds");
  for (int k = 1; k < speeds.size(); ++k) {
    DESIGN_THROW_UNLESS(speeds(k) > speeds(k - 1),
                        "CampbellDiagram: speeds_rad_s must be strictly increasing");
  }
  CampbellResult r;
  r.speeds_rad_s = speeds;
  const int ns = static_cast<int>(speeds.size());
  DampedModesOptions mo = options.modes;
  mo.max_modes = options.num_branches + options.extra_candidates;

  // The solves first, one slot per speed (the only state a solve writes), in parallel: a
  // DampedModes call owns its matrices, and the model is immutable. Tracking needs the
  // previous speed's branches, so it runs after, in speed order, exactly as a sequential loop.
  std::vector<DampedModesResult> solved(static_cast<std::size_t>(ns));
  parallel::ParallelForIndex(parallelism, solved.size(), [&](std::size_t s, int) {
    solved[s] = DampedModes(model, speeds(static_cast<Eigen::Index>(s)), mo);
  });

  std::vector<Eigen::VectorXcd> previous;  // eigenvector of each branch at the previous speed
  int nb = 0;
  double worst_mac = 1.0;
  for (int s = 0; s < ns; ++s) {
    const DampedModesResult& dm = solved[static_cast<std::size_t>(s)];
    if (dm.status != Status::kSuccess) {
      r.message = "at speed " + std::to_string(speeds(s)) + " rad/s: " + dm.message;
      return r;
    }
    const int nc = static_cast<int>(dm.modes.size());
    std::vector<int> pick;
    std::vector<double> mac_of;
    if (s == 0) {
      nb = std::min(options.num_branches, nc);
      r.branches.resize(nb);
      for (auto& b : r.branches) {
        b.frequency_rad_s.resize(ns);
        b.damping_ratio.resize(ns);
        b.log_decrement.resize(ns);
        b.forward_index.resize(ns);
        b.min_mac.resize(ns);
        b.whirl.resize(ns);
      }
      for (int b = 0; b < nb; ++b) {
        pick.push_back(b);
        mac_of.push_back(1.0);
      }
    } else {
      // Greedy assignment on the MAC table: repeatedly take the largest remaining entry.
      Eigen::MatrixXd mac(nb, nc);
      for (int b = 0; b < nb; ++b) {
        for (int c = 0; c < nc; ++c) mac(b, c) = Mac(previous[b], dm.modes[c].shape);
      }
      pick.assign(nb, -1);
      mac_of.assign(nb, 0.0);
      std::vector<bool> used(nc, false);
      for (int k = 0; k < std::min(nb, nc); ++k) {
        int bb = -1, cc = -1;
        double best = -1;
        for (int b = 0; b < nb; ++b) {
          if (pick[b] >= 0) continue;
          for (int c = 0; c < nc; ++c) {
            if (!used[c] && mac(b, c) > best) {
              best = mac(b, c);
              bb = b;
              cc = c;
            }
          }
        }
        pick[bb] = cc;
        mac_of[bb] = best;
        used[cc] = true;
      }
    }
    previous.resize(nb);
    for (int b = 0; b < nb; ++b) {
      CampbellBranch& br = r.branches[b];
      if (pick[b] < 0) {  // fewer candidates than branches: keep the previous values
        br.frequency_rad_s(s) = s > 0 ? br.frequency_rad_s(s - 1) : 0.0;
        br.damping_ratio(s) = s > 0 ? br.damping_ratio(s - 1) : 0.0;
        br.log_decrement(s) = s > 0 ? br.log_decrement(s - 1) : 0.0;
        br.forward_index(s) = s > 0 ? br.forward_index(s - 1) : 0.0;
        br.whirl[s] = s > 0 ? br.whirl[s - 1] : Whirl::kNotLateral;
        br.min_mac(s) = 0.0;
        continue;
      }
      const DampedMode& m = dm.modes[pick[b]];
      br.frequency_rad_s(s) = m.frequency_rad_s;
      br.damping_ratio(s) = m.damping_ratio;
      br.log_decrement(s) = m.log_decrement;
      br.forward_index(s) = m.forward_index;
      br.whirl[s] = m.whirl;
      br.min_mac(s) = mac_of[b];
      worst_mac = std::min(worst_mac, mac_of[b]);
      previous[b] = m.shape;
    }
  }

  // Order-line crossings.
  for (int b = 0; b < nb; ++b) {
    const CampbellBranch& br = r.branches[b];
    for (int k : options.orders) {
      for (int s = 0; s + 1 < ns; ++s) {
        const double g0 = br.frequency_rad_s(s) - k * speeds(s);
        const double g1 = br.frequency_rad_s(s + 1) - k * speeds(s + 1);
        if (!((g0 > 0 && g1 <= 0) || (g0 < 0 && g1 >= 0)) || g0 == g1) continue;
        const double t = g0 / (g0 - g1);
        CriticalSpeed c;
        c.branch = b;
        c.order = k;
        c.speed_rad_s = speeds(s) + t * (speeds(s + 1) - speeds(s));
        c.frequency_rad_s = k * c.speed_rad_s;
        c.whirl = t < 0.5 ? br.whirl[s] : br.whirl[s + 1];
        c.damping_ratio = br.damping_ratio(s) + t * (br.damping_ratio(s + 1) - br.damping_ratio(s));
        r.critical_speeds.push_back(c);
      }
    }
  }
  std::sort(
      r.critical_speeds.begin(), r.critical_speeds.end(),
      [](const CriticalSpeed& a, const CriticalSpeed& b) { return a.speed_rad_s < b.speed_rad_s; });
  r.status = Status::kSuccess;
  std::ostringstream os;
  os << nb << " branches over " << ns << " speeds, " << r.critical_speeds.size()
     << " order-line crossings, worst tracking MAC " << worst_mac;
  if (worst_mac < 0.5) os << " (poor tracking: refine the speed grid)";
  r.message = os.str();
  return r;
}

}  // namespace design::analysis
