// The low-rank periodic part P(t) = W Y(t) and the ETDRK4 step on blocks of vectors through it.
#include <algorithm>
#include <cmath>
#include <utility>

#include "design/core/error.h"
#include "internal.h"

namespace design::floquet::internal {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

double InfNorm(const Eigen::MatrixXd& m) {
  return m.size() == 0 ? 0.0 : m.cwiseAbs().rowwise().sum().maxCoeff();
}

// The column space of `stacked` (r x many): QR with column pivoting, whose |R_ii| fall off at
// the numerical rank (an NCV chain: the coupling coordinates). The threshold is relative to
// max(||P||, ||L||), the scale of the series' own accuracy (1e-15 for a converted descriptor,
// PreparedSystem::descriptor_series_error) and of the coefficients a model builder drops
// (robust::ClosedLoopSystem zeroes entries below 1e-10 of the mean stiffness, which leaves a
// floor of singular values at 1e-12..1e-10 of it).
Eigen::MatrixXd ColumnSpace(const Eigen::MatrixXd& stacked, double tolerance, double scale) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(stacked);
  const Eigen::VectorXd diag = qr.matrixR().diagonal().cwiseAbs();
  const double top = diag.size() > 0 ? diag(0) : 0.0;
  int rank = 0;
  while (rank < diag.size() && diag(rank) > tolerance * std::max(top, scale)) ++rank;
  return qr.householderQ() * Eigen::MatrixXd::Identity(stacked.rows(), rank);
}

}  // namespace

void LowRankPeriodicPart::Evaluate(double t_s, double base_period_s,
                                   PreparedSystem::Scratch* scratch, Eigen::MatrixXd* rows,
                                   Eigen::Ref<Eigen::MatrixXd> y) const {
  if (sampled != nullptr) {
    sampled->EvaluatePeriodicRows(t_s, scratch, *rows);
    y.noalias() = w.transpose() * *rows;
    return;
  }
  const double phase = kTwoPi * t_s / base_period_s;
  y.setZero();
  for (std::size_t k = 0; k < orders.size(); ++k) {
    y += std::sin(orders[k] * phase) * sine[k];
    y += std::cos(orders[k] * phase) * cosine[k];
  }
}

bool FactorPeriodicPart(const PreparedSystem& system, double tolerance, LowRankPeriodicPart* out) {
  DESIGN_DEMAND(out != nullptr);
  // A callable system: every row active and no series, no structure to exploit.
  if (!system.has_periodic_series() && system.num_active_rows() == system.num_states())
    return false;
  const int n = system.num_states(), r = system.num_active_rows();
  const double scale = std::max(InfNorm(system.internal_constant_part().topRows(r)),
                                system.periodic_part_norm_bound());
  out->orders.clear();
  out->sine.clear();
  out->cosine.clear();
  out->sampled = nullptr;
  double error = 0.0;
  if (!system.has_periodic_series()) {
    // P(t) at 64 points per base period span its column space; checked between them.
    constexpr int kSamples = 64;
    const double tb = system.base_period_s();
    PreparedSystem::Scratch scratch = system.MakeScratch();
    Eigen::MatrixXd stacked(r, kSamples * n), rows(r, n);
    for (int j = 0; j < kSamples; ++j)
      system.EvaluatePeriodicRows(tb * j / kSamples, &scratch, stacked.middleCols(j * n, n));
    out->w = ColumnSpace(stacked, tolerance, scale);
    for (int j = 0; j < 16; ++j) {
      system.EvaluatePeriodicRows(tb * (j + 0.3819660112501051) / 16, &scratch, rows);
      error = std::max(error, InfNorm(rows - out->w * (out->w.transpose() * rows)));
    }
    out->sampled = &system;
    out->relative_error = scale > 0 ? error / scale : 0.0;
    return true;
  }
  const std::vector<Eigen::MatrixXd>& s = system.periodic_sine();
  const std::vector<Eigen::MatrixXd>& c = system.periodic_cosine();
  const int terms = static_cast<int>(s.size());
  Eigen::MatrixXd stacked(r, 2 * terms * n);
  for (int k = 0; k < terms; ++k) {
    stacked.middleCols(2 * k * n, n) = s[k];
    stacked.middleCols((2 * k + 1) * n, n) = c[k];
  }
  out->w = ColumnSpace(stacked, tolerance, scale);
  out->orders = system.periodic_orders();
  for (int k = 0; k < terms; ++k) {
    out->sine.push_back(out->w.transpose() * s[k]);
    out->cosine.push_back(out->w.transpose() * c[k]);
    error = std::max(error, InfNorm(s[k] - out->w * out->sine.back()));
    error = std::max(error, InfNorm(c[k] - out->w * out->cosine.back()));
  }
  out->relative_error = scale > 0 ? error / scale : 0.0;
  return true;
}

