// NLopt behind the common interface, through its C API: every callback catches everything
// (StartEvaluator does) and asks NLopt to stop with nlopt_force_stop, so no exception unwinds
// through NLopt's C frames. One nlopt_opt per start, created and destroyed on the start's thread.

#include <nlopt.h>

#include <cmath>
#include <limits>
#include <memory>

#include "internal.h"

namespace design::optimize::internal {
namespace {

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using Opt = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

nlopt_algorithm ToNlopt(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kCobyla:
      return NLOPT_LN_COBYLA;
    case NloptAlgorithm::kBobyqa:
      return NLOPT_LN_BOBYQA;
    case NloptAlgorithm::kSbplx:
      return NLOPT_LN_SBPLX;
    case NloptAlgorithm::kDirectL:
      return NLOPT_GN_DIRECT_L;
    case NloptAlgorithm::kCrs2:
      return NLOPT_GN_CRS2_LM;
    case NloptAlgorithm::kIsres:
      return NLOPT_GN_ISRES;
    case NloptAlgorithm::kMlsl:
      return NLOPT_G_MLSL_LDS;
    case NloptAlgorithm::kSlsqp:
      return NLOPT_LD_SLSQP;
  }
  return NLOPT_LN_COBYLA;
}

bool NativeConstraints(NloptAlgorithm a) {
  return a == NloptAlgorithm::kCobyla || a == NloptAlgorithm::kIsres || a == NloptAlgorithm::kSlsqp;
}

struct Context {
  StartEvaluator* evaluator{nullptr};
  const OptimizeOptions* options{nullptr};
  nlopt_opt outer{nullptr};  // the object to force-stop (propagates to subsidiary solvers)
  int m{0};
  // The latest point's values, so the constraint callback at the same point costs nothing.
  Eigen::VectorXd last_u;
  double last_f{0.0};
  Eigen::VectorXd last_c;
  bool last_ok{false};
  Eigen::VectorXd grad_u;
  Eigen::VectorXd df;
  Eigen::MatrixXd dc;
  bool grad_ok{false};
};

// Values at u, applying the NaN policy. Returns false if NLopt must stop.
bool ValuesAt(Context* ctx, unsigned n, const double* u) {
  const Eigen::Map<const Eigen::VectorXd> uv(u, n);
  if (ctx->last_u.size() == static_cast<Eigen::Index>(n) && ctx->last_u == uv) return true;
  ctx->last_u = uv;
  ctx->grad_ok = false;
  ctx->last_ok = ctx->evaluator->Values(u, &ctx->last_f, &ctx->last_c);
  if (ctx->last_ok) return true;
  if (!ctx->evaluator->must_stop()) {  // a NaN/∞ evaluation
    if (ctx->options->driver.nan_policy == NanPolicy::kPenalty) {
      ctx->last_f = ctx->options->driver.nan_penalty;
      ctx->last_c.setConstant(ctx->m, ctx->options->driver.nan_penalty);
      return true;
    }
    ctx->evaluator->RequestStop(StopReason::kNan, "an evaluation returned NaN or infinity");
  }
  ctx->last_f = std::numeric_limits<double>::infinity();
  ctx->last_c.setConstant(ctx->m, std::numeric_limits<double>::infinity());
  nlopt_force_stop(ctx->outer);
  return false;
}

bool GradientsAt(Context* ctx, unsigned n, const double* u) {
  const Eigen::Map<const Eigen::VectorXd> uv(u, n);
  if (ctx->grad_ok && ctx->grad_u == uv) return true;
  ctx->grad_u = uv;
  ctx->grad_ok = ctx->evaluator->Gradients(u, &ctx->df, &ctx->dc);
  if (ctx->grad_ok) return true;
  if (!ctx->evaluator->must_stop()) {
    ctx->evaluator->RequestStop(StopReason::kNan,
                                "a finite-difference gradient returned NaN or infinity");
  }
  nlopt_force_stop(ctx->outer);
  return false;
}

double Objective(unsigned n, const double* u, double* grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  if (!ValuesAt(ctx, n, u)) return ctx->last_f;
  if (grad) {
    if (!GradientsAt(ctx, n, u)) {
      for (unsigned k = 0; k < n; ++k) grad[k] = 0.0;
      return ctx->last_f;
    }
    for (unsigned k = 0; k < n; ++k) grad[k] = ctx->df[k];
  }
  return ctx->last_f;
}

void Constraints(unsigned m, double* result, unsigned n, const double* u, double* grad,
                 void* data) {
  auto* ctx = static_cast<Context*>(data);
  ValuesAt(ctx, n, u);
  for (unsigned j = 0; j < m; ++j) result[j] = ctx->last_c[j];
  if (grad) {
    const bool ok = ctx->last_ok && GradientsAt(ctx, n, u);
    for (unsigned j = 0; j < m; ++j) {
      for (unsigned k = 0; k < n; ++k) grad[j * n + k] = ok ? ctx->dc(j, k) : 0.0;
    }
  }
}

void SetStops(nlopt_opt opt, const DriverOptions& d, unsigned n) {
  if (d.x_tolerance > 0.0) nlopt_set_xtol_abs1(opt, d.x_tolerance);
  if (d.f_tolerance > 0.0) nlopt_set_ftol_rel(opt, d.f_tolerance);
  (void)n;
}

Opt MakeAlgorithm(NloptAlgorithm algorithm, const OptimizeOptions& options, unsigned n) {
  const NloptOptions& o = options.driver.nlopt;
  Opt opt(nlopt_create(ToNlopt(algorithm), n));
  std::vector<double> lower(n, 0.0), upper(n, 1.0), step(n, o.initial_step);
  nlopt_set_lower_bounds(opt.get(), lower.data());
  nlopt_set_upper_bounds(opt.get(), upper.data());
  nlopt_set_initial_step(opt.get(), step.data());
  if (o.population > 0) nlopt_set_population(opt.get(), static_cast<unsigned>(o.population));
  SetStops(opt.get(), options.driver, n);
  if (algorithm == NloptAlgorithm::kMlsl) {
    Opt local = MakeAlgorithm(o.local_algorithm, options, n);
    nlopt_set_local_optimizer(opt.get(), local.get());  // NLopt copies it
  }
  return opt;
}

}  // namespace

