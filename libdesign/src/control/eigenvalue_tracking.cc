#include "design/control/eigenvalue_tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace design::control {

std::vector<std::vector<std::complex<double>>> TrackEigenvalueBranches(
    const std::vector<std::vector<std::complex<double>>>& samples, double max_relative_distance) {
  const std::complex<double> none(std::numeric_limits<double>::quiet_NaN(), 0.0);
  std::vector<std::vector<std::complex<double>>> branches;  // [branch][sample]
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const std::vector<std::complex<double>>& now = samples[s];
    struct Pair {
      double distance;
      std::size_t branch, mode;
    };
    std::vector<Pair> pairs;
    for (std::size_t b = 0; b < branches.size(); ++b) {
      const std::complex<double> last = branches[b][s - 1];
      if (std::isnan(last.real())) continue;
      for (std::size_t m = 0; m < now.size(); ++m) {
        const double dist = std::abs(now[m] - last) / std::max(std::abs(last), 1.0);
        if (dist < max_relative_distance) pairs.push_back({dist, b, m});
      }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
      return a.distance < b.distance ||
             (a.distance == b.distance &&
              (a.branch < b.branch || (a.branch == b.branch && a.mode < b.mode)));
    });
    std::vector<bool> taken_branch(branches.size(), false), taken_mode(now.size(), false);
    for (const Pair& q : pairs) {
      if (taken_branch[q.branch] || taken_mode[q.mode]) continue;
      taken_branch[q.branch] = taken_mode[q.mode] = true;
      branches[q.branch].push_back(now[q.mode]);
    }
    for (std::size_t b = 0; b < taken_branch.size(); ++b) {
      if (!taken_branch[b]) branches[b].push_back(none);
    }
    for (std::size_t m = 0; m < now.size(); ++m) {
      if (taken_mode[m]) continue;
      branches.emplace_back(s, none);
      branches.back().push_back(now[m]);
    }
  }
  return branches;
}

}  // namespace design::control
