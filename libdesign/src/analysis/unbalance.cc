#include "design/analysis/unbalance.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "design/core/error.h"
#include "synchronous_solve.h"

namespace design::analysis {

bool PeakOptions::IsValid(std::string* error) const {
  if (!(min_prominence >= 1.0)) {
    if (error) *error = "min_prominence must be >= 1";
    return false;
  }
  return true;
}

Eigen::VectorXcd UnbalanceForce(const model::RotorModel& model,
                                const std::vector<PointUnbalance>& unbalances, double speed_rad_s) {
  using model::Dof;
  const std::complex<double> i(0.0, 1.0);
  Eigen::VectorXcd f = Eigen::VectorXcd::Zero(model.num_dofs());
  for (std::size_t k = 0; k < unbalances.size(); ++k) {
    const PointUnbalance& u = unbalances[k];
    const int node = model.FindNode(u.at);
    DESIGN_THROW_UNLESS(model.nodes()[node].rotating,
                        "unbalances[" + std::to_string(k) + "] is not on a rotating segment");
    const std::complex<double> fv =
        u.magnitude_kg_m * speed_rad_s * speed_rad_s * std::exp(i * u.phase_rad);
    // Generalised force = B^T F with B the DOF rows (a tied DOF collects into its column).
    f += model.DofRow(node, Dof::kLateralY).transpose().cast<std::complex<double>>() * fv;
    f += model.DofRow(node, Dof::kLateralZ).transpose().cast<std::complex<double>>() * (-i * fv);
  }
  return f;
}

UnbalanceResponseResult UnbalanceResponse(const model::RotorModel& model,
                                          const std::vector<PointUnbalance>& unbalances,
                                          const std::vector<ResponseOutput>& outputs,
                                          const Eigen::VectorXd& speeds) {
  UnbalanceResponseResult r;
  r.speeds_rad_s = speeds;
  const int no = static_cast<int>(outputs.size());
  Eigen::MatrixXcd Out(no, model.num_dofs());
  for (int k = 0; k < no; ++k) {
    Out.row(k) = model.DofRow(outputs[k].at, outputs[k].dof).cast<std::complex<double>>();
  }
  r.amplitude.resize(no, speeds.size());
  for (int s = 0; s < speeds.size(); ++s) {
    const double w = speeds(s);
    Eigen::VectorXcd Q;
    if (!internal::SolveSynchronous(model, w, UnbalanceForce(model, unbalances, w), &Q,
                                    &r.message)) {
      return r;
    }
    r.amplitude.col(s) = Out * Q;
  }
  r.status = Status::kSuccess;
  r.message = std::to_string(no) + " outputs at " + std::to_string(speeds.size()) + " speeds";
  return r;
}

std::vector<ResponsePeak> FindResponsePeaks(const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                                            const PeakOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "PeakOptions." + error);
  DESIGN_THROW_UNLESS(x.size() == y.size(), "FindResponsePeaks: sizes differ");
  std::vector<ResponsePeak> peaks;
  const int n = static_cast<int>(x.size());
  for (int k = 1; k + 1 < n; ++k) {
    if (!(y(k) > y(k - 1) && y(k) >= y(k + 1))) continue;
    // Prominence against the minima on either side up to a higher sample.
    double left_min = y(k), right_min = y(k);
    for (int j = k - 1; j >= 0 && y(j) <= y(k); --j) left_min = std::min(left_min, y(j));
    for (int j = k + 1; j < n && y(j) <= y(k); ++j) right_min = std::min(right_min, y(j));
    if (y(k) < options.min_prominence * left_min && y(k) < options.min_prominence * right_min) {
      continue;
    }
    ResponsePeak p;
    // Parabola through the three samples around the maximum.
    const double x0 = x(k - 1), x1 = x(k), x2 = x(k + 1);
    const double y0 = y(k - 1), y1 = y(k), y2 = y(k + 1);
    const double d1 = (y1 - y0) / (x1 - x0), d2 = (y2 - y1) / (x2 - x1);
    const double a = (d2 - d1) / (x2 - x0);
    p.speed_rad_s = x1;
    p.amplitude = y1;
    if (a < 0) {
      const double b = d1 - a * (x0 + x1);
      const double xv = -b / (2 * a);
      if (xv > x0 && xv < x2) {
        p.speed_rad_s = xv;
        p.amplitude = y0 + d1 * (xv - x0) + a * (xv - x0) * (xv - x1);
      }
    }
    const double level = p.amplitude / std::sqrt(2.0);
    bool lower = false, upper = false;
    for (int j = k; j > 0; --j) {
      if (y(j - 1) <= level && y(j) > level) {
        p.lower_half_power_rad_s =
            x(j - 1) + (level - y(j - 1)) / (y(j) - y(j - 1)) * (x(j) - x(j - 1));
        lower = true;
        break;
      }
    }
    for (int j = k; j + 1 < n; ++j) {
      if (y(j + 1) <= level && y(j) > level) {
        p.upper_half_power_rad_s = x(j) + (y(j) - level) / (y(j) - y(j + 1)) * (x(j + 1) - x(j));
        upper = true;
        break;
      }
    }
    p.complete = lower && upper;
    if (p.complete) {
      p.amplification_factor =
          p.speed_rad_s / (p.upper_half_power_rad_s - p.lower_half_power_rad_s);
    }
    peaks.push_back(p);
  }
  return peaks;
}

double SeparationMarginPercent(double nc, double nmin, double nmax) {
  DESIGN_THROW_UNLESS(nc > 0 && nmax >= nmin, "SeparationMarginPercent: need N_c > 0, max >= min");
  DESIGN_THROW_UNLESS(nmin > 0, "SeparationMarginPercent: need a positive operating range");
  if (nc < nmin) return 100.0 * (nmin - nc) / nmin;
  if (nc > nmax) return 100.0 * (nc - nmax) / nmax;
  return -100.0 * std::min((nc - nmin) / nmin, (nmax - nc) / nmax);
}

}  // namespace design::analysis