void RunNloptStart(const Problem& problem, const OptimizeOptions& options,
                   StartEvaluator* evaluator, const Eigen::VectorXd& u0, std::uint64_t seed,
                   StartResult* result) {
  const unsigned n = static_cast<unsigned>(problem.space.num_continuous());
  const unsigned m = static_cast<unsigned>(problem.constraints.size());
  const NloptAlgorithm algorithm = options.driver.nlopt.algorithm;
  // NLopt's generator is thread-local: seeding it here, on the start's thread, makes stochastic
  // algorithms (CRS2, ISRES, MLSL) reproducible whatever the thread count.
  nlopt_srand(static_cast<unsigned long>(seed));

  Opt opt;
  if (m > 0 && !NativeConstraints(algorithm)) {
    opt.reset(nlopt_create(NLOPT_AUGLAG, n));
    std::vector<double> lower(n, 0.0), upper(n, 1.0);
    nlopt_set_lower_bounds(opt.get(), lower.data());
    nlopt_set_upper_bounds(opt.get(), upper.data());
    SetStops(opt.get(), options.driver, n);
    Opt local = MakeAlgorithm(algorithm, options, n);
    nlopt_set_local_optimizer(opt.get(), local.get());
  } else {
    opt = MakeAlgorithm(algorithm, options, n);
  }
  // Our own budget check (StartEvaluator) is authoritative; NLopt's maxeval is a backstop one
  // past it so that the reported reason is ours. MLSL needs a finite maxeval to stop at all.
  nlopt_set_maxeval(opt.get(), options.driver.max_evaluations + 1);
  if (options.driver.max_seconds > 0.0) nlopt_set_maxtime(opt.get(), options.driver.max_seconds);

  Context ctx;
  ctx.evaluator = evaluator;
  ctx.options = &options;
  ctx.outer = opt.get();
  ctx.m = static_cast<int>(m);
  ctx.last_c.setZero(m);
  nlopt_set_min_objective(opt.get(), &Objective, &ctx);
  if (m > 0) {
    std::vector<double> tol(m, options.driver.constraint_tolerance);
    nlopt_add_inequality_mconstraint(opt.get(), m, &Constraints, &ctx, tol.data());
  }

  std::vector<double> x(u0.data(), u0.data() + n);
  double f = 0.0;
  const nlopt_result code = nlopt_optimize(opt.get(), x.data(), &f);

  const char* name = ToString(algorithm);
  std::string prefix =
      std::string("NLopt ") + name + (m > 0 && !NativeConstraints(algorithm) ? " (in AUGLAG)" : "");
  if (evaluator->must_stop()) {
    switch (evaluator->stop_reason()) {
      case StopReason::kBudget:
        result->status = Status::kMaxEvaluations;
        break;
      case StopReason::kNan:
        result->status = Status::kNanEvaluation;
        break;
      case StopReason::kCancelled:
        result->status = Status::kCancelled;
        break;
      default:
        result->status = Status::kEvaluationError;
        break;
    }
    result->message = prefix + ": stopped: " + evaluator->stop_message();
    return;
  }
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
      result->status = Status::kConverged;
      break;
    case NLOPT_MAXEVAL_REACHED:
      result->status = Status::kMaxEvaluations;
      break;
    case NLOPT_MAXTIME_REACHED:
      result->status = Status::kMaxTime;
      break;
    case NLOPT_ROUNDOFF_LIMITED:
      result->status = Status::kNotConverged;
      break;
    case NLOPT_FORCED_STOP:
      result->status = Status::kNotConverged;
      break;
    default:
      result->status = Status::kSolverError;
      break;
  }
  const char* why = nlopt_get_errmsg(opt.get());
  result->message = prefix + ": " + nlopt_result_to_string(code) +
                    (why ? std::string(" (") + why + ")" : std::string());
}

}  // namespace design::optimize::internal
