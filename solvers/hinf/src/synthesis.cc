#include "design/hinf/synthesis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "design/core/error.h"
#include "design/hinf/norm.h"
#include "slicot.h"

namespace design::hinf {
namespace {

using Complex = std::complex<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// Column rank of m is full when its smallest singular value is above √eps × the largest (the
// tolerance SB10PD applies to D12 and D21).
bool FullColumnRank(const Eigen::MatrixXd& m) {
  if (m.cols() == 0) return true;
  if (m.rows() < m.cols()) return false;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const auto& s = svd.singularValues();
  return s(0) > 0 && s(s.size() - 1) > std::sqrt(kEps) * s(0);
}

// One suboptimal design at gamma: SB10FD, then the closed loop formed and its poles computed
// here (Eigen). Not SB10AD (JOB = 4), which would do both in one call: in Debian's SLICOT 5.0
// its Parrott bound GAMAMN is read after it may have been overwritten (the first SVD's largest
// singular value sits at DWORK(IWS1), IWS1 = IWD1 + NP11*M1; the second SVD copies its matrix
// to IWD1 and works from IWS2 + min(NP1, M11), IWS2 = IWD1 + NP1*M11, which can reach IWS1),
// and it then refuses every gamma below a spurious bound: INFO = 6 below 67 on the two-mass
// test plant (NP11 = 2, M1 = 2, NP1 = 3, M11 = 1) whose optimum is 0.44 (Octave, with its newer
// SLICOT: 0.4425; tests/hinf/synthesis_test.cc).
struct Trial {
  int info{0};  ///< SB10FD's INFO, or 12: the central controller does not stabilise
  StateSpace controller;
  std::array<double, 4> rcond{{0, 0, 0, 0}};
  bool feasible() const { return info == 0; }
};

Trial TryGamma(const GeneralizedPlant& p, double gamma, double actol) {
  const int n = p.system.num_states(), m = p.system.num_inputs(), np = p.system.num_outputs();
  const int ncon = p.num_controls, nmeas = p.num_measurements;
  const int m2 = ncon, np2 = nmeas, m1 = m - m2, np1 = np - np2;
  const int nd1 = np1 - m2, nd2 = m1 - np2;
  // LDWORK: SB10FD's documented minimum, plus room for LAPACK's blocked algorithms ("for good
  // performance, LDWORK must generally be larger").
  const int lw1 = (n + np1 + 1) * (n + m2) + std::max(3 * (n + m2) + n + np1, 5 * (n + m2));
  const int lw2 = (n + np2) * (n + m1 + 1) + std::max(3 * (n + np2) + n + m1, 5 * (n + np2));
  const int lw3 = m2 + np1 * np1 + std::max({np1 * std::max(n, m1), 3 * m2 + np1, 5 * m2});
  const int lw4 = np2 + m1 * m1 + std::max({std::max(n, np1) * m1, 3 * np2 + m1, 5 * np2});
  const int lw5 =
      2 * n * n + n * (m + np) +
      std::max(
          {1, m * m + std::max(2 * m1, 3 * n * n + std::max(n * m, 10 * n * n + 12 * n + 5)),
           np * np + std::max(2 * np1, 3 * n * n + std::max(n * np, 10 * n * n + 12 * n + 5))});
  const int lw6 =
      2 * n * n + n * (m + np) +
      std::max(
          1, m2 * np2 + np2 * np2 + m2 * m2 +
                 std::max(
                     {nd1 * nd1 + std::max(2 * nd1, (nd1 + nd2) * np2),
                      nd2 * nd2 + std::max(2 * nd2, nd2 * m2), 3 * n,
                      n * (2 * np2 + m2) +
                          std::max(2 * n * m2,
                                   m2 * np2 + std::max(m2 * m2 + 3 * m2,
                                                       np2 * (2 * np2 + m2 + std::max(np2, n))))}));
  const int minwrk =
      n * m + np * (n + m) + m2 * m2 + np2 * np2 + std::max({1, lw1, lw2, lw3, lw4, lw5, lw6});
  const int ldwork = minwrk + 64 * (2 * n + m + np);
  const int liwork = std::max(2 * std::max({n, m1, np1, m2, np2}), n * n);
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<int> iwork(static_cast<std::size_t>(std::max(1, liwork)));
  std::vector<int> bwork(static_cast<std::size_t>(std::max(1, 2 * n)));
  Trial t;
  StateSpace& k = t.controller;
  k.A.resize(n, n);
  k.B.resize(n, nmeas);
  k.C.resize(ncon, n);
  k.D.resize(ncon, nmeas);
  const int lda = n, ldb = n, ldc = np, ldd = np, ldak = n, ldbk = n, ldck = ncon, lddk = ncon;
  const double tol = 0.0;  // SB10PD's default sqrt(eps)
  // Copies: the arrays are documented as input, but nothing here depends on SLICOT keeping that.
  const Eigen::MatrixXd a = p.system.A, b = p.system.B, c = p.system.C, d = p.system.D;
  sb10fd_(&n, &m, &np, &ncon, &nmeas, &gamma, a.data(), &lda, b.data(), &ldb, c.data(), &ldc,
          d.data(), &ldd, k.A.data(), &ldak, k.B.data(), &ldbk, k.C.data(), &ldck, k.D.data(),
          &lddk, t.rcond.data(), &tol, iwork.data(), dwork.data(), &ldwork, bwork.data(), &t.info);
  if (t.info != 0) return t;
  // Admissible means stabilising too (the Riccati conditions imply it in exact arithmetic;
  // near the optimum the central controller's loop is checked, as SB10AD does).
  if (!k.IsValid(nullptr) || !(SpectralAbscissa(LowerLft(p, k).A) < actol)) t.info = 12;
  return t;
}

// INFO 1-5 do not depend on gamma: they are properties of the plant.
bool Structural(int info) { return (info >= 1 && info <= 5) || info < 0; }

std::string StructuralMessage(int info) {
  switch (info) {
    case 1:
      return "SB10FD INFO = 1: [A - jwI, B2; C1, D12] loses column rank at some frequency w "
             "(a zero of the control-to-performance channel on the imaginary axis, e.g. an "
             "integrator or undamped mode the performance outputs cannot see): move the "
             "weights' poles off the axis or add performance outputs on those states";
    case 2:
      return "SB10FD INFO = 2: [A - jwI, B1; C2, D21] loses row rank at some frequency w (a "
             "zero of the disturbance-to-measurement channel on the imaginary axis): add "
             "disturbances that excite those states or move the weights' poles off the axis";
    case 3:
      return "D12 has not full column rank (no penalty on some control "
             "input): use Regularization::kAutomatic (control_weight) or add control weights";
    case 4:
      return "D21 has not full row rank (some measurement is noise-free): "
             "use Regularization::kAutomatic (measurement_noise_weight) or add sensor noise";
    case 5:
      return "SB10FD INFO = 5: an SVD did not converge (badly scaled plant?): scale the plant";
    default:
      return "SB10FD INFO = " + std::to_string(info) + ": illegal argument (a bug here)";
  }
}

// PBH test: every eigenvalue with Re >= 0 must be controllable from B2 (observable from C2).
bool Stabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, std::string* which) {
  const Eigen::Index n = A.rows();
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  const double scale = std::max(1.0, std::max(A.norm(), B.norm()));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex lam = es.eigenvalues()(i);
    if (lam.real() < -1e-12 * scale) continue;
    Eigen::MatrixXcd M(n, n + B.cols());
    M << A.cast<Complex>() - lam * Eigen::MatrixXcd::Identity(n, n), B.cast<Complex>();
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
    if (svd.singularValues()(n - 1) <= 1e-10 * scale) {
      *which = "(" + Num(lam.real()) + (lam.imag() >= 0 ? " + " : " - ") +
               Num(std::abs(lam.imag())) + "j)";
      return false;
    }
  }
  return true;
}

