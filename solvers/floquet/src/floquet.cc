#include "design/floquet/floquet.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "design/core/error.h"
#include "design/core/golden_section.h"
#include "internal.h"

namespace design::floquet {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// mu^g by repeated squaring of the complex number (exact enough; g is small).
std::complex<double> Power(std::complex<double> z, int g) {
  std::complex<double> out = 1.0;
  while (g > 0) {
    if (g & 1) out *= z;
    z *= z;
    g >>= 1;
  }
  return out;
}

}  // namespace

const char* EigenSolverName(EigenSolver solver) {
  switch (solver) {
    case EigenSolver::kDense:
      return "dense";
    case EigenSolver::kDominantSubspace:
      return "dominant_subspace";
    case EigenSolver::kAutomatic:
      return "automatic";
  }
  return "unknown";
}

bool FloquetOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (fixed_steps < 0) return fail("fixed_steps must be >= 0");
  if (min_steps < 1) return fail("min_steps must be >= 1");
  if (max_steps < min_steps) return fail("max_steps must be >= min_steps");
  if (!(multiplier_tolerance > 0.0)) return fail("multiplier_tolerance must be > 0");
  if (!(watch_radius >= 0.0)) return fail("watch_radius must be >= 0");
  if (!(cluster_radius >= 0.0)) return fail("cluster_radius must be >= 0");
  if (!(max_step_times_periodic_norm > 0.0))
    return fail("max_step_times_periodic_norm must be > 0");
  if (!(magnus_max_step_times_periodic_norm > 0.0))
    return fail("magnus_max_step_times_periodic_norm must be > 0");
  if (!(automatic_magnus_norm_period >= 0.0))
    return fail("automatic_magnus_norm_period must be >= 0");
  if (!(verdict_certainty_factor >= 1.0)) return fail("verdict_certainty_factor must be >= 1");
  if (!(max_phase_per_step > 0.0)) return fail("max_phase_per_step must be > 0");
  if (!(rk4_max_step_times_spectral_radius > 0.0))
    return fail("rk4_max_step_times_spectral_radius must be > 0");
  if (!(stability_tolerance_per_s >= 0.0)) return fail("stability_tolerance_per_s must be >= 0");
  if (!(dominant_radius > 0.0 && dominant_radius < 1.0))
    return fail("dominant_radius must be in (0, 1)");
  if (!(dominant_guard_ratio > 0.0 && dominant_guard_ratio < 1.0))
    return fail("dominant_guard_ratio must be in (0, 1)");
  if (dominant_min_states < 1) return fail("dominant_min_states must be >= 1");
  if (dominant_max_iterations < 1) return fail("dominant_max_iterations must be >= 1");
  if (!(periodic_rank_tolerance >= 0.0 && periodic_rank_tolerance < 1e-3))
    return fail("periodic_rank_tolerance must be in [0, 1e-3)");
  std::string sub;
  if (!dopri.IsValid(&sub)) {
    if (error) *error = "dopri." + sub;
    return false;
  }
  return true;
}

bool FrozenPhaseOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (num_phases < 2) return fail("num_phases must be >= 2");
  if (refinement_iterations < 0) return fail("refinement_iterations must be >= 0");
  if (!(stability_tolerance_per_s >= 0.0)) return fail("stability_tolerance_per_s must be >= 0");
  return true;
}

std::string FloquetResult::BriefReport() const {
  std::ostringstream os;
  os << (verdict == Verdict::kStable     ? "stable"
         : verdict == Verdict::kUnstable ? "UNSTABLE"
                                         : "marginal")
     << ": max Re lambda = " << max_real_exponent_per_s << " 1/s, rho(Phi) = " << spectral_radius
     << ", " << MethodName(method) << " with " << steps << " steps"
     << (period_multiplicity > 1 ? " per T/" + std::to_string(period_multiplicity) : "")
     << ", multiplier error estimate " << estimated_multiplier_error << " ("
     << (status == FloquetStatus::kConverged        ? "converged"
         : status == FloquetStatus::kVerdictDecided ? "verdict decided"
         : status == FloquetStatus::kNotConverged   ? "NOT converged"
                                                    : "failed")
     << ")";
  return os.str();
}

struct FloquetWorkspace::Impl {
  explicit Impl(const PreparedSystem& s)
      : n(s.num_states()),
        r(s.num_active_rows()),
        mono(s),
        coarse(n, n),
        fine(n, n),
        extrap(n, n),
        solver(n) {}
  int n, r;
  MonodromyWorkspace mono;
  Eigen::MatrixXd coarse, fine, extrap;  // Phi_N, Phi_2N, (16 Phi_2N - Phi_N) / 15
  Eigen::EigenSolver<Eigen::MatrixXd> solver;
  // Cache for one (L, base period, method).
  Eigen::MatrixXd cached_l;
  double cached_base_period_s{0.0};
  std::vector<ExponentialFactors> factors;
  // (m, phi_k(L h / 2)) with h = base period / m, for the ETDRK4 levels and finer ones.
  std::vector<std::pair<int, PhiFunctions>> phi_sets;
  bool have_nominal{false};
  bool have_nominal_vectors{false};
  Eigen::VectorXcd nominal_values;
  Eigen::PartialPivLU<Eigen::MatrixXcd> nominal_lu;
  Eigen::MatrixXcd nominal_vectors;  // kept for the dominant subspace's start
};

struct FloquetWorkspaceAccess {
  static FloquetWorkspace::Impl& Get(FloquetWorkspace* w) { return *w->impl_; }
};

