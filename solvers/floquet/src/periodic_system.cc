#include "design/floquet/periodic_system.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "design/core/error.h"
#include "design/floquet/expm.h"

namespace design::floquet {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

bool IsZero(const Eigen::MatrixXd& m) { return m.size() == 0 || (m.array() == 0.0).all(); }

bool CheckMatrix(const Eigen::MatrixXd& m, Eigen::Index n, const std::string& name,
                 std::string* error) {
  if (m.size() == 0) return true;
  if (m.rows() != n || m.cols() != n) {
    if (error) *error = name + " must be " + std::to_string(n) + " x " + std::to_string(n);
    return false;
  }
  if (!m.allFinite()) {
    if (error) *error = name + " has a non-finite entry";
    return false;
  }
  return true;
}

// ||M||_inf (largest absolute row sum) of the active rows M (r x n) of P.
double InfNorm(const Eigen::MatrixXd& m) {
  return m.size() == 0 ? 0.0 : m.cwiseAbs().rowwise().sum().maxCoeff();
}

// In place M <- D^-1 M D with D = diag(d): exact, d holds powers of two.
// For an r x n block of rows 0..r it scales like the top rows of the n x n similarity.
void Similarity(const Eigen::VectorXd& d, Eigen::MatrixXd* m) {
  if (m->size() == 0) return;
  for (Eigen::Index j = 0; j < m->cols(); ++j)
    for (Eigen::Index i = 0; i < m->rows(); ++i) (*m)(i, j) *= d(j) / d(i);
}

void Similarity(const Eigen::VectorXd& d, FourierMatrix* m) {
  Similarity(d, &m->mean);
  for (MatrixHarmonic& h : m->harmonics) {
    Similarity(d, &h.sine);
    Similarity(d, &h.cosine);
  }
}

// Permuted copy P M P^T with perm[i] = old index of new index i.
Eigen::MatrixXd Permute(const Eigen::MatrixXd& m, const std::vector<int>& perm) {
  if (m.size() == 0) return m;
  const int n = static_cast<int>(perm.size());
  Eigen::MatrixXd out(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) out(i, j) = m(perm[i], perm[j]);
  return out;
}

// Explicit form rows of E^-1 A where E has identity rows re..n (internal order):
// rows re..n equal A's, rows 0..re are E11^-1 (A_1 - E_1S A_S).
Eigen::MatrixXd ExplicitForm(const Eigen::MatrixXd& e, const Eigen::MatrixXd& a, int re,
                             const std::string& what) {
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd out = a;
  if (re == 0) return out;
  Eigen::MatrixXd y = a.topRows(re);
  if (re < n) y.noalias() -= e.topRightCorner(re, n - re) * a.bottomRows(n - re);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(e.topLeftCorner(re, re));
  const double rcond = lu.rcond();
  DESIGN_THROW_UNLESS(rcond > 1e3 * std::numeric_limits<double>::epsilon(),
                      what + ": the descriptor matrix E is singular (reciprocal condition " +
                          std::to_string(rcond) + ")");
  out.topRows(re) = lu.solve(y);
  return out;
}

// Rows 0..rows of m(phase) into the same rows of `out`; no allocation.
void EvaluateTopRows(const FourierMatrix& m, double phase, int rows, Eigen::MatrixXd& out) {
  if (rows == 0) return;
  out.topRows(rows) = m.mean.topRows(rows);
  for (const MatrixHarmonic& h : m.harmonics) {
    if (h.sine.size() != 0) out.topRows(rows) += std::sin(h.order * phase) * h.sine.topRows(rows);
    if (h.cosine.size() != 0)
      out.topRows(rows) += std::cos(h.order * phase) * h.cosine.topRows(rows);
  }
}

}  // namespace

void FourierMatrix::EvaluateAtPhase(double phase_rad, Eigen::Ref<Eigen::MatrixXd> out) const {
  out = mean;
  for (const MatrixHarmonic& h : harmonics) {
    const double s = std::sin(h.order * phase_rad), c = std::cos(h.order * phase_rad);
    if (h.sine.size() != 0) out += s * h.sine;
    if (h.cosine.size() != 0) out += c * h.cosine;
  }
}

