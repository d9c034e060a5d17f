#include "design/coupling/ncv_periodic_terms.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/coupling/dual.h"

namespace design::coupling {
namespace {

// Directions per dual number. Coordinates are differentiated in chunks of kChunk (as Ceres
// does with its Jets): one nested pass per pair of chunks (I ≤ J) yields H's block (I, J).
constexpr int kChunk = 8;
using D1 = Dual<double, kChunk>;
using D2 = Dual<D1, kChunk>;

int NumChunks(int n) { return (n + kChunk - 1) / kChunk; }

// Gradient only (first-order duals), used by the static-windup iteration.
Eigen::VectorXd KinematicGradient(const NcvChain& chain, const std::vector<Mat3<double>>& frames,
                                  double theta, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  Eigen::VectorXd g(n);
  for (int chunk = 0; chunk < NumChunks(n); ++chunk) {
    std::vector<D1> x(static_cast<std::size_t>(n));
    for (int c = 0; c < n; ++c) {
      x[static_cast<std::size_t>(c)] = D1(q[c]);
      if (c / kChunk == chunk) x[static_cast<std::size_t>(c)].v[c % kChunk] = 1.0;
    }
    const D1 y = LoadAngleDeviation(chain, frames, D1(theta), x);
    for (int c = chunk * kChunk; c < std::min(n, (chunk + 1) * kChunk); ++c) {
      g[c] = y.v[c % kChunk];
    }
  }
  return g;
}

// Channels of one kinematic sample: [f; g; vec(H)] (column-major vec).
int NumChannels(int n) { return 1 + n + n * n; }

Eigen::MatrixXd SampleKinematics(const NcvChain& chain, const Eigen::VectorXd& q, int m) {
  const int n = static_cast<int>(q.size());
  Eigen::MatrixXd x(NumChannels(n), m);
  for (int j = 0; j < m; ++j) {
    const double theta = units::kPi * j / m;
    const KinematicDerivatives d = ComputeKinematicDerivatives(chain, theta, q);
    x(0, j) = d.deviation;
    x.col(j).segment(1, n) = d.gradient;
    x.col(j).segment(1 + n, n * n) = Eigen::Map<const Eigen::VectorXd>(d.hessian.data(), n * n);
  }
  return x;
}

// Samples on the grid of 2M points reusing the M samples `coarse` at the even points.
Eigen::MatrixXd RefineSamples(const NcvChain& chain, const Eigen::VectorXd& q,
                              const Eigen::MatrixXd& coarse) {
  const int n = static_cast<int>(q.size());
  const int m = static_cast<int>(coarse.cols());
  Eigen::MatrixXd x(coarse.rows(), 2 * m);
  for (int j = 0; j < m; ++j) {
    x.col(2 * j) = coarse.col(j);
    const double theta = units::kPi * (2 * j + 1) / (2 * m);
    const KinematicDerivatives d = ComputeKinematicDerivatives(chain, theta, q);
    x(0, 2 * j + 1) = d.deviation;
    x.col(2 * j + 1).segment(1, n) = d.gradient;
    x.col(2 * j + 1).segment(1 + n, n * n) =
        Eigen::Map<const Eigen::VectorXd>(d.hessian.data(), n * n);
  }
  return x;
}

// Row ranges of the three groups f, g, H; each is judged against its own largest coefficient.
struct Group {
  int begin;
  int size;
};
std::vector<Group> Groups(int n) { return {{0, 1}, {1, n}, {1 + n, n * n}}; }

// The reference a group's coefficients are judged against: its largest coefficient, but not
// less than `floor` = absolute / relative tolerance (NcvFourierOptions::absolute_tolerance), so
// that a tiny series (f = O(β²) at a tiny bend) is not judged by its own round-off.
double GroupScale(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Group& g,
                  double floor) {
  return std::max({a.middleRows(g.begin, g.size).cwiseAbs().maxCoeff(),
                   b.middleRows(g.begin, g.size).cwiseAbs().maxCoeff(), floor});
}

// Largest |coefficient| / group reference over harmonics k ∈ [k0, k1] (inclusive), all groups.
double RelativeMax(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int n, int k0, int k1,
                   double floor) {
  double worst = 0.0;
  if (k1 < k0) return 0.0;
  for (const Group& g : Groups(n)) {
    const double scale = GroupScale(a, b, g, floor);
    if (scale == 0.0) continue;
    const double m = std::max(a.block(g.begin, k0, g.size, k1 - k0 + 1).cwiseAbs().maxCoeff(),
                              b.block(g.begin, k0, g.size, k1 - k0 + 1).cwiseAbs().maxCoeff());
    worst = std::max(worst, m / scale);
  }
  return worst;
}

// Highest harmonic with a coefficient above tolerance × its group's scale.
int LastSignificantHarmonic(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int n,
                            double tolerance, double floor) {
  const int kmax = static_cast<int>(a.cols()) - 1;
  for (int k = kmax; k >= 1; --k) {
    if (RelativeMax(a, b, n, k, k, floor) > tolerance) return k;
  }
  return 0;
}

// A PeriodicMatrix (rows × cols) from vec'd coefficient rows [begin, begin + rows·cols).
PeriodicMatrix ToPeriodic(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int begin, int rows,
                          int cols, int kmax) {
  PeriodicMatrix p(rows, cols, kmax);
  for (int k = 0; k <= kmax; ++k) {
    const Eigen::VectorXd ca = a.col(k).segment(begin, rows * cols);
    const Eigen::VectorXd cb = b.col(k).segment(begin, rows * cols);
    p.mutable_cos(k) = Eigen::Map<const Eigen::MatrixXd>(ca.data(), rows, cols);
    p.mutable_sin(k) = Eigen::Map<const Eigen::MatrixXd>(cb.data(), rows, cols);
  }
  return p;
}

// Transforms per-sample values (channels × M) into a series with harmonics ≤ kmax, trimmed
// relative to its own size and chopped below tolerance × its natural scale (round-off of a
// term that vanishes, e.g. g_θθ of a constant g, must not survive as spurious harmonics).
PeriodicMatrix SeriesFromSamples(const Eigen::MatrixXd& samples, int rows, int cols, int kmax,
                                 double tolerance, double natural_scale) {
  Eigen::MatrixXd a, b;
  RealDft(samples, kmax, &a, &b);
  PeriodicMatrix p = ToPeriodic(a, b, 0, rows, cols, kmax);
  p.Chop(tolerance * natural_scale);
  p.Trim(tolerance);
  return p;
}

}  // namespace

KinematicDerivatives ComputeKinematicDerivatives(const NcvChain& chain, double input_angle_rad,
                                                 const Eigen::VectorXd& coordinates) {
  std::string error;
  DESIGN_THROW_UNLESS(chain.IsValid(&error), error);
  const int n = chain.num_coordinates();
  DESIGN_THROW_UNLESS(coordinates.size() == n,
                      "ComputeKinematicDerivatives: coordinates must have 5N + 1 entries");
  const std::vector<Mat3<double>> frames = StaticShaftFrames(chain);
  KinematicDerivatives out;
  out.gradient.setZero(n);
  out.hessian.setZero(n, n);
  const int chunks = NumChunks(n);
  for (int ci = 0; ci < chunks; ++ci) {
    for (int cj = ci; cj < chunks; ++cj) {
      std::vector<D2> x(static_cast<std::size_t>(n));
      for (int c = 0; c < n; ++c) {
        D2& xc = x[static_cast<std::size_t>(c)];
        xc = D2(D1(coordinates[c]));
        if (c / kChunk == ci) xc.a.v[c % kChunk] = 1.0;  // inner direction
        if (c / kChunk == cj) xc.v[c % kChunk].a = 1.0;  // outer direction
      }
      const D2 y = LoadAngleDeviation(chain, frames, D2(D1(input_angle_rad)), x);
      out.deviation = y.a.a;
      for (int i = ci * kChunk; i < std::min(n, (ci + 1) * kChunk); ++i) {
        out.gradient[i] = y.a.v[i % kChunk];
        for (int j = cj * kChunk; j < std::min(n, (cj + 1) * kChunk); ++j) {
          const double h = y.v[j % kChunk].v[i % kChunk];
          out.hessian(i, j) = h;
          out.hessian(j, i) = h;
        }
      }
    }
  }
  return out;
}

bool NcvOperatingPoint::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!std::isfinite(shaft_speed_rad_s) || shaft_speed_rad_s < 0.0) {
    return fail("NcvOperatingPoint.shaft_speed_rad_s: must be finite and >= 0");
  }
  if (!std::isfinite(load_inertia_kg_m2) || load_inertia_kg_m2 < 0.0) {
    return fail("NcvOperatingPoint.load_inertia_kg_m2: must be finite and >= 0");
  }
  if (!std::isfinite(load_torque_N_m)) {
    return fail("NcvOperatingPoint.load_torque_N_m: must be finite");
  }
  if (!std::isfinite(load_torque_speed_slope_N_m_s)) {
    return fail("NcvOperatingPoint.load_torque_speed_slope_N_m_s: must be finite");
  }
  if (!equilibrium.allFinite()) return fail("NcvOperatingPoint.equilibrium: must be finite");
  return true;
}