FloquetWorkspace::FloquetWorkspace(const PreparedSystem& system)
    : impl_(std::make_unique<Impl>(system)) {}
FloquetWorkspace::~FloquetWorkspace() = default;
FloquetWorkspace::FloquetWorkspace(FloquetWorkspace&&) noexcept = default;
FloquetWorkspace& FloquetWorkspace::operator=(FloquetWorkspace&&) noexcept = default;
bool FloquetWorkspace::Fits(const PreparedSystem& s) const {
  return impl_->n == s.num_states() && impl_->r == s.num_active_rows() && impl_->mono.Fits(s);
}
void FloquetWorkspace::ClearCache() {
  impl_->factors.clear();
  impl_->phi_sets.clear();
  impl_->have_nominal = false;
  impl_->cached_l.resize(0, 0);
}

namespace {

using Impl = FloquetWorkspace::Impl;

// Makes the cache refer to this system's L and base period.
bool SyncCache(const PreparedSystem& s, Impl& w) {
  if (w.cached_base_period_s == s.base_period_s() && w.cached_l.rows() == s.num_states() &&
      w.cached_l == s.internal_constant_part())
    return true;
  w.cached_l = s.internal_constant_part();
  w.cached_base_period_s = s.base_period_s();
  w.factors.clear();
  w.phi_sets.clear();
  w.have_nominal = false;
  return false;
}

// How many step-count doublings finer than the first level the ETDRK4 phi-functions are
// computed at: coarser levels then cost one doubling (4 products) each instead of a Taylor sum
// and log2(|L|h) doublings (about 25-45 products). 3 covers the usual 3-5 levels.
constexpr int kPhiLevelsAhead = 3;

const ExponentialFactors& FactorsFor(const PreparedSystem& s, int steps, Method method, Impl& w,
                                     bool* reused) {
  for (const auto& f : w.factors) {
    if (f.steps() == steps && f.method() == method) {
      return f;
    }
  }
  *reused = false;
  if (method != Method::kExponentialRK4) {
    w.factors.emplace_back(s, steps, method);
    return w.factors.back();
  }
  // phi_k(L h / 2) for this level: cached, or computed kPhiLevelsAhead doublings finer and
  // doubled down to this level, caching every set on the way.
  const PhiFunctions* half = nullptr;
  for (const auto& [m, set] : w.phi_sets)
    if (m == steps) half = &set;
  if (half == nullptr) {
    int m = steps << kPhiLevelsAhead;
    PhiFunctions set =
        ComputePhiFunctions(s.internal_constant_part() * (0.5 * s.base_period_s() / m));
    while (true) {
      bool known = false;
      for (const auto& entry : w.phi_sets) known = known || entry.first == m;
      if (!known) w.phi_sets.emplace_back(m, set);
      if (m == steps) break;
      set = DoublePhiFunctions(set);
      m /= 2;
    }
    half = &w.phi_sets.back().second;
  }
  w.factors.emplace_back(s, steps, *half);
  return w.factors.back();
}

// The nominal eigenvalues, and the eigenvector factorisation only if `vectors` (association).
void EnsureNominal(const PreparedSystem& s, bool vectors, Impl& w) {
  if (w.have_nominal && (w.have_nominal_vectors || !vectors)) return;
  Eigen::EigenSolver<Eigen::MatrixXd> es(s.internal_constant_part(), vectors);
  w.nominal_values = es.eigenvalues();
  if (vectors) {
    w.nominal_vectors = es.eigenvectors();
    w.nominal_lu = Eigen::PartialPivLU<Eigen::MatrixXcd>(w.nominal_vectors);
  }
  w.have_nominal = true;
  w.have_nominal_vectors = vectors;
}

// Monodromy over the base period with `steps` steps into `phi`, internal coordinates.
MonodromyInfo Monodromy(const PreparedSystem& s, const FloquetOptions& o, int steps, Impl& w,
                        Eigen::MatrixXd& phi, bool* reused) {
  const bool exponential = o.method == Method::kExponentialRK4 || o.method == Method::kLawson4;
  const ExponentialFactors* f = exponential ? &FactorsFor(s, steps, o.method, w, reused) : nullptr;
  return internal::InternalMonodromy(s, o.method, f, steps, o.dopri, &w.mono, phi);
}

// Convergence measure of the fine multipliers against the coarse ones (both base-period
// multipliers; compared as mu^g). Watched fine multipliers are matched to their nearest unmatched
// coarse partners (greedy in order of increasing distance). Watched multipliers closer than
// `cluster_radius` to each other form a cluster and are compared through the cluster mean: at a
// defective (Jordan) multiplier, e.g. on a Mathieu transition curve, each eigenvalue moves by
// sqrt(perturbation) while the mean is well conditioned (Kato, Perturbation Theory, II.5.3).
double MatchedError(const Eigen::VectorXcd& fine, const Eigen::VectorXcd& coarse, int g,
                    double watch_radius, double cluster_radius, std::vector<double>* per_fine) {
  const Eigen::Index n = fine.size();
  std::vector<std::complex<double>> f(n), c(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    f[i] = Power(fine(i), g);
    c[i] = Power(coarse(i), g);
  }
  Eigen::Index largest = 0;
  for (Eigen::Index i = 1; i < n; ++i)
    if (std::abs(f[i]) > std::abs(f[largest])) largest = i;
  std::vector<int> watched;
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::abs(f[i]) >= watch_radius || i == largest) watched.push_back(static_cast<int>(i));
  std::vector<std::tuple<double, int, int>> pairs;
  for (int i : watched)
    for (Eigen::Index j = 0; j < n; ++j)
      pairs.emplace_back(std::abs(f[i] - c[j]), i, static_cast<int>(j));
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> used_f(n, 0), used_c(n, 0);
  std::vector<int> partner(n, -1);
  for (const auto& [d, i, j] : pairs) {
    if (used_f[i] || used_c[j]) continue;
    used_f[i] = used_c[j] = 1;
    partner[i] = j;
  }
  // Single-linkage clusters of the watched fine multipliers.
  std::vector<int> label(n, -1);
  int clusters = 0;
  for (int i : watched) {
    if (label[i] >= 0) continue;
    label[i] = clusters;
    std::vector<int> stack{i};
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      for (int j : watched) {
        if (label[j] < 0 && std::abs(f[j] - f[k]) < cluster_radius) {
          label[j] = clusters;
          stack.push_back(j);
        }
      }
    }
    ++clusters;
  }
  std::vector<std::complex<double>> sum_f(clusters, 0.0), sum_c(clusters, 0.0);
  std::vector<int> count(clusters, 0);
  for (int i : watched) {
    sum_f[label[i]] += f[i];
    sum_c[label[i]] += c[partner[i]];
    ++count[label[i]];
  }
  per_fine->assign(n, kNaN);
  double worst = 0.0;
  for (int i : watched) {
    const int k = label[i];
    const double e = std::abs(sum_f[k] - sum_c[k]) / count[k];
    (*per_fine)[i] = e;
    worst = std::max(worst, e);
  }
  return worst;
}