GeneralizedPlant Regularize(const GeneralizedPlant& p, double eps_u, double eps_w) {
  const int n = p.system.num_states(), m1 = p.num_disturbances(), m2 = p.num_controls,
            p1 = p.num_performance(), p2 = p.num_measurements;
  const int ru = eps_u > 0 ? m2 : 0, rw = eps_w > 0 ? p2 : 0;
  Eigen::MatrixXd B1 = Eigen::MatrixXd::Zero(n, m1 + rw);
  B1.leftCols(m1) = p.B1();
  Eigen::MatrixXd C1 = Eigen::MatrixXd::Zero(p1 + ru, n);
  C1.topRows(p1) = p.C1();
  Eigen::MatrixXd D11 = Eigen::MatrixXd::Zero(p1 + ru, m1 + rw);
  D11.topLeftCorner(p1, m1) = p.D11();
  Eigen::MatrixXd D12 = Eigen::MatrixXd::Zero(p1 + ru, m2);
  D12.topRows(p1) = p.D12();
  if (ru) D12.bottomRows(ru) = eps_u * Eigen::MatrixXd::Identity(m2, m2);
  Eigen::MatrixXd D21 = Eigen::MatrixXd::Zero(p2, m1 + rw);
  D21.leftCols(m1) = p.D21();
  if (rw) D21.rightCols(rw) = eps_w * Eigen::MatrixXd::Identity(p2, p2);
  return MakeGeneralizedPlant(p.system.A, B1, p.B2(), C1, p.C2(), D11, D12, D21, p.D22());
}