bool FourierMatrix::IsConstant() const {
  return std::all_of(harmonics.begin(), harmonics.end(),
                     [](const MatrixHarmonic& h) { return IsZero(h.sine) && IsZero(h.cosine); });
}

bool FourierMatrix::IsValid(std::string* error) const {
  if (mean.rows() != mean.cols() || mean.rows() == 0) {
    if (error) *error = "mean must be a non-empty square matrix";
    return false;
  }
  if (!CheckMatrix(mean, mean.rows(), "mean", error)) return false;
  std::vector<int> orders;
  for (std::size_t i = 0; i < harmonics.size(); ++i) {
    const MatrixHarmonic& h = harmonics[i];
    const std::string name = "harmonics[" + std::to_string(i) + "]";
    if (h.order < 1) {
      if (error) *error = name + ".order must be >= 1";
      return false;
    }
    if (!CheckMatrix(h.sine, mean.rows(), name + ".sine", error)) return false;
    if (!CheckMatrix(h.cosine, mean.rows(), name + ".cosine", error)) return false;
    orders.push_back(h.order);
  }
  std::sort(orders.begin(), orders.end());
  if (std::adjacent_find(orders.begin(), orders.end()) != orders.end()) {
    if (error) *error = "harmonics: orders must be distinct";
    return false;
  }
  return true;
}

namespace {
// Below kMinPeriodS the exponents ln(mu)/T lose their digits (a stable system's multipliers
// round to exactly 1, "marginal, error 0"), and near the denormal range the step h = T/N and
// the conversion give NaN.
bool CheckPeriod(double period_s, std::string* error) {
  if (!(period_s >= kMinPeriodS) || !std::isfinite(period_s)) {
    if (error) {
      std::ostringstream os;
      os << "period_s = " << period_s << " must be finite and >= " << kMinPeriodS << " s";
      *error = os.str();
    }
    return false;
  }
  return true;
}
}  // namespace

bool PeriodicSystem::IsValid(std::string* error) const {
  if (!CheckPeriod(period_s, error)) return false;
  std::string sub;
  if (!A.IsValid(&sub)) {
    if (error) *error = "A." + sub;
    return false;
  }
  if (E) {
    if (!E->IsValid(&sub)) {
      if (error) *error = "E." + sub;
      return false;
    }
    if (E->mean.rows() != A.mean.rows()) {
      if (error) *error = "E and A must have the same size";
      return false;
    }
  }
  return true;
}

bool CallablePeriodicSystem::IsValid(std::string* error) const {
  if (!CheckPeriod(period_s, error)) return false;
  if (num_states <= 0) {
    if (error) *error = "num_states must be > 0";
    return false;
  }
  if (!evaluate) {
    if (error) *error = "evaluate must be set";
    return false;
  }
  if (mean_E && !CheckMatrix(*mean_E, num_states, "mean_E", error)) return false;
  if (mean_A && !CheckMatrix(*mean_A, num_states, "mean_A", error)) return false;
  if (mean_E.has_value() != mean_A.has_value()) {
    if (error) *error = "mean_E and mean_A must be given together";
    return false;
  }
  return true;
}