// True if rho (base period) is settled on one side of 1 by more than `margin`. The largest
// multiplier is judged together with its cluster (multipliers within `cluster_radius`): at a
// defective multiplier the members split by the square root of the monodromy error while the
// error estimate (formed on the cluster mean) stays small, so both the largest modulus and the
// mean's modulus must be on the same side (a Jordan pair at 1 splits to 1 +- delta, mean 1).
bool VerdictSettled(const Eigen::VectorXcd& mu, double cluster_radius, double margin) {
  Eigen::Index top = 0;
  const double rho = mu.cwiseAbs().maxCoeff(&top);
  std::complex<double> sum = 0.0;
  int members = 0;
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    if (std::abs(mu(i) - mu(top)) <= cluster_radius) {
      sum += mu(i);
      ++members;
    }
  }
  const double mean = std::abs(sum / static_cast<double>(members));
  const double hi = std::max(rho, mean), lo = std::min(rho, mean);
  return hi < 1.0 - margin || lo > 1.0 + margin;
}

// Lower bound on the steps per base period for `method` (see the FloquetOptions fields).
int LowerBoundSteps(const PreparedSystem& s, const FloquetOptions& o, Method method,
                    const Eigen::VectorXcd& nominal_values) {
  const double tb = s.base_period_s();
  int n0 = o.min_steps;
  const double p_norm = s.periodic_part_norm_bound();
  const double step_norm = method == Method::kMagnus4 ? o.magnus_max_step_times_periodic_norm
                                                      : o.max_step_times_periodic_norm;
  n0 = std::max(n0, static_cast<int>(std::ceil(tb * p_norm / step_norm)));
  n0 = std::max(
      n0, static_cast<int>(std::ceil(kTwoPi * s.max_harmonic_order() / o.max_phase_per_step)));
  if (method == Method::kRungeKutta4) {
    const double rho_l = nominal_values.cwiseAbs().maxCoeff();
    n0 = std::max(n0, static_cast<int>(
                          std::ceil(tb * (rho_l + p_norm) / o.rk4_max_step_times_spectral_radius)));
  }
  return n0;
}

// The smallest dominant subspace: a few vectors even when every nominal multiplier is tiny.
constexpr int kMinSubspace = 4;

// Nominal modes in the start subspace: indices of the eigenvalues of L by descending
// |exp(lambda T/g)|, and how many of them have |exp(lambda T)| >= radius x guard (at least
// kMinSubspace, a conjugate pair never split).
std::vector<int> NominalOrder(const Eigen::VectorXcd& values, double tb, int g, double guard_radius,
                              int* count) {
  std::vector<int> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  auto modulus = [&](int i) { return std::exp(values(i).real() * tb); };
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return modulus(a) > modulus(b); });
  const double base_guard = std::pow(guard_radius, 1.0 / g);
  int c = 0;
  while (c < static_cast<int>(order.size()) &&
         (modulus(order[c]) >= base_guard || c < kMinSubspace))
    ++c;
  // Keep conjugate partners together (equal moduli sit next to each other).
  while (c < static_cast<int>(order.size()) && c > 0 && values(order[c]).imag() != 0.0 &&
         std::abs(values(order[c]) - std::conj(values(order[c - 1]))) <=
             1e-12 * std::abs(values(order[c])))
    ++c;
  *count = c;
  return order;
}