// Parrott's bound at one G (blocks of the full transfer matrix).
double ParrottBound(const Eigen::MatrixXcd& g, int p1, int m1) {
  const Eigen::Index m2 = g.cols() - m1, p2 = g.rows() - p1;
  const Eigen::MatrixXcd G11 = g.topLeftCorner(p1, m1), G12 = g.topRightCorner(p1, m2),
                         G21 = g.bottomLeftCorner(p2, m1);
  auto range_projector = [](const Eigen::MatrixXcd& M) {  // onto range(M)
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M, Eigen::ComputeFullU);
    const auto& s = svd.singularValues();
    Eigen::Index r = 0;
    while (r < s.size() && s(r) > 1e-10 * std::max(s(0), 1e-300)) ++r;
    const Eigen::MatrixXcd U = svd.matrixU().leftCols(r);
    return Eigen::MatrixXcd(U * U.adjoint());
  };
  const Eigen::MatrixXcd Pz =
      Eigen::MatrixXcd::Identity(p1, p1) - range_projector(G12);  // ⊥ range(G12)
  const Eigen::MatrixXcd Pw =
      Eigen::MatrixXcd::Identity(m1, m1) - range_projector(G21.adjoint());  // ⊥ row space
  auto smax = [](const Eigen::MatrixXcd& M) {
    if (M.size() == 0) return 0.0;
    return Eigen::JacobiSVD<Eigen::MatrixXcd>(M).singularValues()(0);
  };
  return std::max(smax(Pz * G11), smax(G11 * Pw));
}

}  // namespace

bool HinfSynthesisOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(relative_tolerance > 0 && relative_tolerance < 1)) {
    return fail("relative_tolerance must be in (0, 1)");
  }
  if (!(initial_gamma >= 0 && std::isfinite(initial_gamma))) {
    return fail("initial_gamma must be >= 0 (0: automatic)");
  }
  if (!(max_gamma > 0 && std::isfinite(max_gamma))) return fail("max_gamma must be > 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(stability_margin_per_s >= 0 && std::isfinite(stability_margin_per_s))) {
    return fail("stability_margin_per_s must be >= 0");
  }
  if (!(control_weight > 0 && std::isfinite(control_weight))) {
    return fail("control_weight must be > 0");
  }
  if (!(measurement_noise_weight > 0 && std::isfinite(measurement_noise_weight))) {
    return fail("measurement_noise_weight must be > 0");
  }
  if (num_bound_frequencies < 0) return fail("num_bound_frequencies must be >= 0");
  return true;
}