bool NcvFourierOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(relative_tolerance > 0.0 && relative_tolerance <= 1e-2)) {
    return fail("NcvFourierOptions.relative_tolerance: must lie in (0, 1e-2]");
  }
  const bool power_of_two = min_samples >= 8 && (min_samples & (min_samples - 1)) == 0;
  if (!power_of_two) return fail("NcvFourierOptions.min_samples: must be a power of two >= 8");
  if (!(std::isfinite(absolute_tolerance) && absolute_tolerance >= 0.0)) {
    return fail("NcvFourierOptions.absolute_tolerance: must be finite and >= 0");
  }
  if (max_samples < min_samples) {
    return fail("NcvFourierOptions.max_samples: must be >= min_samples");
  }
  return true;
}

NcvKinematicSeries ComputeNcvKinematicSeries(const NcvChain& chain,
                                             const Eigen::VectorXd& equilibrium,
                                             const NcvFourierOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(chain.IsValid(&error), error);
  DESIGN_THROW_UNLESS(options.IsValid(&error), error);
  const int n = chain.num_coordinates();
  DESIGN_THROW_UNLESS(equilibrium.size() == 0 || equilibrium.size() == n,
                      "NcvOperatingPoint.equilibrium: must be empty or have 5N + 1 entries");
  DESIGN_THROW_UNLESS(equilibrium.allFinite(), "NcvOperatingPoint.equilibrium: must be finite");
  NcvKinematicSeries out;
  out.equilibrium = equilibrium.size() == n ? equilibrium : Eigen::VectorXd::Zero(n);
  const double tol = options.relative_tolerance;
  const double floor = options.absolute_tolerance / tol;  // smallest reference of a group

  // 1. Sample count from the size of the tail: double M until harmonics M/4 … M/2 are tail.
  int m = options.min_samples;
  Eigen::MatrixXd x = SampleKinematics(chain, out.equilibrium, m);
  Eigen::MatrixXd a, b;
  RealDft(x, m / 2, &a, &b);
  double tail = RelativeMax(a, b, n, m / 4, m / 2, floor);
  while (tail > tol && 2 * m <= options.max_samples) {
    x = RefineSamples(chain, out.equilibrium, x);
    m *= 2;
    RealDft(x, m / 2, &a, &b);
    tail = RelativeMax(a, b, n, m / 4, m / 2, floor);
  }
  out.status = tail <= tol ? NcvTermsStatus::kConverged : NcvTermsStatus::kTailAboveTolerance;

  // 2. Aliasing check: resample at 2M and compare the harmonics up to M/4; the finer samples
  //    are then used for everything.
  if (out.status == NcvTermsStatus::kConverged) {
    const Eigen::MatrixXd x2 = RefineSamples(chain, out.equilibrium, x);
    Eigen::MatrixXd a2, b2;
    RealDft(x2, m, &a2, &b2);
    const int kcheck = m / 4;
    const Eigen::MatrixXd da = a2.leftCols(kcheck + 1) - a.leftCols(kcheck + 1);
    const Eigen::MatrixXd db = b2.leftCols(kcheck + 1) - b.leftCols(kcheck + 1);
    double worst = 0.0;  // relative to the group references of the fine spectrum
    for (const Group& g : Groups(n)) {
      const double scale = GroupScale(a2, b2, g, floor);
      if (scale == 0.0) continue;
      worst = std::max(worst, std::max(da.middleRows(g.begin, g.size).cwiseAbs().maxCoeff(),
                                       db.middleRows(g.begin, g.size).cwiseAbs().maxCoeff()) /
                                  scale);
    }
    out.aliasing_error = worst;
    m *= 2;
    a = a2;
    b = b2;
  }
  // 3. K harmonics, kept below M/4 so that products (up to 2K) are exact on the M-grid.
  const int k_kin = std::min(LastSignificantHarmonic(a, b, n, tol, floor), m / 4 - 1);
  out.num_samples = m;
  out.kinematic_harmonics = k_kin;
  out.tail = RelativeMax(a, b, n, k_kin + 1, static_cast<int>(a.cols()) - 1, floor);
  out.deviation = ToPeriodic(a, b, 0, 1, 1, k_kin);
  out.gradient = ToPeriodic(a, b, 1, n, 1, k_kin);
  out.hessian = ToPeriodic(a, b, 1 + n, n, n, k_kin);
  std::ostringstream msg;
  msg << (out.status == NcvTermsStatus::kConverged ? "converged" : "tail above tolerance")
      << ": M = " << m << " samples per period, K = " << k_kin << " harmonics for f, g, H (tail "
      << out.tail << ", aliasing " << out.aliasing_error << ")";
  out.message = msg.str();
  return out;
}