PreparedSystem::PreparedSystem(const PeriodicSystem& system) {
  std::string error;
  DESIGN_THROW_UNLESS(system.IsValid(&error), "PeriodicSystem: " + error);
  n_ = system.num_states();
  period_s_ = system.period_s;
  const FourierMatrix identity{Eigen::MatrixXd::Identity(n_, n_), {}};
  const FourierMatrix& e = system.E ? *system.E : identity;
  const FourierMatrix& a = system.A;

  // Harmonic orders that carry a non-zero coefficient; their gcd is the period multiplicity.
  int g = 0;
  auto note = [&](const MatrixHarmonic& h) {
    if (!IsZero(h.sine) || !IsZero(h.cosine)) {
      g = std::gcd(g, h.order);
      max_order_ = std::max(max_order_, h.order);
    }
  };
  for (const auto& h : a.harmonics) note(h);
  for (const auto& h : e.harmonics) note(h);
  constant_ = (g == 0);
  multiplicity_ = constant_ ? 1 : g;
  max_order_ = constant_ ? 0 : max_order_ / multiplicity_;

  // Rows where E differs from the identity (any coefficient), and rows where A varies.
  std::vector<char> row_e(n_, 0), row_a(n_, 0);
  for (int i = 0; i < n_; ++i) {
    Eigen::RowVectorXd unit = Eigen::RowVectorXd::Zero(n_);
    unit(i) = 1.0;
    if (e.mean.row(i) != unit) row_e[i] = 1;
    for (const auto& h : e.harmonics) {
      if ((h.sine.size() && !(h.sine.row(i).array() == 0.0).all()) ||
          (h.cosine.size() && !(h.cosine.row(i).array() == 0.0).all()))
        row_e[i] = 1;
    }
    for (const auto& h : a.harmonics) {
      if ((h.sine.size() && !(h.sine.row(i).array() == 0.0).all()) ||
          (h.cosine.size() && !(h.cosine.row(i).array() == 0.0).all()))
        row_a[i] = 1;
    }
  }
  // Internal order: E rows, then the other varying A rows, then constant identity rows.
  for (int i = 0; i < n_; ++i)
    if (row_e[i]) perm_.push_back(i);
  re_ = static_cast<int>(perm_.size());
  for (int i = 0; i < n_; ++i)
    if (!row_e[i] && row_a[i]) perm_.push_back(i);
  r_ = constant_ ? 0 : static_cast<int>(perm_.size());
  for (int i = 0; i < n_; ++i)
    if (!row_e[i] && !row_a[i]) perm_.push_back(i);

  auto permute_series = [&](const FourierMatrix& m) {
    FourierMatrix out{Permute(m.mean, perm_), {}};
    for (const auto& h : m.harmonics) {
      if (IsZero(h.sine) && IsZero(h.cosine)) continue;
      out.harmonics.push_back(
          {h.order / multiplicity_, Permute(h.sine, perm_), Permute(h.cosine, perm_)});
    }
    return out;
  };
  e_perm_ = permute_series(e);
  a_perm_ = permute_series(a);
  if (re_ < n_) {
    e_coupled_ = !IsZero(e_perm_.mean.topRightCorner(re_, n_ - re_));
    for (const auto& h : e_perm_.harmonics) {
      if (h.sine.size() && !IsZero(h.sine.topRightCorner(re_, n_ - re_))) e_coupled_ = true;
      if (h.cosine.size() && !IsZero(h.cosine.topRightCorner(re_, n_ - re_))) e_coupled_ = true;
    }
  }
  l_ = ExplicitForm(e_perm_.mean, a_perm_.mean, re_, "PeriodicSystem");
  balance_ = Eigen::VectorXd::Ones(n_);

  const bool e_varies = !e_perm_.harmonics.empty();
  kind_ = e_varies ? Kind::kDescriptorFourier : Kind::kExplicitFourier;
  if (!e_varies) {
    for (const auto& h : a_perm_.harmonics) {
      orders_.push_back(h.order);
      const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(n_, n_);
      const Eigen::MatrixXd s =
          ExplicitForm(e_perm_.mean, h.sine.size() ? h.sine : zero, re_, "PeriodicSystem");
      const Eigen::MatrixXd c =
          ExplicitForm(e_perm_.mean, h.cosine.size() ? h.cosine : zero, re_, "PeriodicSystem");
      p_sin_.push_back(s.topRows(r_));
      p_cos_.push_back(c.topRows(r_));
    }
    a_perm_.harmonics.clear();
  }
  Balance();
  if (kind_ == Kind::kExplicitFourier) {
    for (std::size_t k = 0; k < orders_.size(); ++k)
      p_norm_bound_ += InfNorm(p_sin_[k]) + InfNorm(p_cos_[k]);
  }
  Finish();
}