std::string StatusName(SynthesisStatus s) {
  switch (s) {
    case SynthesisStatus::kOk:
      return "ok";
    case SynthesisStatus::kNotConverged:
      return "not_converged";
    case SynthesisStatus::kInfeasible:
      return "infeasible";
    case SynthesisStatus::kNotStabilizable:
      return "not_stabilizable";
    case SynthesisStatus::kRankCondition:
      return "rank_condition";
    default:
      return "failed";
  }
}

std::string HinfSynthesisResult::BriefReport() const {
  return StatusName(status) + ": gamma = " + Num(gamma) + " (infeasible below " + Num(gamma_lower) +
         "), " + std::to_string(iterations) + " SB10FD calls";
}

double GammaLowerBound(const GeneralizedPlant& plant, int num_frequencies) {
  const int p1 = plant.num_performance(), m1 = plant.num_disturbances();
  double bound = ParrottBound(plant.system.D.cast<Complex>(), p1, m1);  // ω = ∞
  const Eigen::MatrixXd& A = plant.system.A;
  const Eigen::Index n = A.rows();
  std::vector<double> w{0.0};
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = std::abs(es.eigenvalues()(i));
    if (r > 0) {
      lo = std::min(lo, r);
      hi = std::max(hi, r);
      w.push_back(std::abs(es.eigenvalues()(i).imag()));
    }
  }
  if (hi > 0 && num_frequencies > 0) {
    for (int k = 0; k < num_frequencies; ++k) {
      const double t = num_frequencies == 1 ? 0.5 : static_cast<double>(k) / (num_frequencies - 1);
      w.push_back(lo * std::pow(hi / lo, t));
    }
  }
  for (const double omega : w) {
    Eigen::MatrixXcd M = -A.cast<Complex>();
    M.diagonal().array() += Complex(0.0, omega);
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(M);
    if (!(lu.rcond() > 1e-12)) continue;  // at (or next to) a pole on the axis: skip
    const Eigen::MatrixXcd g =
        plant.system.D.cast<Complex>() +
        plant.system.C.cast<Complex>() * lu.solve(plant.system.B.cast<Complex>());
    if (!g.allFinite()) continue;
    bound = std::max(bound, ParrottBound(g, p1, m1));
  }
  return bound;
}