NcvPeriodicTerms AssembleNcvPeriodicTerms(const NcvKinematicSeries& series,
                                          const NcvOperatingPoint& operating_point,
                                          const NcvFourierOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(operating_point.IsValid(&error), error);
  DESIGN_THROW_UNLESS(options.IsValid(&error), error);
  const int n = series.gradient.rows();
  DESIGN_THROW_UNLESS(n > 0 && series.num_samples >= 4 * series.kinematic_harmonics + 4,
                      "AssembleNcvPeriodicTerms: series must come from ComputeNcvKinematicSeries");
  DESIGN_THROW_UNLESS(
      operating_point.equilibrium.size() == 0 || operating_point.equilibrium == series.equilibrium,
      "NcvOperatingPoint.equilibrium: must be empty or equal the equilibrium "
      "the kinematic series was computed at");
  const double tol = options.relative_tolerance;
  const int m = series.num_samples;
  const int k_kin = series.kinematic_harmonics;
  const int nn = n * n;

  NcvPeriodicTerms out;
  out.status = series.status;
  out.message = series.message;
  out.num_samples = m;
  out.kinematic_harmonics = k_kin;
  out.tail = series.tail;
  out.aliasing_error = series.aliasing_error;
  out.deviation = series.deviation;
  out.gradient = series.gradient;
  out.hessian = series.hessian;

  // Grid values of a series and of its θ-derivatives (differentiated in Fourier space).
  auto on_grid = [m, k_kin](const PeriodicMatrix& p, int order) {
    const int rows = p.rows() * p.cols();
    Eigen::MatrixXd ca(rows, k_kin + 1), cb(rows, k_kin + 1);
    for (int k = 0; k <= k_kin; ++k) {
      ca.col(k) = Eigen::Map<const Eigen::VectorXd>(p.cos(k).data(), rows);
      cb.col(k) = Eigen::Map<const Eigen::VectorXd>(p.sin(k).data(), rows);
    }
    DifferentiateSpectrum(order, &ca, &cb);
    return InverseRealDft(ca, cb, m);
  };
  const Eigen::MatrixXd f_t = on_grid(series.deviation, 1);
  const Eigen::MatrixXd f_tt = on_grid(series.deviation, 2);
  const Eigen::MatrixXd g_0 = on_grid(series.gradient, 0);
  const Eigen::MatrixXd g_t = on_grid(series.gradient, 1);
  const Eigen::MatrixXd g_tt = on_grid(series.gradient, 2);
  const Eigen::MatrixXd h_0 = on_grid(series.hessian, 0);

  // Products sample by sample (so their harmonics, up to 2K, are right), then transformed.
  const double jl = operating_point.load_inertia_kg_m2;
  const double w0 = operating_point.shaft_speed_rad_s;
  const double t0 = operating_point.load_torque_N_m;
  const double tp = operating_point.load_torque_speed_slope_N_m_s;
  Eigen::MatrixXd s_m(nn, m), s_c(nn, m), s_k(nn, m), s_ct(nn, m), s_kg(nn, m);
  Eigen::MatrixXd s_fd(n, m), s_fg(n, m);
  for (int j = 0; j < m; ++j) {
    const Eigen::VectorXd g = g_0.col(j);
    const Eigen::VectorXd h_vec = h_0.col(j);
    const Eigen::MatrixXd hj = Eigen::Map<const Eigen::MatrixXd>(h_vec.data(), n, n);
    const Eigen::VectorXd gt = g_t.col(j);
    const Eigen::VectorXd gtt = g_tt.col(j);
    const double ftt = f_tt(0, j);
    const double torque = t0 + tp * w0 * f_t(0, j);  // T̄(θ) on the nominal load speed
    const Eigen::MatrixXd ggT = g * g.transpose();
    const Eigen::MatrixXd ggtT = g * gt.transpose();
    auto put = [j](Eigen::MatrixXd* s, const Eigen::MatrixXd& v) {
      s->col(j) = Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
    };
    put(&s_m, jl * ggT);
    put(&s_c, 2.0 * jl * w0 * ggtT);
    put(&s_k, jl * w0 * w0 * (ftt * hj + g * gtt.transpose()));
    put(&s_ct, tp * ggT);
    put(&s_kg, torque * hj + tp * w0 * ggtT);
    s_fd.col(j) = -jl * w0 * w0 * ftt * g;
    s_fg.col(j) = -torque * g;
  }
  const int k_prod = std::min(2 * k_kin, m / 2 - 1);
  // Natural scales: the factors' sizes times the coefficients in front of each term.
  const double g_max = g_0.cwiseAbs().maxCoeff();
  const double h_max = h_0.cwiseAbs().maxCoeff();
  const double quad = std::max(g_max * g_max, h_max);
  const double torque_scale = std::abs(t0) + std::abs(tp) * w0;
  out.inertia_mass = SeriesFromSamples(s_m, n, n, k_prod, tol, jl * quad);
  out.inertia_damping = SeriesFromSamples(s_c, n, n, k_prod, tol, 2.0 * jl * w0 * quad);
  out.inertia_stiffness = SeriesFromSamples(s_k, n, n, k_prod, tol, jl * w0 * w0 * quad);
  out.inertia_forcing = SeriesFromSamples(s_fd, n, 1, k_prod, tol, jl * w0 * w0 * g_max);
  out.torque_damping = SeriesFromSamples(s_ct, n, n, k_prod, tol, std::abs(tp) * quad);
  out.torque_stiffness = SeriesFromSamples(s_kg, n, n, k_prod, tol, torque_scale * quad);
  out.torque_forcing = SeriesFromSamples(s_fg, n, 1, k_prod, tol, torque_scale * g_max);
  return out;
}