PreparedSystem::PreparedSystem(const CallablePeriodicSystem& system) {
  std::string error;
  DESIGN_THROW_UNLESS(system.IsValid(&error), "CallablePeriodicSystem: " + error);
  kind_ = Kind::kCallable;
  n_ = system.num_states;
  r_ = re_ = n_;
  period_s_ = system.period_s;
  multiplicity_ = 1;
  constant_ = false;
  max_order_ = 1;
  evaluator_ = system.evaluate;
  perm_.resize(n_);
  std::iota(perm_.begin(), perm_.end(), 0);
  Eigen::MatrixXd e0, a0;
  if (system.mean_E) {
    e0 = *system.mean_E;
    a0 = *system.mean_A;
  } else {
    constexpr int kSamples = 64;
    e0 = a0 = Eigen::MatrixXd::Zero(n_, n_);
    Eigen::MatrixXd e(n_, n_), a(n_, n_);
    for (int k = 0; k < kSamples; ++k) {
      e.setIdentity();
      a.setZero();
      evaluator_(period_s_ * k / kSamples, e, a);
      e0 += e / kSamples;
      a0 += a / kSamples;
    }
  }
  l_ = ExplicitForm(e0, a0, n_, "CallablePeriodicSystem");
  balance_ = Eigen::VectorXd::Ones(n_);
  Balance();
  Finish();
}

void PreparedSystem::Balance() {
  // Work in balanced coordinates z = D^-1 x: closed AMB loops mix metres and controller states
  // (||E^-1 A|| ~ 1e9 in SI units), and neither the eigen-solvers nor the step-count bound from
  // ||P|| are invariant under such scaling. D balances |L| + sum_s |P(t_s)| (8 samples): L
  // alone leaves a nearly flat family of balancings for chain-like second-order forms (D
  // differing by 400x gave the same ||D^-1 L D|| but a 35x larger ||D^-1 P D||). Powers of two
  // keep D^-1 E D, D^-1 A D exact and the identity rows of E intact.
  Eigen::MatrixXd magnitude = l_.cwiseAbs();
  if (r_ > 0) {
    Scratch scratch = MakeScratch();
    Eigen::MatrixXd p(r_, n_);
    constexpr int kSamples = 8;
    for (int k = 0; k < kSamples; ++k) {
      EvaluatePeriodicRows(base_period_s() * k / kSamples, &scratch, p);
      magnitude.topRows(r_) += p.cwiseAbs();
    }
  }
  balance_ = BalancingScale(magnitude);
  Similarity(balance_, &l_);
  Similarity(balance_, &e_perm_);
  Similarity(balance_, &a_perm_);
  for (auto* series : {&p_sin_, &p_cos_})
    for (Eigen::MatrixXd& m : *series) Similarity(balance_, &m);
}

void PreparedSystem::Finish() {
  if (kind_ == Kind::kExplicitFourier) return;
  // Sampled estimate of max ||P(t)||_inf where E^-1 makes P non-polynomial; a descriptor
  // system keeps the samples for its Fourier series.
  Scratch scratch = MakeScratch();
  constexpr int kSamples = 64;
  const bool keep = kind_ == Kind::kDescriptorFourier;
  std::vector<Eigen::MatrixXd> samples(keep ? kSamples : 1, Eigen::MatrixXd(r_, n_));
  for (int k = 0; k < kSamples; ++k) {
    Eigen::MatrixXd& p = samples[keep ? static_cast<std::size_t>(k) : 0];
    EvaluatePeriodicRows(base_period_s() * k / kSamples, &scratch, p);
    p_norm_bound_ = std::max(p_norm_bound_, InfNorm(p));
  }
  if (kind_ == Kind::kDescriptorFourier) {
    max_order_ = std::max(max_order_, 1);
    ConvertDescriptorToSeries(std::move(samples), &scratch);
  }
}

