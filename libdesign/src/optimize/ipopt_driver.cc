// Ipopt behind the common interface: a TNLP adaptor over StartEvaluator in the scaled box. The
// callbacks never throw (StartEvaluator catches); an error or a stop request makes the next
// intermediate_callback return false (User_Requested_Stop), and a NaN/∞ evaluation is reported
// to Ipopt by returning false, which makes it shorten the step (its own recovery).
//
// Ipopt 3.11 with MUMPS (Debian) is not thread-safe; the caller runs Ipopt starts one at a time.

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <cmath>
#include <limits>
#include <sstream>

#include "internal.h"

namespace design::optimize::internal {
namespace {

class Adaptor final : public Ipopt::TNLP {
 public:
  Adaptor(const Problem& problem, const OptimizeOptions& options, StartEvaluator* evaluator,
          const Eigen::VectorXd& u0, bool warm)
      : options_(options),
        evaluator_(evaluator),
        u0_(u0),
        warm_(warm),
        n_(problem.space.num_continuous()),
        m_(static_cast<int>(problem.constraints.size())) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = n_ * m_;  // dense: design problems have few parameters
    nnz_h_lag = 0;        // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index k = 0; k < n; ++k) {
      x_l[k] = 0.0;
      x_u[k] = 1.0;
    }
    for (Ipopt::Index j = 0; j < m; ++j) {
      g_l[j] = -2e19;  // below nlp_lower_bound_inf: no lower bound
      g_u[j] = 0.0;    // c_j ≤ 0
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    const IpoptWarmStart& w = options_.driver.ipopt.warm_start;
    if (init_x) {
      for (Ipopt::Index k = 0; k < n; ++k) x[k] = u0_[k];
    }
    if (init_z) {
      if (!warm_) return false;
      for (Ipopt::Index k = 0; k < n; ++k) {
        z_L[k] = w.lower_bound_multipliers[k];
        z_U[k] = w.upper_bound_multipliers[k];
      }
    }
    if (init_lambda) {
      if (!warm_) return false;
      for (Ipopt::Index j = 0; j < m; ++j) lambda[j] = w.constraint_multipliers[j];
    }
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/,
              Ipopt::Number& obj_value) override {
    if (!ValuesAt(n, x)) return false;
    obj_value = f_;
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/,
                   Ipopt::Number* grad_f) override {
    if (!GradientsAt(n, x)) return false;
    for (Ipopt::Index k = 0; k < n; ++k) grad_f[k] = df_[k];
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Index m,
              Ipopt::Number* g) override {
    if (!ValuesAt(n, x)) return false;
    for (Ipopt::Index j = 0; j < m; ++j) g[j] = c_[j];
    return true;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Index m,
                  Ipopt::Index /*nele_jac*/, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override {
    if (values == nullptr) {
      Ipopt::Index e = 0;
      for (Ipopt::Index j = 0; j < m; ++j) {
        for (Ipopt::Index k = 0; k < n; ++k, ++e) {
          iRow[e] = j;
          jCol[e] = k;
        }
      }
      return true;
    }
    if (!GradientsAt(n, x)) return false;
    Ipopt::Index e = 0;
    for (Ipopt::Index j = 0; j < m; ++j) {
      for (Ipopt::Index k = 0; k < n; ++k, ++e) values[e] = dc_(j, k);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* /*g*/, const Ipopt::Number* lambda,
                         Ipopt::Number /*obj_value*/, const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    final_.scaled_point = Eigen::Map<const Eigen::VectorXd>(x, n);
    final_.lower_bound_multipliers = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    final_.upper_bound_multipliers = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    final_.constraint_multipliers = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode /*mode*/, Ipopt::Index iter,
                             Ipopt::Number /*obj_value*/, Ipopt::Number /*inf_pr*/,
                             Ipopt::Number /*inf_du*/, Ipopt::Number /*mu*/,
                             Ipopt::Number /*d_norm*/, Ipopt::Number /*regularization_size*/,
                             Ipopt::Number /*alpha_du*/, Ipopt::Number /*alpha_pr*/,
                             Ipopt::Index /*ls_trials*/, const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    iterations_ = iter;
    return !evaluator_->must_stop();
  }

  const IpoptWarmStart& final_iterate() const { return final_; }
  int iterations() const { return iterations_; }

 private:
  bool ValuesAt(Ipopt::Index n, const Ipopt::Number* x) {
    const Eigen::Map<const Eigen::VectorXd> u(x, n);
    if (have_values_ && u_ == u) return values_ok_;
    u_ = u;
    have_values_ = true;
    have_gradients_ = false;
    values_ok_ = evaluator_->Values(x, &f_, &c_);
    return values_ok_;
  }

  bool GradientsAt(Ipopt::Index n, const Ipopt::Number* x) {
    const Eigen::Map<const Eigen::VectorXd> u(x, n);
    if (have_gradients_ && gu_ == u) return gradients_ok_;
    gu_ = u;
    have_gradients_ = true;
    gradients_ok_ = evaluator_->Gradients(x, &df_, &dc_);
    if (!gradients_ok_ && !evaluator_->must_stop()) {
      // Ipopt has no recovery from a failed gradient at an accepted point: stop and say why.
      evaluator_->RequestStop(StopReason::kNan, "a gradient returned NaN or infinity");
    }
    return gradients_ok_;
  }

  const OptimizeOptions& options_;
  StartEvaluator* evaluator_;
  Eigen::VectorXd u0_;
  bool warm_;
  int n_, m_;
  Eigen::VectorXd u_, gu_;
  bool have_values_{false}, values_ok_{false}, have_gradients_{false}, gradients_ok_{false};
  double f_{0.0};
  Eigen::VectorXd c_, df_;
  Eigen::MatrixXd dc_;
  IpoptWarmStart final_;
  int iterations_{0};
};

}  // namespace

void RunIpoptStart(const Problem& problem, const OptimizeOptions& options,
                   StartEvaluator* evaluator, const Eigen::VectorXd& u0, bool warm,
                   StartResult* result) {
  const IpoptOptions& o = options.driver.ipopt;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto opts = app->Options();
  opts->SetStringValue("sb", "yes");  // no banner
  opts->SetIntegerValue("print_level", o.print_level);
  opts->SetNumericValue("tol", o.tolerance);
  opts->SetNumericValue("constr_viol_tol", o.constraint_violation_tolerance);
  opts->SetIntegerValue("max_iter", o.max_iterations);
  opts->SetStringValue("hessian_approximation", "limited-memory");
  opts->SetStringValue("nlp_scaling_method", o.nlp_scaling_method);
  opts->SetStringValue("mu_strategy", o.mu_strategy);
  if (options.driver.max_seconds > 0.0) {
    opts->SetNumericValue("max_cpu_time", options.driver.max_seconds);
  }
  if (warm) {
    opts->SetStringValue("warm_start_init_point", "yes");
    opts->SetNumericValue("warm_start_bound_push", 1e-9);
    opts->SetNumericValue("warm_start_mult_bound_push", 1e-9);
    opts->SetNumericValue("mu_init", 1e-6);
  }
  std::istringstream no_options_file;  // never read an ipopt.opt from the working directory
  Ipopt::ApplicationReturnStatus status = app->Initialize(no_options_file);
  Ipopt::SmartPtr<Adaptor> nlp = new Adaptor(problem, options, evaluator, u0, warm);
  if (status == Ipopt::Solve_Succeeded) {
    try {
      status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    } catch (...) {
      status = Ipopt::NonIpopt_Exception_Thrown;
    }
  }
  result->iterations = nlp->iterations();
  result->ipopt_multipliers = nlp->final_iterate();

  std::string text;
  switch (status) {
    case Ipopt::Solve_Succeeded:
      result->status = Status::kConverged;
      text = "solved";
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      result->status = Status::kConverged;
      text = "solved to the acceptable level only";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      result->status = Status::kInfeasible;
      text = "converged to a point of local infeasibility";
      break;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      result->status = Status::kNotConverged;
      text = "search direction too small";
      break;
    case Ipopt::Diverging_Iterates:
      result->status = Status::kNotConverged;
      text = "iterates diverging";
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
      result->status = Status::kMaxEvaluations;
      text = "maximum iterations exceeded";
      break;
    case Ipopt::Restoration_Failed:
      result->status = Status::kRestorationFailed;
      text = "restoration phase failed";
      break;
    case Ipopt::Maximum_CpuTime_Exceeded:
      result->status = Status::kMaxTime;
      text = "CPU time limit exceeded";
      break;
    case Ipopt::Invalid_Number_Detected:
      result->status = Status::kNanEvaluation;
      text = "invalid number (NaN/inf) in a function or derivative";
      break;
    case Ipopt::Error_In_Step_Computation:
      result->status = Status::kNotConverged;
      text = "error in step computation";
      break;
    case Ipopt::User_Requested_Stop:
      result->status = Status::kNotConverged;
      text = "stopped";
      break;
    default:
      result->status = Status::kSolverError;
      text = "Ipopt error, return status " + std::to_string(static_cast<int>(status));
      break;
  }
  if (evaluator->must_stop()) {
    switch (evaluator->stop_reason()) {
      case StopReason::kBudget:
        result->status = Status::kMaxEvaluations;
        break;
      case StopReason::kCancelled:
        result->status = Status::kCancelled;
        break;
      case StopReason::kNan:
        result->status = Status::kNanEvaluation;
        break;
      default:
        result->status = Status::kEvaluationError;
        break;
    }
    text = "stopped: " + evaluator->stop_message();
  }
  result->message =
      "Ipopt: " + text + " after " + std::to_string(result->iterations) + " iterations";
  if (evaluator->nan_evaluations() > 0) {
    result->message +=
        "; " + std::to_string(evaluator->nan_evaluations()) + " NaN/inf evaluations rejected";
  }
}

}  // namespace design::optimize::internal