// Cost model of the automatic choice (multiply-adds over one level): dense ETDRK4 forms the
// step propagator (10 n^2 r) and accumulates it (n^3), dense Magnus exponentiates (about
// 10 n^3 with the accumulation); the dominant subspace needs about 3 block applications per
// level of 2 n^2 m + 11 n rho m per step, at the ETDRK4 step count.
bool DominantIsCheaper(const PreparedSystem& s, const FloquetOptions& o, int rank,
                       const Eigen::VectorXcd& nominal_values) {
  const double n = s.num_states(), r = s.num_active_rows();
  int m = 0;
  NominalOrder(nominal_values, s.base_period_s(), s.period_multiplicity(),
               o.dominant_radius * o.dominant_guard_ratio, &m);
  const double dense_step =
      o.method == Method::kMagnus4 ? 10.0 * n * n * n : 10.0 * n * n * r + n * n * n;
  const double dominant_step = 3.0 * (2.0 * n * n * m + 11.0 * n * rank * m);
  const double dense = LowerBoundSteps(s, o, o.method, nominal_values) * dense_step;
  const double dominant =
      LowerBoundSteps(s, o, Method::kExponentialRK4, nominal_values) * dominant_step;
  return dominant < dense;
}

// What the dominant-subspace analysis hands to the common tail of AnalyzeFloquet.
struct DominantOutcome {
  Eigen::VectorXcd mu_b;       // Ritz values over the base period
  Eigen::MatrixXcd vectors;    // Ritz vectors (internal coordinates), n x m
  std::vector<double> errors;  // per Ritz value, NaN where not watched
};

// Appends to the real basis `b` the nominal modes order[from, to) (Re and Im of one of each
// conjugate pair) and returns the orthonormalised basis.
Eigen::MatrixXd AddNominalModes(const Eigen::MatrixXd& b, const Eigen::MatrixXcd& vectors,
                                const Eigen::VectorXcd& values, const std::vector<int>& order,
                                int from, int to) {
  std::vector<Eigen::VectorXd> cols;
  for (int k = from; k < to; ++k) {
    const int i = order[k];
    if (values(i).imag() < 0.0) {
      // Its partner (Im > 0) carries the same real span; take it if it is not in the set.
      bool partner_in = false;
      for (int j = from; j < to; ++j)
        partner_in = partner_in || std::abs(values(order[j]) - std::conj(values(i))) <=
                                       1e-12 * std::abs(values(i));
      if (partner_in) continue;
    }
    cols.push_back(vectors.col(i).real());
    if (values(i).imag() != 0.0) cols.push_back(vectors.col(i).imag());
  }
  const Eigen::Index n = vectors.rows();
  Eigen::MatrixXd all(n, b.cols() + static_cast<Eigen::Index>(cols.size()));
  all.leftCols(b.cols()) = b;
  for (std::size_t j = 0; j < cols.size(); ++j)
    all.col(b.cols() + static_cast<Eigen::Index>(j)) = cols[j];
  const Eigen::Index m = std::min(all.cols(), n);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(all);
  return qr.householderQ() * Eigen::MatrixXd::Identity(n, m);
}

Verdict Judge(double margin, double band) {
  if (margin < -band) return Verdict::kStable;
  if (margin > band) return Verdict::kUnstable;
  return Verdict::kMarginal;
}