LowRankBlockStepper::LowRankBlockStepper(const PreparedSystem& system, const LowRankPeriodicPart& p,
                                         int block)
    : system_(system), p_(p), block_(block), scratch_(system.MakeScratch()) {
  const int n = system.num_states(), rho = p.rank();
  DESIGN_DEMAND(block >= 1 && p.w.rows() == system.num_active_rows());
  for (Eigen::MatrixXd* m : {&y0_, &ym_, &y1_}) m->resize(rho, n);
  rows_.resize(system.num_active_rows(), n);
  for (Eigen::MatrixXd* m : {&x_, &ex_, &a_, &b_, &c_}) m->resize(n, block);
  for (Eigen::MatrixXd* m : {&z0_, &za_, &zb_, &zc_}) m->resize(rho, block);
  stack_.resize(3 * rho, block);
}

void LowRankBlockStepper::SetFactors(const ExponentialFactors& f) {
  DESIGN_DEMAND(f.method() == Method::kExponentialRK4 && f.Matches(system_));
  const int r = system_.num_active_rows(), rho = p_.rank(), n = system_.num_states();
  const Eigen::MatrixXd& w = p_.w;
  g1_.noalias() = f.g1_ * w;
  g2_.noalias() = f.g2_ * w;
  g3_.resize(n, 2 * rho);
  g4_.resize(n, 3 * rho);
  for (int j = 0; j < 2; ++j)
    g3_.middleCols(j * rho, rho).noalias() = f.g3_.middleCols(j * r, r) * w;
  for (int j = 0; j < 3; ++j)
    g4_.middleCols(j * rho, rho).noalias() = f.g4_.middleCols(j * r, r) * w;
  factors_ = &f;
}

void LowRankBlockStepper::Apply(const Eigen::Ref<const Eigen::MatrixXd>& q,
                                Eigen::Ref<Eigen::MatrixXd> z) {
  DESIGN_DEMAND(factors_ != nullptr && q.cols() == block_ && z.cols() == block_);
  const ExponentialFactors& f = *factors_;
  const int rho = p_.rank(), steps = f.steps();
  const double h = f.step_s(), tb = system_.base_period_s();
  x_ = q;
  p_.Evaluate(0.0, tb, &scratch_, &rows_, y0_);
  for (int step = 0; step < steps; ++step) {
    const double t = step * h;
    p_.Evaluate(t + 0.5 * h, tb, &scratch_, &rows_, ym_);
    p_.Evaluate(step + 1 == steps ? 0.0 : t + h, tb, &scratch_, &rows_, y1_);
    // The dense StepKrogstad with P = W Y, applied to x: N(v) = W (Y v).
    z0_.noalias() = y0_ * x_;
    a_.noalias() = f.e_half_ * x_;
    a_.noalias() += g1_ * z0_;
    za_.noalias() = ym_ * a_;
    zc_ = za_ - z0_;
    b_ = a_;
    b_.noalias() += g2_ * zc_;
    zb_.noalias() = ym_ * b_;
    ex_.noalias() = f.e_full_ * x_;
    stack_.topRows(rho) = z0_;
    stack_.middleRows(rho, rho) = zb_ - z0_;
    c_ = ex_;
    c_.noalias() += g3_ * stack_.topRows(2 * rho);
    zc_.noalias() = y1_ * c_;
    stack_.middleRows(rho, rho) = za_ + zb_;
    stack_.bottomRows(rho) = zc_;
    x_ = ex_;
    x_.noalias() += g4_ * stack_;
    std::swap(y0_, y1_);
  }
  z = x_;
}

}  // namespace design::floquet::internal
