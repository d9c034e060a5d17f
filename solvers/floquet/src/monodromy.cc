#include "design/floquet/monodromy.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "design/core/error.h"
#include "internal.h"

namespace design::floquet {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kExponentialRK4:
      return "exponential_rk4";
    case Method::kLawson4:
      return "lawson4";
    case Method::kRungeKutta4:
      return "rk4";
    case Method::kDormandPrince54:
      return "dopri54";
    case Method::kMagnus4:
      return "magnus4";
    case Method::kAutomatic:
      return "automatic";
  }
  return "unknown";
}

namespace {
// Every method, in the order MethodNames() lists them.
constexpr Method kMethods[] = {Method::kAutomatic,   Method::kExponentialRK4,
                               Method::kMagnus4,     Method::kLawson4,
                               Method::kRungeKutta4, Method::kDormandPrince54};
}  // namespace

bool MethodFromName(const std::string& name, Method* method) {
  for (Method m : kMethods) {
    if (name == MethodName(m)) {
      *method = m;
      return true;
    }
  }
  if (name == "dormand_prince") {
    *method = Method::kDormandPrince54;
    return true;
  }
  return false;
}

const std::vector<std::string>& MethodNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (Method m : kMethods) v.emplace_back(MethodName(m));
    return v;
  }();
  return names;
}

bool DormandPrinceOptions::IsValid(std::string* error) const {
  if (!(relative_tolerance > 0.0)) {
    if (error) *error = "relative_tolerance must be > 0";
    return false;
  }
  if (!(absolute_tolerance > 0.0)) {
    if (error) *error = "absolute_tolerance must be > 0";
    return false;
  }
  if (max_steps <= 0) {
    if (error) *error = "max_steps must be > 0";
    return false;
  }
  return true;
}

ExponentialFactors::ExponentialFactors(const PreparedSystem& system, int steps, Method method)
    : steps_(steps), method_(method), base_period_s_(system.base_period_s()) {
  DESIGN_THROW_UNLESS(steps >= 1, "ExponentialFactors: steps must be >= 1");
  DESIGN_THROW_UNLESS(method != Method::kAutomatic,
                      "ExponentialFactors: kAutomatic is resolved by AnalyzeFloquet only");
  step_s_ = system.base_period_s() / steps;
  l_ = system.internal_constant_part();
  const int n = system.num_states(), r = system.num_active_rows();
  const double h = step_s_;
  if (method == Method::kExponentialRK4) {
    InitKrogstad(ComputePhiFunctions(l_ * (0.5 * h)), r);
  } else if (method == Method::kLawson4) {
    ExpmWorkspace ws(n);
    e_half_.resize(n, n);
    Expm(l_ * (0.5 * h), &ws, e_half_);
    e_full_.noalias() = e_half_ * e_half_;
    g1_ = (0.5 * h) * e_half_.leftCols(r);
    g2_ = h * e_half_.leftCols(r);
    g3_.resize(n, 2 * r);
    g3_ << (h / 6.0) * e_full_.leftCols(r), (h / 3.0) * e_half_.leftCols(r);
  }
}

ExponentialFactors::ExponentialFactors(const PreparedSystem& system, int steps,
                                       const PhiFunctions& half)
    : steps_(steps), method_(Method::kExponentialRK4), base_period_s_(system.base_period_s()) {
  DESIGN_THROW_UNLESS(steps >= 1, "ExponentialFactors: steps must be >= 1");
  const int n = system.num_states();
  for (const Eigen::MatrixXd& m : half.phi)
    DESIGN_THROW_UNLESS(m.rows() == n && m.cols() == n,
                        "ExponentialFactors: the phi-functions must be n x n");
  step_s_ = system.base_period_s() / steps;
  l_ = system.internal_constant_part();
  InitKrogstad(half, system.num_active_rows());
}

void ExponentialFactors::InitKrogstad(const PhiFunctions& half, int active) {
  const int n = static_cast<int>(l_.rows());
  const double h = step_s_;
  const PhiFunctions full = DoublePhiFunctions(half);
  e_half_ = half.phi[0];
  e_full_ = full.phi[0];
  g1_ = (0.5 * h) * half.phi[1].leftCols(active);
  g2_ = h * half.phi[2].leftCols(active);
  g3_.resize(n, 2 * active);
  g3_ << h * full.phi[1].leftCols(active), (2.0 * h) * full.phi[2].leftCols(active);
  g4_.resize(n, 3 * active);
  g4_ << h * (full.phi[1] - 3.0 * full.phi[2] + 4.0 * full.phi[3]).leftCols(active),
      h * (2.0 * full.phi[2] - 4.0 * full.phi[3]).leftCols(active),
      h * (4.0 * full.phi[3] - full.phi[2]).leftCols(active);
}