// The dominant multipliers by subspace iteration on the monodromy operator, level by level
// (steps doubled as in the dense analysis, plain estimate chain); see EigenSolver.
DominantOutcome AnalyzeDominant(const PreparedSystem& s, const FloquetOptions& o,
                                const internal::LowRankPeriodicPart& low_rank, Impl& w,
                                FloquetResult* result, std::ostringstream* msg) {
  const int n = s.num_states(), g = s.period_multiplicity();
  const double tb = s.base_period_s();
  EnsureNominal(s, true, w);
  int count = 0;
  const std::vector<int> order =
      NominalOrder(w.nominal_values, tb, g, o.dominant_radius * o.dominant_guard_ratio, &count);
  Eigen::MatrixXd q =
      AddNominalModes(Eigen::MatrixXd(n, 0), w.nominal_vectors, w.nominal_values, order, 0, count);
  const double base_radius = std::pow(o.dominant_radius, 1.0 / g);
  // Ritz residuals well below the level-to-level differences the tolerance is judged on.
  const double residual_tolerance = 0.1 * o.multiplier_tolerance;
  auto stepper = std::make_unique<internal::LowRankBlockStepper>(s, low_rank, q.cols());
  Eigen::MatrixXd z(n, q.cols());
  DominantOutcome out;
  bool subspace_ok = true;
  bool reused = true;

  // One level: iterate until the Ritz pairs with |theta| >= the radius have residuals within
  // tolerance and the subspace reaches below the radius. Returns false if it never does.
  auto level = [&](int steps, Eigen::VectorXcd* theta, Eigen::MatrixXcd* ritz) {
    stepper->SetFactors(FactorsFor(s, steps, Method::kExponentialRK4, w, &reused));
    for (int it = 0; it < o.dominant_max_iterations; ++it) {
      stepper->Apply(q, z);
      ++result->subspace_iterations;
      const Eigen::MatrixXd h = q.transpose() * z;
      const Eigen::MatrixXd residual = z - q * h;
      Eigen::EigenSolver<Eigen::MatrixXd> es(h, true);
      *theta = es.eigenvalues();
      double worst = 0.0, smallest = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < theta->size(); ++i) {
        const double mod = std::abs((*theta)(i));
        smallest = std::min(smallest, mod);
        if (mod < base_radius) continue;
        const Eigen::VectorXcd y = es.eigenvectors().col(i);
        const double res =
            std::sqrt((residual * y.real()).squaredNorm() + (residual * y.imag()).squaredNorm()) /
            y.norm();
        worst = std::max(worst, res);
      }
      *ritz = q.cast<std::complex<double>>() * es.eigenvectors();
      // The next iterate: the orthonormalised image (one more power step for free).
      Eigen::HouseholderQR<Eigen::MatrixXd> qr(z);
      q = qr.householderQ() * Eigen::MatrixXd::Identity(n, q.cols());
      if (smallest >= base_radius && q.cols() < n) {
        // Every Ritz value is above the radius: multipliers above it may lie outside. Grow.
        const int from = count;
        count = std::min<int>(n, count + std::max(kMinSubspace, count / 4));
        q = AddNominalModes(q, w.nominal_vectors, w.nominal_values, order, from, count);
        stepper = std::make_unique<internal::LowRankBlockStepper>(s, low_rank, q.cols());
        stepper->SetFactors(FactorsFor(s, steps, Method::kExponentialRK4, w, &reused));
        z.resize(n, q.cols());
        continue;
      }
      if (worst <= residual_tolerance) return true;
    }
    return false;
  };

  const int n0 = LowerBoundSteps(s, o, Method::kExponentialRK4, w.nominal_values);
  if (n0 > o.max_steps) {
    result->status = FloquetStatus::kNotConverged;
    *msg << "the lower bound on the step count (" << n0 << ") exceeds max_steps";
    return out;
  }
  int steps = n0;
  Eigen::VectorXcd theta, theta_coarse;
  Eigen::MatrixXcd ritz;
  subspace_ok = level(steps, &theta, &ritz);
  ++result->monodromies_computed;
  result->status = FloquetStatus::kNotConverged;
  double previous = kNaN;
  while (2 * steps <= o.max_steps) {
    theta_coarse = theta;
    steps *= 2;
    subspace_ok = level(steps, &theta, &ritz);
    ++result->monodromies_computed;
    if (!theta.allFinite()) {
      result->status = FloquetStatus::kFailed;
      *msg << "the block monodromy is not finite";
      return out;
    }
    // Pad the shorter list with zeros (a grown subspace): a watched Ritz value without a
    // partner then counts its full modulus as error.
    const Eigen::Index size = std::max(theta.size(), theta_coarse.size());
    Eigen::VectorXcd fine = Eigen::VectorXcd::Zero(size), coarse = Eigen::VectorXcd::Zero(size);
    fine.head(theta.size()) = theta;
    coarse.head(theta_coarse.size()) = theta_coarse;
    std::vector<double> errors;
    const double diff = MatchedError(fine, coarse, g, o.dominant_radius, o.cluster_radius, &errors);
    errors.resize(static_cast<std::size_t>(theta.size()));
    const bool asymptotic = std::isfinite(previous) && diff > 0 && previous / diff >= 11.0;
    previous = diff;
    result->estimated_multiplier_error = asymptotic ? diff / 15.0 : diff;
    out.errors = errors;
    if (!subspace_ok) continue;
    if (result->estimated_multiplier_error <= o.multiplier_tolerance) {
      result->status = FloquetStatus::kConverged;
      break;
    }
    if (o.decide_verdict_early &&
        VerdictSettled(theta, o.cluster_radius,
                       o.verdict_certainty_factor * result->estimated_multiplier_error)) {
      result->status = FloquetStatus::kVerdictDecided;
      break;
    }
  }
  result->steps = steps;
  result->subspace_dimension = static_cast<int>(q.cols());
  result->periodic_rank = low_rank.rank();
  result->reused_factors = result->reused_factors && reused;
  double smallest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < theta.size(); ++i)
    smallest = std::min(smallest, std::abs(Power(theta(i), g)));
  result->bounded_radius = q.cols() == n ? 0.0 : smallest;
  *msg << "dominant subspace (m = " << q.cols() << " of " << n << ", rank of P " << low_rank.rank()
       << ", " << result->subspace_iterations << " block applications), exponential_rk4: " << steps
       << " steps per base period T/" << g << ", " << result->monodromies_computed
       << " levels; every other multiplier |mu| < " << result->bounded_radius;
  if (!subspace_ok) *msg << "; the subspace did not converge within dominant_max_iterations";
  out.mu_b = theta;
  out.vectors = ritz;
  if (out.errors.size() != static_cast<std::size_t>(theta.size()))
    out.errors.assign(static_cast<std::size_t>(theta.size()), kNaN);
  return out;
}

}  // namespace