NcvPeriodicTerms ComputeNcvPeriodicTerms(const NcvChain& chain,
                                         const NcvOperatingPoint& operating_point,
                                         const NcvFourierOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(operating_point.IsValid(&error), error);
  return AssembleNcvPeriodicTerms(
      ComputeNcvKinematicSeries(chain, operating_point.equilibrium, options), operating_point,
      options);
}

NcvPeriodicTerms ToModelCoordinates(const NcvPeriodicTerms& terms,
                                    const Eigen::MatrixXd& coupling_from_model) {
  const Eigen::MatrixXd& s = coupling_from_model;
  DESIGN_THROW_UNLESS(s.rows() == terms.gradient.rows(),
                      "ToModelCoordinates: coupling_from_model must have 5N + 1 rows");
  const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
  NcvPeriodicTerms out = terms;
  out.gradient = terms.gradient.Congruence(s, one);
  out.hessian = terms.hessian.Congruence(s, s);
  out.inertia_mass = terms.inertia_mass.Congruence(s, s);
  out.inertia_damping = terms.inertia_damping.Congruence(s, s);
  out.inertia_stiffness = terms.inertia_stiffness.Congruence(s, s);
  out.inertia_forcing = terms.inertia_forcing.Congruence(s, one);
  out.torque_damping = terms.torque_damping.Congruence(s, s);
  out.torque_stiffness = terms.torque_stiffness.Congruence(s, s);
  out.torque_forcing = terms.torque_forcing.Congruence(s, one);
  return out;
}