bool ExponentialFactors::Matches(const PreparedSystem& system) const {
  return steps_ > 0 && base_period_s_ == system.base_period_s() &&
         l_.rows() == system.num_states() && l_ == system.internal_constant_part();
}

MonodromyWorkspace::MonodromyWorkspace(const PreparedSystem& system)
    : n_(system.num_states()),
      r_(system.num_active_rows()),
      scratch_(system.MakeScratch()),
      expm_(system.num_states()) {
  for (Eigen::MatrixXd* m : {&p0_, &pm_, &p1_, &na_, &nb_, &nc_}) m->resize(r_, n_);
  stack2_.resize(2 * r_, n_);
  stack3_.resize(3 * r_, n_);
  for (Eigen::MatrixXd* m : {&a_, &b_, &c_, &u_, &x_, &y_, &err_}) m->resize(n_, n_);
  for (auto& k : k_) k.resize(n_, n_);
}

bool MonodromyWorkspace::Fits(const PreparedSystem& system) const {
  return n_ == system.num_states() && r_ == system.num_active_rows() &&
         system.ScratchFits(scratch_);
}

// The step loops; a friend of the factors and the workspace.
class MonodromyStepper {
 public:
  static void Exponential(const PreparedSystem& sys, const ExponentialFactors& f,
                          MonodromyWorkspace* w) {
    const int r = w->r_;
    const double h = f.step_s_;
    auto& x = w->x_;
    auto& y = w->y_;
    auto& u = w->u_;
    sys.EvaluatePeriodicRows(0.0, &w->scratch_, w->p0_);
    for (int step = 0; step < f.steps_; ++step) {
      const double t = step * h;
      sys.EvaluatePeriodicRows(t + 0.5 * h, &w->scratch_, w->pm_);
      sys.EvaluatePeriodicRows(step + 1 == f.steps_ ? 0.0 : t + h, &w->scratch_, w->p1_);
      if (r == 0) {
        u = f.e_full_;
      } else if (f.method_ == Method::kExponentialRK4) {
        StepKrogstad(f, w);
      } else {
        StepLawson(f, w, h);
      }
      if (step == 0) {
        x = u;
      } else {
        y.noalias() = u * x;
        std::swap(x, y);
      }
      std::swap(w->p0_, w->p1_);
    }
  }

  // ETDRK4-B, forming the step propagator U (rows 0..r of each N are the active rows).
  static void StepKrogstad(const ExponentialFactors& f, MonodromyWorkspace* w) {
    const int r = w->r_;
    auto &a = w->a_, &b = w->b_, &c = w->c_, &u = w->u_;
    auto &p0 = w->p0_, &pm = w->pm_, &p1 = w->p1_, &na = w->na_, &nb = w->nb_, &nc = w->nc_;
    a = f.e_half_;
    a.noalias() += f.g1_ * p0;
    na.noalias() = pm * a;
    nc = na - p0;  // scratch
    b = a;
    b.noalias() += f.g2_ * nc;
    nb.noalias() = pm * b;
    w->stack2_.topRows(r) = p0;
    w->stack2_.bottomRows(r) = nb - p0;
    c = f.e_full_;
    c.noalias() += f.g3_ * w->stack2_;
    nc.noalias() = p1 * c;
    w->stack3_.topRows(r) = p0;
    w->stack3_.middleRows(r, r) = na + nb;
    w->stack3_.bottomRows(r) = nc;
    u = f.e_full_;
    u.noalias() += f.g4_ * w->stack3_;
  }