FloquetResult AnalyzeFloquet(const PreparedSystem& s, const FloquetOptions& options,
                             FloquetWorkspace* workspace) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "FloquetOptions: " + error);
  FloquetOptions o = options;
  if (o.method == Method::kAutomatic)
    o.method = s.periodic_part_norm_bound() * s.base_period_s() >= o.automatic_magnus_norm_period
                   ? Method::kMagnus4
                   : Method::kExponentialRK4;
  DESIGN_THROW_UNLESS(workspace != nullptr && workspace->Fits(s),
                      "AnalyzeFloquet: the workspace was not built for this system size");
  Impl& w = FloquetWorkspaceAccess::Get(workspace);
  FloquetResult result;
  result.method = o.method;
  const int n = s.num_states();
  const int g = s.period_multiplicity();
  const double tb = s.base_period_s();
  result.period_multiplicity = g;
  result.reused_factors = SyncCache(s, w);
  EnsureNominal(s, o.associate_nominal_modes && !s.is_constant(), w);
  result.nominal_eigenvalues.assign(w.nominal_values.data(),
                                    w.nominal_values.data() + w.nominal_values.size());
  std::ostringstream msg;

  Eigen::VectorXcd mu_b;         // base-period multipliers of the reported monodromy
  Eigen::MatrixXcd vectors;      // their eigenvectors (internal coordinates)
  Eigen::VectorXcd values_only;  // mu_b from the eigenvalue-only solve that errors[] refers to
  std::vector<double> errors(n, kNaN);
  bool have_vectors = false;

  // Dense monodromy or the dominant subspace (EigenSolver).
  result.eigen_solver_given = o.eigen_solver;
  internal::LowRankPeriodicPart low_rank;
  const bool etdrk4_allowed =
      options.method == Method::kAutomatic || options.method == Method::kExponentialRK4;
  bool dominant = false;
  if (!s.is_constant() && o.fixed_steps == 0 && o.eigen_solver != EigenSolver::kDense) {
    if (o.eigen_solver == EigenSolver::kDominantSubspace) {
      DESIGN_THROW_UNLESS(etdrk4_allowed,
                          "FloquetOptions.eigen_solver = dominant_subspace needs method "
                          "exponential_rk4 or automatic, not " +
                              std::string(MethodName(options.method)));
      DESIGN_THROW_UNLESS(internal::FactorPeriodicPart(s, o.periodic_rank_tolerance, &low_rank),
                          "FloquetOptions.eigen_solver = dominant_subspace needs a Fourier or "
                          "descriptor system (not a callable one)");
      dominant = true;
    } else if (n >= o.dominant_min_states && etdrk4_allowed &&
               internal::FactorPeriodicPart(s, o.periodic_rank_tolerance, &low_rank)) {
      dominant = DominantIsCheaper(s, o, low_rank.rank(), w.nominal_values);
    }
  }
  result.eigen_solver_used = dominant ? EigenSolver::kDominantSubspace : EigenSolver::kDense;

  if (dominant) {
    o.method = Method::kExponentialRK4;
    result.method = o.method;
    DominantOutcome d = AnalyzeDominant(s, o, low_rank, w, &result, &msg);
    if (result.status == FloquetStatus::kFailed || d.mu_b.size() == 0) {
      result.message = msg.str();
      return result;
    }
    mu_b = d.mu_b;
    values_only = mu_b;
    errors = d.errors;
    vectors = d.vectors;
    have_vectors = o.associate_nominal_modes;
  } else if (s.is_constant()) {
    // Exact: exponents are the eigenvalues of L; Phi = exp(L T).
    ExpmWorkspace ews(n);
    result.monodromy.resize(n, n);
    Expm(s.ConstantPart() * s.period_s(), &ews, result.monodromy);
    mu_b = (w.nominal_values * tb).array().exp();
    result.steps = 0;
    result.status = FloquetStatus::kConverged;
    result.estimated_multiplier_error = 0.0;
    std::fill(errors.begin(), errors.end(), 0.0);
    msg << "constant system: exponents are the eigenvalues of E0^-1 A0";
  } else {
    int n0 = LowerBoundSteps(s, o, o.method, w.nominal_values);
    if (o.fixed_steps > 0) n0 = o.fixed_steps;
    const bool single = o.fixed_steps > 0 || o.method == Method::kDormandPrince54;
    if (n0 > o.max_steps && !single) {
      result.status = FloquetStatus::kNotConverged;
      result.message =
          "the lower bound on the step count (" + std::to_string(n0) + ") exceeds max_steps";
      return result;
    }
    bool reused = true;
    int steps = n0;
    MonodromyInfo info = Monodromy(s, o, steps, w, w.fine, &reused);
    ++result.monodromies_computed;
    if (!info.ok || !w.fine.allFinite()) {
      result.status = FloquetStatus::kFailed;
      result.message = "the monodromy is not finite or the integrator gave up";
      return result;
    }
    w.solver.compute(w.fine, false);
    mu_b = w.solver.eigenvalues();
    result.status = FloquetStatus::kConverged;
    result.estimated_multiplier_error = kNaN;
    const bool extrapolate = !single && o.richardson_extrapolation;
    // The matrix whose multipliers are reported: Phi_2N, or the extrapolation R_2N.
    const Eigen::MatrixXd* reported = &w.fine;
    if (!single) {
      result.status = FloquetStatus::kNotConverged;
      // Two estimate chains: the plain one on Phi_N -> Phi_2N (threshold 11, order >= 3.46,
      // then / 15) and, with extrapolation, the one on R_N -> R_2N. The analysis stops when
      // either meets the tolerance and reports the matrix that estimate belongs to, so
      // extrapolation never needs more steps than the plain method.
      Eigen::VectorXcd mu_plain = mu_b, mu_extrap;
      std::vector<double> errors_plain(n, kNaN), errors_extrap(n, kNaN);
      double previous_plain = kNaN, previous_extrap = kNaN;
      double estimate_plain = kNaN, estimate_extrap = kNaN;
      int level = 0;
      while (2 * steps <= o.max_steps) {
        std::swap(w.coarse, w.fine);
        const Eigen::VectorXcd mu_plain_coarse = mu_plain;
        steps *= 2;
        ++level;
        info = Monodromy(s, o, steps, w, w.fine, &reused);
        ++result.monodromies_computed;
        if (!info.ok || !w.fine.allFinite()) {
          result.status = FloquetStatus::kFailed;
          result.message = "the monodromy is not finite";
          return result;
        }
        w.solver.compute(w.fine, false);
        mu_plain = w.solver.eigenvalues();
        // The difference estimates the error of the previous level's result; the new one is
        // better by 2^4 - 1 = 15 once the observed reduction from the previous doubling
        // confirms order 4 (ratio >= 11, order >= 3.46).
        const double diff_plain = MatchedError(mu_plain, mu_plain_coarse, g, o.watch_radius,
                                               o.cluster_radius, &errors_plain);
        const bool asymptotic_plain =
            std::isfinite(previous_plain) && diff_plain > 0 && previous_plain / diff_plain >= 11.0;
        estimate_plain = asymptotic_plain ? diff_plain / 15.0 : diff_plain;
        previous_plain = diff_plain;
        if (extrapolate) {
          // Order 4: Phi_h = Phi + C h^4 + O(h^5), so R cancels the h^4 term.
          const Eigen::VectorXcd mu_extrap_coarse = level == 1 ? mu_plain_coarse : mu_extrap;
          w.extrap = (16.0 / 15.0) * w.fine - (1.0 / 15.0) * w.coarse;
          w.solver.compute(w.extrap, false);
          mu_extrap = w.solver.eigenvalues();
          const double diff = MatchedError(mu_extrap, mu_extrap_coarse, g, o.watch_radius,
                                           o.cluster_radius, &errors_extrap);
          // Only R-differences count towards the rate (the first one, R_2N - Phi_N, measures
          // Phi_N's error). R has order >= 5, so the asymptotic reduction is >= 32, but the
          // observed one fluctuates before that (10.5 on the NCV-shaped test system after a
          // confirmed 16): after a confirmed 16, dividing by 8 stays above the true error for
          // any reduction >= 9. (Half the observed reduction, up to 32, was tried: on the
          // NCV-shaped system at 100 RPM a reduction of 64 was followed by one of 10, and the
          // estimate undersold the true error 3.5x.)
          // A reduction far above the asymptotic 2^5-2^6 means the coarser R was accidentally
          // accurate, not that this one is 8x better (Magnus-4 on the low-rank test system at
          // 100 RPM: R errors 2.1e-5, 1.39e-8, 1.43e-8, 1.0e-9, so R_208 - R_104 / R_416 - R_208
          // = 1500 while R_416 was no better than R_208): beyond 256 the difference is taken in
          // full.
          const double reduction = diff > 0 ? previous_extrap / diff : 0.0;
          const bool asymptotic = level >= 3 && std::isfinite(previous_extrap) &&
                                  reduction >= 16.0 && reduction <= 256.0;
          estimate_extrap = asymptotic ? diff / 8.0 : diff;
          previous_extrap = diff;
        }
        const bool use_extrap =
            extrapolate && !(estimate_plain < estimate_extrap);  // NaN-safe: prefer R on ties
        reported = use_extrap ? &w.extrap : &w.fine;
        result.estimated_multiplier_error = use_extrap ? estimate_extrap : estimate_plain;
        errors = use_extrap ? errors_extrap : errors_plain;
        mu_b = use_extrap ? mu_extrap : mu_plain;
        if (result.estimated_multiplier_error <= o.multiplier_tolerance) {
          result.status = FloquetStatus::kConverged;
          break;
        }
        if (o.decide_verdict_early && std::isfinite(result.estimated_multiplier_error) &&
            VerdictSettled(mu_b, o.cluster_radius,
                           o.verdict_certainty_factor * result.estimated_multiplier_error)) {
          result.status = FloquetStatus::kVerdictDecided;
          break;
        }
      }
    }
    result.extrapolated = reported == &w.extrap;
    result.reused_factors = result.reused_factors && reused;
    result.steps = o.method == Method::kDormandPrince54 ? info.steps : steps;
    msg << MethodName(o.method) << ": " << result.steps << " steps per base period T/" << g << ", "
        << result.monodromies_computed << " monodromies"
        << (result.extrapolated ? ", Richardson-extrapolated" : "");
    if (o.associate_nominal_modes) {
      values_only = mu_b;
      w.solver.compute(*reported, true);
      mu_b = w.solver.eigenvalues();
      vectors = w.solver.eigenvectors();
      have_vectors = true;
    }
    // Phi(T) = Phi(T/g)^g by repeated squaring, then in user coordinates.
    result.monodromy.resize(n, n);
    s.InternalToUser(*reported, result.monodromy);
    if (g > 1) {
      Eigen::MatrixXd base = result.monodromy, acc = Eigen::MatrixXd::Identity(n, n), tmp(n, n);
      int e = g;
      while (e > 0) {
        if (e & 1) {
          tmp.noalias() = acc * base;
          acc = tmp;
        }
        e >>= 1;
        if (e > 0) {
          tmp.noalias() = base * base;
          base = tmp;
        }
      }
      result.monodromy = acc;
    }
  }

  // Multipliers, exponents, nominal modes (all n, or the m of the dominant subspace).
  const int count = static_cast<int>(mu_b.size());
  result.multipliers.resize(count);
  const double branch = kTwoPi / tb;
  for (int i = 0; i < count; ++i) {
    FloquetMultiplier& m = result.multipliers[i];
    m.multiplier = Power(mu_b(i), g);
    m.exponent_per_s = s.is_constant() ? w.nominal_values(i) : std::log(mu_b(i)) / tb;
    m.frequency_rad_s = m.exponent_per_s.imag();
    m.convergence_error = errors[i];
    if (s.is_constant()) {
      m.nominal_mode = i;
      m.participation = 1.0;
      m.frequency_rad_s = w.nominal_values(i).imag();
    } else if (have_vectors) {
      const Eigen::VectorXcd c = w.nominal_lu.solve(vectors.col(i));
      const double total = c.cwiseAbs().sum();
      Eigen::Index j = 0;
      c.cwiseAbs().maxCoeff(&j);
      m.nominal_mode = static_cast<int>(j);
      m.participation = total > 0 ? std::abs(c(j)) / total : 0.0;
      const double shift = std::round((w.nominal_values(j).imag() - m.frequency_rad_s) / branch);
      m.frequency_rad_s += shift * branch;
    }
  }
  // With eigenvectors recomputed the eigenvalue order can change: attach errors by value.
  if (!s.is_constant() && have_vectors && std::isfinite(result.estimated_multiplier_error)) {
    // errors[] was indexed by the eigenvalue-only run; the vector run of the same matrix gives
    // the same values up to rounding, so re-attach each error to the nearest multiplier.
    std::vector<double> by_value(count, kNaN);
    for (int i = 0; i < count; ++i) {
      Eigen::Index best = 0;
      (values_only.array() - mu_b(i)).abs().minCoeff(&best);
      by_value[i] = errors[best];
    }
    for (int i = 0; i < count; ++i) result.multipliers[i].convergence_error = by_value[i];
  }
  std::sort(result.multipliers.begin(), result.multipliers.end(),
            [](const FloquetMultiplier& a, const FloquetMultiplier& b) {
              return std::abs(a.multiplier) > std::abs(b.multiplier);
            });
  result.spectral_radius = std::abs(result.multipliers.front().multiplier);
  result.max_real_exponent_per_s = -std::numeric_limits<double>::infinity();
  for (const auto& m : result.multipliers)
    result.max_real_exponent_per_s =
        std::max(result.max_real_exponent_per_s, m.exponent_per_s.real());
  double band = o.stability_tolerance_per_s;
  if (std::isfinite(result.estimated_multiplier_error) && result.spectral_radius > 0)
    band =
        std::max(band, result.estimated_multiplier_error / (result.spectral_radius * s.period_s()));
  result.verdict = Judge(result.max_real_exponent_per_s, band);
  if (result.status == FloquetStatus::kNotConverged)
    msg << "; NOT converged to " << o.multiplier_tolerance << " within " << o.max_steps << " steps";
  if (result.status == FloquetStatus::kVerdictDecided)
    msg << "; stopped early: rho is " << o.verdict_certainty_factor
        << "x the estimated error away from 1 (verdict settled)";
  result.message = msg.str();
  return result;
}