Eigen::VectorXd StaticWindup(const NcvChain& chain,
                             const std::vector<double>& torsional_stiffness_N_m_rad,
                             double load_torque_N_m, const Eigen::VectorXd& static_slopes) {
  std::string error;
  DESIGN_THROW_UNLESS(chain.IsValid(&error), error);
  const int n = chain.num_coordinates();
  const int shafts = chain.num_shafts();
  DESIGN_THROW_UNLESS(static_cast<int>(torsional_stiffness_N_m_rad.size()) == shafts,
                      "StaticWindup: torsional_stiffness_N_m_rad needs one entry per shaft (N+1)");
  for (double k : torsional_stiffness_N_m_rad) {
    DESIGN_THROW_UNLESS(k > 0.0, "StaticWindup: torsional stiffness must be > 0 (inf = rigid)");
  }
  DESIGN_THROW_UNLESS(std::isfinite(load_torque_N_m), "StaticWindup: load torque must be finite");
  DESIGN_THROW_UNLESS(static_slopes.size() == 0 || static_slopes.size() == n,
                      "StaticWindup: static_slopes must be empty or have 5N + 1 entries");
  Eigen::VectorXd q = static_slopes.size() == n ? static_slopes : Eigen::VectorXd::Zero(n);
  for (int s = 0; s < shafts; ++s) q[TwistIndex(s)] = 0.0;
  const std::vector<Mat3<double>> frames = StaticShaftFrames(chain);

  // Mean of g over one period by the trapezoidal rule, which converges geometrically for
  // this analytic periodic integrand; M = 64 is far beyond the harmonic tail of any bend the
  // chain accepts below ~60°, and the fixed point converges in a few steps (g depends weakly
  // on the twists).
  constexpr int kSamples = 64;
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::VectorXd mean_g = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < kSamples; ++j) {
      mean_g += KinematicGradient(chain, frames, units::kPi * j / kSamples, q);
    }
    mean_g /= kSamples;
    double change = 0.0;
    for (int s = 0; s < shafts; ++s) {
      const double k = torsional_stiffness_N_m_rad[static_cast<std::size_t>(s)];
      // Equilibrium of the twist with the load torque's generalised force −T0 ∂φ_L/∂τ (the
      // same −T_L g as F_Γ): k τ = −T0 ⟨∂φ_L/∂τ⟩, so a resisting load makes the output lag.
      const double tau = std::isinf(k) ? 0.0 : -load_torque_N_m * mean_g[TwistIndex(s)] / k;
      change = std::max(change, std::abs(tau - q[TwistIndex(s)]));
      q[TwistIndex(s)] = tau;
    }
    if (change <= 1e-15) break;
  }
  return q;
}

}  // namespace design::coupling