  // Lawson RK4, forming U: X2 = e(I + h/2 P0), X3 = e + h/2 k2, X4 = e^2 + h e k3,
  // U = e^2 (I + h/6 P0) + h/3 e (k2 + k3) + h/6 k4 with e = exp(Lh/2).
  static void StepLawson(const ExponentialFactors& f, MonodromyWorkspace* w, double h) {
    const int r = w->r_;
    auto &x2 = w->a_, &x3 = w->b_, &x4 = w->c_, &u = w->u_;
    auto &p0 = w->p0_, &pm = w->pm_, &p1 = w->p1_, &k2 = w->na_, &k3 = w->nb_, &k4 = w->nc_;
    x2 = f.e_half_;
    x2.noalias() += f.g1_ * p0;
    k2.noalias() = pm * x2;
    x3 = f.e_half_;
    x3.topRows(r) += (0.5 * h) * k2;
    k3.noalias() = pm * x3;
    x4 = f.e_full_;
    x4.noalias() += f.g2_ * k3;
    k4.noalias() = p1 * x4;
    w->stack2_.topRows(r) = p0;
    w->stack2_.bottomRows(r) = k2 + k3;
    u = f.e_full_;
    u.noalias() += f.g3_ * w->stack2_;
    u.topRows(r) += (h / 6.0) * k4;
  }

  // Fourth-order Gauss–Magnus: Omega = h/2 (A1 + A2) + sqrt(3) h^2 / 12 [A2, A1] with
  // A_i = L + P_i. Only the top r rows of P_i are non-zero, so with D = P1 - P2
  //   [A2, A1] = [L, D] + [P2, P1] = L[:, :r] D - (D L on the top rows) + (P2[:, :r] P1 - P1[:, :r]
  //   P2
  // on the top rows), 2 n^2 r + 2 r^2 n multiply-adds instead of 2 n^3.
  static void Magnus4(const PreparedSystem& sys, int steps, MonodromyWorkspace* w) {
    const int r = w->r_;
    const double h = sys.base_period_s() / steps;
    const double node1 = 0.5 - std::sqrt(3.0) / 6.0, node2 = 0.5 + std::sqrt(3.0) / 6.0;
    const double kc = std::sqrt(3.0) / 12.0 * h * h;
    const Eigen::MatrixXd& l = sys.internal_constant_part();
    auto &omega = w->a_, &u = w->u_, &x = w->x_, &y = w->y_;
    auto &p1 = w->p0_, &p2 = w->p1_, &d = w->na_;
    for (int step = 0; step < steps; ++step) {
      const double t = step * h;
      if (r == 0) {
        omega = h * l;
      } else {
        sys.EvaluatePeriodicRows(t + node1 * h, &w->scratch_, p1);
        sys.EvaluatePeriodicRows(t + node2 * h, &w->scratch_, p2);
        d = p1 - p2;
        omega.noalias() = kc * (l.leftCols(r) * d);
        omega.topRows(r).noalias() -= kc * (d * l);
        omega.topRows(r).noalias() += kc * (p2.leftCols(r) * p1);
        omega.topRows(r).noalias() -= kc * (p1.leftCols(r) * p2);
        omega += h * l;
        omega.topRows(r) += (0.5 * h) * (p1 + p2);
      }
      Expm(omega, &w->expm_, u);
      if (step == 0) {
        x = u;
      } else {
        y.noalias() = u * x;
        std::swap(x, y);
      }
    }
  }

  // out = (L + P(t)) y with P's active rows evaluated into w->pm_.
  static void Rhs(const PreparedSystem& sys, MonodromyWorkspace* w, double t,
                  const Eigen::MatrixXd& yin, Eigen::MatrixXd& out) {
    const int r = w->r_;
    out.noalias() = sys.internal_constant_part() * yin;
    if (r > 0) {
      sys.EvaluatePeriodicRows(std::fmod(t, sys.base_period_s()), &w->scratch_, w->pm_);
      out.topRows(r).noalias() += w->pm_ * yin;
    }
  }

  static void RungeKutta4(const PreparedSystem& sys, int steps, MonodromyWorkspace* w) {
    const double h = sys.base_period_s() / steps;
    auto& x = w->x_;
    auto& y = w->y_;
    auto* k = w->k_;
    x.setIdentity();
    for (int s = 0; s < steps; ++s) {
      const double t = s * h;
      Rhs(sys, w, t, x, k[0]);
      y = x + (0.5 * h) * k[0];
      Rhs(sys, w, t + 0.5 * h, y, k[1]);
      y = x + (0.5 * h) * k[1];
      Rhs(sys, w, t + 0.5 * h, y, k[2]);
      y = x + h * k[2];
      Rhs(sys, w, t + h, y, k[3]);
      x += (h / 6.0) * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
    }
  }