namespace {

// Checks A1, regularises, and fills r's plant fields; false (with r's status) when no gamma
// can succeed.
bool Prepare(const GeneralizedPlant& plant, const HinfSynthesisOptions& options,
             HinfSynthesisResult* out, GeneralizedPlant* regularized) {
  std::string error;
  DESIGN_THROW_UNLESS(plant.IsValid(&error), "SynthesizeHinf: plant: " + error);
  DESIGN_THROW_UNLESS(options.IsValid(&error), "SynthesizeHinf: options: " + error);
  HinfSynthesisResult& r = *out;
  r.initial_gamma_given = options.initial_gamma;

  // Assumption A1 first: no gamma can help an unstabilisable or undetectable plant.
  std::string mode;
  if (!Stabilizable(plant.system.A, plant.B2(), &mode)) {
    r.status = SynthesisStatus::kNotStabilizable;
    r.message = "(A, B2) is not stabilisable: the mode lambda = " + mode +
                " is not reachable from the control inputs; add an actuator that acts on it";
    return false;
  }
  if (!Stabilizable(plant.system.A.transpose(), plant.C2().transpose(), &mode)) {
    r.status = SynthesisStatus::kNotStabilizable;
    r.message = "(C2, A) is not detectable: the mode lambda = " + mode +
                " is not seen by the measurements; add a sensor that sees it";
    return false;
  }

  // Regularisation of D12 = 0 / D21 = 0 plants.
  const bool d12_ok = FullColumnRank(plant.D12());
  const bool d21_ok = FullColumnRank(plant.D21().transpose());
  double eps_u = 0, eps_w = 0;
  if (options.regularization == Regularization::kAlways ||
      (options.regularization == Regularization::kAutomatic && !d12_ok)) {
    eps_u = options.control_weight;
  }
  if (options.regularization == Regularization::kAlways ||
      (options.regularization == Regularization::kAutomatic && !d21_ok)) {
    eps_w = options.measurement_noise_weight;
  }
  *regularized = (eps_u > 0 || eps_w > 0) ? Regularize(plant, eps_u, eps_w) : plant;
  const GeneralizedPlant& p = *regularized;
  r.synthesized_plant = p;
  r.control_weight_used = eps_u;
  r.measurement_noise_weight_used = eps_w;
  // Checked here, before any gamma, so that the message names the cure (SB10FD's INFO 3, 4
  // would say the same after the first call).
  if (!FullColumnRank(p.D12())) {
    r.status = SynthesisStatus::kRankCondition;
    r.message = StructuralMessage(3);
    return false;
  }
  if (!FullColumnRank(p.D21().transpose())) {
    r.status = SynthesisStatus::kRankCondition;
    r.message = StructuralMessage(4);
    return false;
  }
  return true;
}

void Finish(const GeneralizedPlant& plant, Trial&& best, HinfSynthesisResult* r) {
  r->controller = std::move(best.controller);
  r->rcond = best.rcond;
  r->closed_loop = LowerLft(plant, r->controller);
  r->closed_loop_spectral_abscissa = SpectralAbscissa(r->closed_loop.A);
}

}  // namespace

HinfSynthesisResult SynthesizeHinfAtGamma(const GeneralizedPlant& plant, double gamma,
                                          const HinfSynthesisOptions& options) {
  DESIGN_THROW_UNLESS(gamma > 0 && std::isfinite(gamma),
                      "SynthesizeHinfAtGamma: gamma must be > 0");
  HinfSynthesisResult r;
  GeneralizedPlant p;
  if (!Prepare(plant, options, &r, &p)) return r;
  const double actol = -std::max(options.stability_margin_per_s, kEps);
  r.initial_gamma_used = gamma;
  Trial t = TryGamma(p, gamma, actol);
  r.iterations = 1;
  if (!t.feasible()) {
    r.status = Structural(t.info) ? (t.info == 5 || t.info < 0 ? SynthesisStatus::kFailed
                                                               : SynthesisStatus::kRankCondition)
                                  : SynthesisStatus::kInfeasible;
    r.message = Structural(t.info)
                    ? StructuralMessage(t.info)
                    : "gamma = " + Num(gamma) +
                          " is not achievable (SB10FD INFO = " + std::to_string(t.info) +
                          "): raise gamma";
    r.gamma_lower = gamma;
    return r;
  }
  r.gamma = gamma;
  Finish(plant, std::move(t), &r);
  r.status = SynthesisStatus::kOk;
  r.message = "suboptimal controller at gamma = " + Num(gamma);
  return r;
}