void PreparedSystem::ConvertDescriptorToSeries(std::vector<Eigen::MatrixXd> samples,
                                               Scratch* scratch) {
  // P(t) = E(t)^-1 A(t) - L is smooth and periodic but not a trigonometric polynomial: its
  // harmonics decay geometrically with the relative size of the E modulation. Sampled at M
  // points per base period, its discrete Fourier coefficients up to order K < M/4 are exact to
  // the aliasing of orders beyond M - K, so once the coefficients above K fall below
  // kSeriesTolerance of the largest, the series is P(t) to that accuracy and is evaluated as
  // a sum of K harmonics: no LU solve of the E rows per evaluation (a quarter of the step loop
  // at 100 states with AVX-512, docs/performance.md round 6). Checked at points between the
  // samples; a series that does not converge by M = kMaxSamples keeps the descriptor path.
  // `samples` holds P at j T / samples.size(); finer levels interleave new samples with them.
  constexpr double kSeriesTolerance = 1e-15;
  constexpr int kMaxSamples = 256;
  const double scale = std::max(p_norm_bound_, InfNorm(l_.topRows(r_)));
  if (!(scale > 0)) return;
  Eigen::MatrixXd p(r_, n_);
  for (int m = 32; m <= kMaxSamples; m *= 2) {
    while (static_cast<int>(samples.size()) < m) {
      const int have = static_cast<int>(samples.size());
      std::vector<Eigen::MatrixXd> finer(2 * static_cast<std::size_t>(have));
      for (int j = 0; j < have; ++j) {
        finer[2 * static_cast<std::size_t>(j)] = std::move(samples[static_cast<std::size_t>(j)]);
        EvaluatePeriodicRows(base_period_s() * (2 * j + 1) / (2 * have), scratch, p);
        finer[2 * static_cast<std::size_t>(j) + 1] = p;
      }
      samples = std::move(finer);
    }
    const int stride = static_cast<int>(samples.size()) / m;
    auto sample = [&](int j) -> const Eigen::MatrixXd& {
      return samples[static_cast<std::size_t>(j * stride)];
    };
    // Coefficients of orders 0 .. m/2 - 1 (p = a_0 + sum_k a_k cos k phi + b_k sin k phi).
    std::vector<Eigen::MatrixXd> cos_k, sin_k;
    double tail = 0.0;
    int order = 0;
    for (int k = 0; k < m / 2; ++k) {
      Eigen::MatrixXd c = Eigen::MatrixXd::Zero(r_, n_), sn = Eigen::MatrixXd::Zero(r_, n_);
      for (int j = 0; j < m; ++j) {
        const double phi = kTwoPi * k * j / m;
        c += std::cos(phi) * sample(j);
        sn += std::sin(phi) * sample(j);
      }
      c *= (k == 0 ? 1.0 : 2.0) / m;
      sn *= 2.0 / m;
      const double size = std::max(InfNorm(c), InfNorm(sn));
      if (k > m / 4) {
        tail = std::max(tail, size);
      } else if (size > kSeriesTolerance * scale) {
        order = k;
      }
      cos_k.push_back(std::move(c));
      sin_k.push_back(std::move(sn));
    }
    if (tail > kSeriesTolerance * scale) continue;  // not resolved by m samples
    std::vector<int> orders;
    std::vector<Eigen::MatrixXd> ps, pc;
    for (int k = 0; k <= order; ++k) {
      orders.push_back(k);
      ps.push_back(std::move(sin_k[static_cast<std::size_t>(k)]));
      pc.push_back(std::move(cos_k[static_cast<std::size_t>(k)]));
    }
    // Independent check between the samples, where the series is interpolating.
    double error = 0.0;
    for (int j = 0; j < 16; ++j) {
      const double t = base_period_s() * (j + 0.3819660112501051) / 16;
      EvaluatePeriodicRows(t, scratch, p);
      const double phase = kTwoPi * t / base_period_s();
      for (std::size_t k = 0; k < orders.size(); ++k) {
        p -= std::sin(orders[k] * phase) * ps[k] + std::cos(orders[k] * phase) * pc[k];
      }
      error = std::max(error, InfNorm(p));
    }
    if (error > 1e3 * kSeriesTolerance * scale) return;
    orders_ = std::move(orders);
    p_sin_ = std::move(ps);
    p_cos_ = std::move(pc);
    series_error_ = error / scale;
    descriptor_as_series_ = true;
    kind_ = Kind::kExplicitFourier;
    return;
  }
}

Eigen::MatrixXd PreparedSystem::ConstantPart() const {
  Eigen::MatrixXd out(n_, n_);
  InternalToUser(l_, out);
  return out;
}