  static MonodromyInfo DormandPrince(const PreparedSystem& sys, const DormandPrinceOptions& o,
                                     MonodromyWorkspace* w) {
    // Butcher tableau of DOPRI5 (Hairer-Norsett-Wanner I, Table II.5.2).
    static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    static constexpr double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45,
                            a42 = -56.0 / 15, a43 = 32.0 / 9, a51 = 19372.0 / 6561,
                            a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729,
                            a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                            a64 = 49.0 / 176, a65 = -5103.0 / 18656, b1 = 35.0 / 384,
                            b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                            b6 = 11.0 / 84;
    static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                            e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
    const double tb = sys.base_period_s();
    auto& x = w->x_;
    auto& y = w->y_;
    auto* k = w->k_;
    auto& err = w->err_;
    MonodromyInfo info;
    x.setIdentity();
    double t = 0.0;
    double h = tb / 1000.0;
    Rhs(sys, w, t, x, k[0]);
    int total = 0;
    while (t < tb) {
      if (++total > o.max_steps) {
        info.ok = false;
        return info;
      }
      const bool last = t + h >= tb * (1.0 - 1e-14);
      if (last) h = tb - t;
      y = x + h * a21 * k[0];
      Rhs(sys, w, t + c2 * h, y, k[1]);
      y = x + h * (a31 * k[0] + a32 * k[1]);
      Rhs(sys, w, t + c3 * h, y, k[2]);
      y = x + h * (a41 * k[0] + a42 * k[1] + a43 * k[2]);
      Rhs(sys, w, t + c4 * h, y, k[3]);
      y = x + h * (a51 * k[0] + a52 * k[1] + a53 * k[2] + a54 * k[3]);
      Rhs(sys, w, t + c5 * h, y, k[4]);
      y = x + h * (a61 * k[0] + a62 * k[1] + a63 * k[2] + a64 * k[3] + a65 * k[4]);
      Rhs(sys, w, t + h, y, k[5]);
      y = x + h * (b1 * k[0] + b3 * k[2] + b4 * k[3] + b5 * k[4] + b6 * k[5]);
      Rhs(sys, w, last ? 0.0 : t + h, y, k[6]);
      err = h * (e1 * k[0] + e3 * k[2] + e4 * k[3] + e5 * k[4] + e6 * k[5] + e7 * k[6]);
      double sum = 0.0;
      for (Eigen::Index j = 0; j < x.cols(); ++j) {
        for (Eigen::Index i = 0; i < x.rows(); ++i) {
          const double sc = o.absolute_tolerance +
                            o.relative_tolerance * std::max(std::abs(x(i, j)), std::abs(y(i, j)));
          const double q = err(i, j) / sc;
          sum += q * q;
        }
      }
      const double norm = std::sqrt(sum / static_cast<double>(x.size()));
      if (!std::isfinite(norm)) {
        info.ok = false;
        return info;
      }
      const double factor = std::clamp(0.9 * std::pow(std::max(norm, 1e-300), -0.2), 0.2, 5.0);
      if (norm <= 1.0) {
        t = last ? tb : t + h;
        std::swap(x, y);
        std::swap(k[0], k[6]);
        ++info.steps;
        h *= std::min(factor, 5.0);
      } else {
        ++info.rejected_steps;
        h *= std::min(factor, 1.0);
      }
    }
    return info;
  }

  static const Eigen::MatrixXd& Result(const MonodromyWorkspace* w) { return w->x_; }

  static void Check(const PreparedSystem& sys, MonodromyWorkspace* w,
                    const Eigen::Ref<Eigen::MatrixXd>& phi) {
    DESIGN_THROW_UNLESS(w != nullptr && w->Fits(sys),
                        "ComputeMonodromy: the workspace was not built for this system");
    DESIGN_THROW_UNLESS(phi.rows() == sys.num_states() && phi.cols() == sys.num_states(),
                        "ComputeMonodromy: phi must be n x n");
  }
};