double MaxMultiplierDistance(const FloquetResult& reference, const Eigen::VectorXcd& multipliers,
                             double watch_radius) {
  double worst = 0.0;
  for (const FloquetMultiplier& m : reference.multipliers) {
    if (std::abs(m.multiplier) < watch_radius) continue;
    worst = std::max(worst, (multipliers.array() - m.multiplier).abs().minCoeff());
  }
  return worst;
}

double MaxMultiplierDistance(const FloquetResult& reference, const FloquetResult& result,
                             double watch_radius) {
  Eigen::VectorXcd mu(result.multipliers.size());
  for (std::size_t i = 0; i < result.multipliers.size(); ++i)
    mu(static_cast<Eigen::Index>(i)) = result.multipliers[i].multiplier;
  return MaxMultiplierDistance(reference, mu, watch_radius);
}

FloquetResult AnalyzeFloquet(const PeriodicSystem& system, const FloquetOptions& options) {
  const PreparedSystem prepared(system);
  FloquetWorkspace workspace(prepared);
  return AnalyzeFloquet(prepared, options, &workspace);
}

FrozenPhaseResult AnalyzeFrozenPhase(const PreparedSystem& system,
                                     const FrozenPhaseOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "FrozenPhaseOptions: " + error);
  auto margin = [&](double psi) {
    return Eigen::EigenSolver<Eigen::MatrixXd>(system.FrozenExplicitMatrix(psi), false)
        .eigenvalues()
        .real()
        .maxCoeff();
  };
  const int m = options.num_phases;
  const double dpsi = kTwoPi / m;
  int worst = 0;
  double worst_value = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < m; ++k) {
    const double v = margin(k * dpsi);
    if (v > worst_value) {
      worst_value = v;
      worst = k;
    }
  }
  // Golden-section maximisation in the bracket around the worst sample.
  const GoldenSectionResult refined =
      GoldenSectionMaximize(margin, (worst - 1) * dpsi, (worst + 1) * dpsi,
                            options.refinement_iterations, [](double, double) { return false; });
  FrozenPhaseResult result;
  double best_psi = worst * dpsi;
  if (refined.value > worst_value) {
    best_psi = refined.x;
    worst_value = refined.value;
  }
  best_psi = std::fmod(best_psi + kTwoPi, kTwoPi);
  result.worst_phase_rad = best_psi;
  result.max_real_exponent_per_s = worst_value;
  result.verdict = Judge(worst_value, options.stability_tolerance_per_s);
  const Eigen::VectorXcd ev =
      Eigen::EigenSolver<Eigen::MatrixXd>(system.FrozenExplicitMatrix(best_psi), false)
          .eigenvalues();
  result.eigenvalues.assign(ev.data(), ev.data() + ev.size());
  result.message = "frozen-phase worst case over " + std::to_string(m) +
                   " samples of psi in [0, 2 pi) refined by golden section";
  return result;
}

}  // namespace design::floquet