void PreparedSystem::InternalToUser(const Eigen::Ref<const Eigen::MatrixXd>& internal,
                                    Eigen::Ref<Eigen::MatrixXd> user) const {
  DESIGN_DEMAND(internal.rows() == n_ && internal.cols() == n_ && user.rows() == n_ &&
                user.cols() == n_);
  for (int j = 0; j < n_; ++j)
    for (int i = 0; i < n_; ++i)
      user(perm_[i], perm_[j]) = internal(i, j) * (balance_(i) / balance_(j));
}

Eigen::MatrixXd PreparedSystem::FrozenExplicitMatrix(double phase_rad) const {
  Eigen::MatrixXd internal = l_;
  if (r_ > 0) {
    Scratch scratch = MakeScratch();
    Eigen::MatrixXd p(r_, n_);
    // Base phase g * psi corresponds to time t = (g psi / 2 pi) * T / g = psi T / (2 pi).
    const double t = std::fmod(phase_rad * multiplicity_ / kTwoPi, 1.0) * base_period_s();
    EvaluatePeriodicRows(t < 0 ? t + base_period_s() : t, &scratch, p);
    internal.topRows(r_) += p;
  }
  Eigen::MatrixXd out(n_, n_);
  InternalToUser(internal, out);
  return out;
}

PreparedSystem::Scratch PreparedSystem::MakeScratch() const {
  Scratch s;
  if (kind_ != Kind::kExplicitFourier) {
    s.e.resize(n_, n_);
    s.a.resize(n_, n_);
    s.y.resize(re_, n_);
    s.lu = Eigen::PartialPivLU<Eigen::MatrixXd>(re_);
  }
  return s;
}

bool PreparedSystem::ScratchFits(const Scratch& scratch) const {
  if (kind_ == Kind::kExplicitFourier) return true;
  return scratch.e.rows() == n_ && scratch.a.rows() == n_ && scratch.y.rows() == re_;
}

void PreparedSystem::EvaluatePeriodicRows(double t_s, Scratch* scratch,
                                          Eigen::Ref<Eigen::MatrixXd> out) const {
  DESIGN_DEMAND(out.rows() == r_ && out.cols() == n_);
  const double phase = kTwoPi * t_s / base_period_s();
  if (kind_ == Kind::kExplicitFourier) {
    out.setZero();
    for (std::size_t k = 0; k < orders_.size(); ++k) {
      out += std::sin(orders_[k] * phase) * p_sin_[k];
      out += std::cos(orders_[k] * phase) * p_cos_[k];
    }
    return;
  }
  DESIGN_DEMAND(scratch != nullptr && scratch->e.rows() == n_);
  Eigen::MatrixXd& e = scratch->e;
  Eigen::MatrixXd& a = scratch->a;
  if (kind_ == Kind::kCallable) {
    e.setIdentity();
    a.setZero();
    evaluator_(t_s, e, a);
    for (int j = 0; j < n_; ++j) {
      for (int i = 0; i < n_; ++i) {
        const double f = balance_(j) / balance_(i);
        e(i, j) *= f;
        a(i, j) *= f;
      }
    }
  } else {
    // Only rows 0..re of E and 0..r of A enter below (all of A if E couples to the rest).
    EvaluateTopRows(e_perm_, phase, re_, e);
    EvaluateTopRows(a_perm_, phase, e_coupled_ ? n_ : r_, a);
  }
  if (re_ > 0) {
    Eigen::MatrixXd& y = scratch->y;
    y = a.topRows(re_);
    if (e_coupled_) y.noalias() -= e.topRightCorner(re_, n_ - re_) * a.bottomRows(n_ - re_);
    scratch->lu.compute(e.topLeftCorner(re_, re_));
    out.topRows(re_).noalias() = scratch->lu.solve(y);
    out.topRows(re_) -= l_.topRows(re_);
  }
  if (r_ > re_)
    out.bottomRows(r_ - re_) = a.middleRows(re_, r_ - re_) - l_.middleRows(re_, r_ - re_);
}

}  // namespace design::floquet