namespace internal {

MonodromyInfo InternalMonodromy(const PreparedSystem& system, Method method,
                                const ExponentialFactors* factors, int steps,
                                const DormandPrinceOptions& dopri, MonodromyWorkspace* workspace,
                                Eigen::Ref<Eigen::MatrixXd> phi) {
  MonodromyStepper::Check(system, workspace, phi);
  MonodromyInfo info;
  if (method == Method::kDormandPrince54) {
    std::string error;
    DESIGN_THROW_UNLESS(dopri.IsValid(&error), "DormandPrinceOptions: " + error);
    info = MonodromyStepper::DormandPrince(system, dopri, workspace);
  } else if (method == Method::kRungeKutta4) {
    DESIGN_THROW_UNLESS(steps >= 1, "InternalMonodromy: steps must be >= 1");
    MonodromyStepper::RungeKutta4(system, steps, workspace);
    info.steps = steps;
  } else if (method == Method::kMagnus4) {
    DESIGN_THROW_UNLESS(steps >= 1, "InternalMonodromy: steps must be >= 1");
    MonodromyStepper::Magnus4(system, steps, workspace);
    info.steps = steps;
  } else {
    DESIGN_DEMAND(factors != nullptr && factors->method() == method);
    DESIGN_THROW_UNLESS(factors->Matches(system),
                        "ComputeMonodromy: the exponential factors were built for a different "
                        "constant part or period");
    MonodromyStepper::Exponential(system, *factors, workspace);
    info.steps = factors->steps();
  }
  phi = MonodromyStepper::Result(workspace);
  info.ok = info.ok && phi.allFinite();
  return info;
}

}  // namespace internal

MonodromyInfo ComputeMonodromy(const PreparedSystem& system, const ExponentialFactors& factors,
                               MonodromyWorkspace* workspace, Eigen::Ref<Eigen::MatrixXd> phi,
                               const DormandPrinceOptions& dopri) {
  if (factors.method() == Method::kDormandPrince54)
    return ComputeMonodromyDormandPrince(system, dopri, workspace, phi);
  if (factors.method() == Method::kRungeKutta4)
    return ComputeMonodromyRungeKutta4(system, factors.steps(), workspace, phi);
  if (factors.method() == Method::kMagnus4)
    return ComputeMonodromyMagnus4(system, factors.steps(), workspace, phi);
  MonodromyStepper::Check(system, workspace, phi);
  DESIGN_THROW_UNLESS(factors.Matches(system),
                      "ComputeMonodromy: the exponential factors were built for a different "
                      "constant part or period");
  MonodromyStepper::Exponential(system, factors, workspace);
  system.InternalToUser(MonodromyStepper::Result(workspace), phi);
  MonodromyInfo info;
  info.steps = factors.steps();
  info.ok = MonodromyStepper::Result(workspace).allFinite();
  return info;
}

namespace {

// The fixed-step methods that need no factors (RK4, Gauss-Magnus), in user coordinates.
MonodromyInfo FactorFreeMonodromy(const PreparedSystem& system, Method method, int steps,
                                  MonodromyWorkspace* workspace, Eigen::Ref<Eigen::MatrixXd> phi) {
  MonodromyStepper::Check(system, workspace, phi);
  DESIGN_THROW_UNLESS(
      steps >= 1, std::string("ComputeMonodromy (") + MethodName(method) + "): steps must be >= 1");
  if (method == Method::kMagnus4) {
    MonodromyStepper::Magnus4(system, steps, workspace);
  } else {
    MonodromyStepper::RungeKutta4(system, steps, workspace);
  }
  system.InternalToUser(MonodromyStepper::Result(workspace), phi);
  MonodromyInfo info;
  info.steps = steps;
  info.ok = MonodromyStepper::Result(workspace).allFinite();
  return info;
}

}  // namespace

MonodromyInfo ComputeMonodromyRungeKutta4(const PreparedSystem& system, int steps,
                                          MonodromyWorkspace* workspace,
                                          Eigen::Ref<Eigen::MatrixXd> phi) {
  return FactorFreeMonodromy(system, Method::kRungeKutta4, steps, workspace, phi);
}

MonodromyInfo ComputeMonodromyMagnus4(const PreparedSystem& system, int steps,
                                      MonodromyWorkspace* workspace,
                                      Eigen::Ref<Eigen::MatrixXd> phi) {
  return FactorFreeMonodromy(system, Method::kMagnus4, steps, workspace, phi);
}

MonodromyInfo ComputeMonodromyDormandPrince(const PreparedSystem& system,
                                            const DormandPrinceOptions& options,
                                            MonodromyWorkspace* workspace,
                                            Eigen::Ref<Eigen::MatrixXd> phi) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "DormandPrinceOptions: " + error);
  MonodromyStepper::Check(system, workspace, phi);
  MonodromyInfo info = MonodromyStepper::DormandPrince(system, options, workspace);
  system.InternalToUser(MonodromyStepper::Result(workspace), phi);
  return info;
}

}  // namespace design::floquet