HinfSynthesisResult SynthesizeHinf(const GeneralizedPlant& plant,
                                   const HinfSynthesisOptions& options) {
  HinfSynthesisResult r;
  GeneralizedPlant p;
  if (!Prepare(plant, options, &r, &p)) return r;
  const double eps_u = r.control_weight_used, eps_w = r.measurement_noise_weight_used;
  const double actol = -std::max(options.stability_margin_per_s, kEps);

  // The bracket: a cheap lower bound, then the first feasible gamma.
  r.cheap_lower_bound = GammaLowerBound(p, options.num_bound_frequencies);
  double lower = r.cheap_lower_bound;
  double start = options.initial_gamma;
  if (start <= 0) {
    StateSpace g11{p.system.A, p.B1(), p.C1(), p.D11()};
    if (SpectralAbscissa(p.system.A) < 0) {
      const HinfNormResult nr = HinfNorm(g11);
      if (nr.ok()) start = std::max(nr.norm, lower) * (1.0 + 10 * options.relative_tolerance);
    }
    if (!(start > 0)) start = lower > 0 ? 4.0 * lower : 1.0;
  }
  start = std::min(start, options.max_gamma);
  r.initial_gamma_used = start;
  Trial best;
  double upper = start;
  for (;;) {
    if (r.iterations >= options.max_iterations) {
      r.status = SynthesisStatus::kNotConverged;
      r.message = "no feasible gamma found within max_iterations = " +
                  std::to_string(options.max_iterations);
      r.gamma_lower = lower;
      return r;
    }
    Trial t = TryGamma(p, upper, actol);
    ++r.iterations;
    if (t.feasible()) {
      best = std::move(t);
      break;
    }
    if (Structural(t.info)) {
      r.status =
          t.info == 5 || t.info < 0 ? SynthesisStatus::kFailed : SynthesisStatus::kRankCondition;
      r.message = StructuralMessage(t.info);
      return r;
    }
    lower = std::max(lower, upper);
    upper *= 4.0;
    if (upper > options.max_gamma) {
      r.status = SynthesisStatus::kInfeasible;
      r.gamma_lower = lower;
      r.message = "no stabilising controller with gamma <= max_gamma = " + Num(options.max_gamma) +
                  " (last SB10FD INFO = " + std::to_string(t.info) +
                  "): raise max_gamma, or check the plant's scaling";
      return r;
    }
  }
  // Geometric bisection between a proved-infeasible (or bound) lower end and a feasible upper.
  // A cheap bound above a feasible gamma can only be rounding: the bracket is then closed.
  lower = std::min(lower, upper);
  double work_lower = lower > 0 ? lower : upper * 1e-12;
  while (upper / work_lower - 1.0 > options.relative_tolerance &&
         r.iterations < options.max_iterations) {
    const double gamma = std::sqrt(upper * work_lower);
    Trial t = TryGamma(p, gamma, actol);
    ++r.iterations;
    if (t.feasible()) {
      upper = gamma;
      best = std::move(t);
    } else {
      work_lower = gamma;
      lower = std::max(lower, gamma);
    }
  }
  r.gamma = upper;
  r.gamma_lower = lower;
  Finish(plant, std::move(best), &r);
  const bool converged = upper / work_lower - 1.0 <= options.relative_tolerance;
  r.status = converged ? SynthesisStatus::kOk : SynthesisStatus::kNotConverged;
  r.message = (converged ? "gamma bracketed to " + Num(options.relative_tolerance)
                         : std::string("max_iterations reached")) +
              ": feasible at " + Num(upper) +
              (lower > 0 ? ", infeasible at " + Num(lower)
                         : ", feasible down to " + Num(work_lower) + " (no lower bound)");
  if (eps_u > 0 || eps_w > 0) {
    r.message += "; regularised (control_weight " + Num(eps_u) + ", measurement_noise_weight " +
                 Num(eps_w) + ")";
    if (options.report_regularization_effect) {
      HinfSynthesisOptions tenth = options;
      tenth.control_weight /= 10;
      tenth.measurement_noise_weight /= 10;
      tenth.report_regularization_effect = false;
      tenth.initial_gamma = 0;
      const HinfSynthesisResult sub = SynthesizeHinf(plant, tenth);
      if (sub.status == SynthesisStatus::kOk) {
        r.gamma_at_tenth_weights = sub.gamma;
        r.message += "; gamma at weights / 10: " + Num(sub.gamma);
      }
    }
  }
  return r;
}

}  // namespace design::hinf
