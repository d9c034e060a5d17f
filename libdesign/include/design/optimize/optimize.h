#pragma once
// Optimisation drivers behind one interface: NLopt (derivative-free local and global methods and
// SLSQP) and Ipopt (interior point, through a TNLP adaptor), multistart over threads, the
// discrete parameters as an outer loop, history and resume, and a report. Neither library's
// header is reachable from here (they are linked PRIVATE).
//
//   Problem problem = ...;                 // design space, objectives, constraints, evaluator
//   OptimizeOptions options;
//   options.driver.nlopt.algorithm = NloptAlgorithm::kCobyla;
//   options.multistart.num_starts = 8;
//   options.parallelism.num_threads = 2;
//   options.history.path = "history.jsonl";
//   OptimizeResult result = Optimize(problem, options);
//   std::cout << result.FullReport(problem);
//
// The solvers work in the scaled box u ∈ [0, 1]^n (design_space.h) on the scalar F and the
// normalised constraints c_j ≤ 0 (problem.h). Result points are physical.
//
// Thread safety and determinism. Every start owns its solver object and its evaluator (never
// shared); stochastic NLopt algorithms are seeded per start from options.multistart.seed, and
// NLopt's generator is thread-local, so a fixed seed gives bit-identical results for any thread
// count. Ipopt 3.11 (Debian) with MUMPS is not thread-safe: Ipopt starts always run one after
// another on the calling thread; options.parallelism then parallelises the finite-difference
// points inside each gradient evaluation instead. For concurrent Ipopt starts, run separate
// processes, each with its own history file and a start range (MultistartOptions::first_start),
// or one MPI job (OptimizeOptions::processes).
//
// Under MPI (OptimizeOptions::processes, a group of N ranks) every rank calls Optimize with the
// same problem and options; rank 0 hands the starts out to whichever rank asks (each start on
// one rank, NLopt starts on `parallelism` threads there, Ipopt starts one at a time per rank
// with the threads on its finite differences), every evaluation reaches rank 0's history as
// it is made, and every rank returns rank 0's result: the one-process result, start by start
// (but for StartResult::evaluations, the start's cache misses, which depend on which starts
// shared a store, as they do between thread counts).

#include <Eigen/Dense>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "design/optimize/gradient.h"
#include "design/optimize/history.h"
#include "design/optimize/problem.h"
#include "design/optimize/starts.h"
#include "design/parallel/executor.h"
#include "design/parallel/process_group.h"

namespace design::optimize {

/// Which library runs each start.
enum class Driver { kNlopt, kIpopt };

/// NLopt algorithms offered (NLopt 2.7 reference manual, "NLopt Algorithms").
enum class NloptAlgorithm {
  kCobyla,   ///< LN_COBYLA, Powell 1994: linear approximations, native inequality constraints
  kBobyqa,   ///< LN_BOBYQA, Powell 2009: quadratic models, bounds only
  kSbplx,    ///< LN_SBPLX, Rowan 1990 (Subplex): Nelder–Mead on subspaces, bounds only
  kDirectL,  ///< GN_DIRECT_L, Gablonsky & Kelley 2001: deterministic global, bounds only
  kCrs2,     ///< GN_CRS2_LM, Kaelo & Ali 2006: controlled random search, bounds only
  kIsres,    ///< GN_ISRES, Runarsson & Yao 2005: evolution strategy, native constraints
  kMlsl,     ///< G_MLSL_LDS, Kan & Timmer 1987: multi-level single linkage on a Sobol sequence,
             ///< with `local_algorithm` as its local search; bounds only
  kSlsqp,    ///< LD_SLSQP, Kraft 1988: SQP with gradients (finite differences unless analytic)
};

/// NLopt settings.
struct NloptOptions {
  /// The algorithm. Those without native constraints (BOBYQA, SBPLX, DIRECT-L, CRS2, MLSL) are
  /// wrapped in NLopt's augmented Lagrangian (AUGLAG, Birgin & Martínez 2008) when the problem
  /// has constraints.
  NloptAlgorithm algorithm{NloptAlgorithm::kCobyla};
  /// Local search of MLSL: COBYLA, BOBYQA, SBPLX or SLSQP.
  NloptAlgorithm local_algorithm{NloptAlgorithm::kBobyqa};
  /// Initial step of local derivative-free methods (scaled units); in (0, 1].
  double initial_step{0.1};
  /// Population of CRS2 / ISRES / MLSL; 0: NLopt's default.
  int population{0};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// A previous Ipopt solution to warm-start from (Ipopt's warm_start_init_point): the scaled
/// point and the multipliers it returned (StartResult::ipopt_multipliers).
struct IpoptWarmStart {
  Eigen::VectorXd scaled_point;             ///< u (size n)
  Eigen::VectorXd constraint_multipliers;   ///< λ (size m)
  Eigen::VectorXd lower_bound_multipliers;  ///< z_L (size n)
  Eigen::VectorXd upper_bound_multipliers;  ///< z_U (size n)
};

/// Ipopt settings (Wächter & Biegler 2006). Exact Hessians are never used: the Hessian is
/// Ipopt's limited-memory quasi-Newton approximation.
struct IpoptOptions {
  /// Ipopt "tol": convergence tolerance of the scaled NLP; > 0.
  double tolerance{1e-8};
  /// Ipopt "constr_viol_tol": absolute tolerance on the normalised constraints; > 0.
  double constraint_violation_tolerance{1e-8};
  /// Ipopt "max_iter"; ≥ 1.
  int max_iterations{300};
  /// Ipopt "nlp_scaling_method": "gradient-based" (Ipopt's default) or "none" (the problem is
  /// already scaled by the design space and the σ's).
  std::string nlp_scaling_method{"gradient-based"};
  /// Ipopt "mu_strategy": "monotone" or "adaptive".
  std::string mu_strategy{"monotone"};
  /// Ipopt "print_level" 0 … 12 (0: silent).
  int print_level{0};
  /// Warm start of start 0 (used when its scaled_point is non-empty; replaces start 0's point).
  IpoptWarmStart warm_start;

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// What to do with an evaluation that returned NaN/∞ (Ipopt always rejects it as an evaluation
/// error and shortens its step — its own recovery).
enum class NanPolicy {
  kStop,     ///< stop that start (status kNanEvaluation; best feasible point kept)
  kPenalty,  ///< give NLopt `nan_penalty` as F and as every c_j so it moves away
};

/// Settings of each start.
struct DriverOptions {
  /// Library.
  Driver driver{Driver::kNlopt};
  /// NLopt settings (driver kNlopt).
  NloptOptions nlopt;
  /// Ipopt settings (driver kIpopt).
  IpoptOptions ipopt;
  /// Budget of solver requests per start (each objective evaluation NLopt asks for, or each
  /// Ipopt f evaluation), not counting finite-difference points; ≥ 1.
  int max_evaluations{2000};
  /// Time limit per start (s); 0: none.
  double max_seconds{0.0};
  /// NLopt xtol_abs on every scaled coordinate; ≥ 0 (0 disables).
  double x_tolerance{1e-8};
  /// NLopt ftol_rel on F; ≥ 0.
  double f_tolerance{1e-12};
  /// A point is feasible if every normalised c_j ≤ this (NLopt's constraint tolerance too); > 0.
  double constraint_tolerance{1e-7};
  /// Finite differences where gradients are needed and the evaluator has none.
  FiniteDifferenceOptions differences;
  /// NaN handling for NLopt.
  NanPolicy nan_policy{NanPolicy::kStop};
  /// F and c_j given to NLopt for a NaN evaluation under kPenalty.
  double nan_penalty{1e10};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// Multistart settings. Start s of a discrete combination starts from the initial point for
/// s = 0 (if include_initial), else from sample s of the chosen sampling; all starts are
/// reproducible from `seed`.
struct MultistartOptions {
  /// Starts per discrete combination; ≥ 1.
  int num_starts{1};
  /// Placement of starts 1 … (or 0 … if !include_initial).
  StartSampling sampling{StartSampling::kLatinHypercube};
  /// Seed of the start points and of stochastic NLopt algorithms.
  std::uint64_t seed{1};
  /// Start 0 from DesignSpace::InitialScaled().
  bool include_initial{true};
  /// Run only starts [first_start, first_start + count) (count 0: all) — for splitting the
  /// starts of a run over processes; the points do not change.
  int first_start{0};
  /// See first_start; ≥ 0.
  int count{0};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// Settings of a run.
struct OptimizeOptions {
  /// Per-start solver settings.
  DriverOptions driver;
  /// Starts.
  MultistartOptions multistart;
  /// Threads: NLopt starts run concurrently on this many threads; Ipopt starts run one at a
  /// time and the finite-difference points of each gradient are evaluated on these threads.
  parallel::Parallelism parallelism;
  /// History file and resume.
  HistoryOptions history;
  /// A constraint is reported active if |c_j| ≤ this at the best point (normalised units); > 0.
  double active_tolerance{1e-5};
  /// If given and it becomes true, every start stops at its next evaluation (kCancelled).
  const std::atomic<bool>* cancel{nullptr};
  /// Progress: called after each new evaluation of this run (not for replayed or cached
  /// points; finite-difference points count) with the number so far. Calls are serialised but
  /// may come from any worker thread; keep it short. May be empty.
  std::function<void(std::size_t evaluated)> on_evaluation{};
  /// The processes of an MPI job that run this optimisation together (not owned; see the
  /// header comment): every rank must call Optimize with the same problem and options, the
  /// history only rank 0's (the others' may be empty or a scratch file). Null, or a group of
  /// one: this process alone. `cancel` on any rank stops the starts of that rank and rank 0
  /// hands out no more.
  parallel::ProcessGroup* processes{nullptr};

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// Outcome of a start or of a run.
enum class Status {
  kConverged,          ///< the solver's convergence test passed
  kMaxEvaluations,     ///< evaluation or iteration budget used up
  kMaxTime,            ///< time limit reached
  kNotConverged,       ///< stopped otherwise without converging (tiny steps, round-off, ...)
  kRestorationFailed,  ///< Ipopt's feasibility restoration failed
  kInfeasible,         ///< no feasible point found (Ipopt: locally infeasible)
  kNanEvaluation,      ///< an evaluation returned NaN/∞ and the start stopped
  kEvaluationError,    ///< the evaluator threw; message has what()
  kCancelled,          ///< Cancelled thrown or the cancel flag set
  kNotRun,             ///< never started (run cancelled or stopped before)
  kSolverError,        ///< the library reported an internal error
};

/// Name of a status, e.g. "converged".
const char* ToString(Status status);
/// Name of an algorithm, e.g. "COBYLA".
const char* ToString(NloptAlgorithm algorithm);

/// A constraint's state at a start's or the run's best point.
struct ConstraintReport {
  std::string name;        ///< Constraint::name
  double value{0.0};       ///< g (physical)
  double normalised{0.0};  ///< c = ±(g − b)/σ
  bool active{false};      ///< |c| ≤ active_tolerance
  bool violated{false};    ///< c > constraint_tolerance
};

/// One start.
struct StartResult {
  int start{0};                    ///< index s within its discrete combination
  std::size_t combination{0};      ///< discrete combination index
  Status status{Status::kNotRun};  ///< outcome
  std::string message;             ///< the solver's own words, or the exception's what()
  Eigen::VectorXd start_point;     ///< physical start
  DesignPoint best;                ///< best point this start evaluated (see OptimizeResult)
  Evaluation best_evaluation;      ///< its values
  double best_objective{0.0};      ///< F at best (NaN if nothing finite was evaluated)
  double best_violation{0.0};      ///< max(0, max c_j) at best
  bool feasible{false};            ///< best_violation ≤ constraint_tolerance
  int requests{0};                 ///< values requested by the solver (incl. FD points)
  int evaluations{0};              ///< evaluator calls made by this start (cache misses)
  int nan_evaluations{0};          ///< evaluations with a NaN/∞ value
  int iterations{0};               ///< Ipopt iterations (0 for NLopt)
  /// Ipopt's final multipliers [λ; z_L; z_U] for a warm start (empty for NLopt).
  IpoptWarmStart ipopt_multipliers;
  double wall_seconds{0.0};  ///< wall time the start ran (replayed evaluations cost ~0) [s]
  /// Every constraint at this start's best point (empty without constraints or evaluations).
  std::vector<ConstraintReport> constraints;
};

/// Outcome of a run. The best point is the best *feasible* point evaluated by any start (lowest
/// F; ties to the lowest start index), or, if none is feasible, the least infeasible one — never
/// merely the solver's last iterate.
struct OptimizeResult {
  Status status{
      Status::kNotRun};        ///< kConverged if the start giving `best` converged; else why not
  std::string message;         ///< one line: what happened and anything the user must know
  bool feasible{false};        ///< best satisfies every constraint
  DesignPoint best;            ///< physical best design
  Evaluation best_evaluation;  ///< all objectives and constraints there
  double best_objective{0.0};  ///< F there
  int best_start{-1};          ///< index into `starts`
  std::vector<ConstraintReport> constraints;  ///< one per constraint, at best
  std::vector<StartResult> starts;            ///< every start, in (combination, start) order
  std::size_t evaluations{0};                 ///< evaluator calls of this run (cache misses)
  std::size_t replayed{0};                    ///< evaluations recovered from the history file
  /// Under MPI (OptimizeOptions::processes): the starts each rank ran (empty in one process).
  std::vector<std::size_t> starts_per_rank;
  double wall_seconds{0.0};  ///< elapsed time (s)

  /// A few lines: status, best F, feasibility, evaluations.
  std::string BriefReport() const;
  /// Best design (named, with units), objectives, constraints (active/violated), and one line
  /// per start.
  std::string FullReport(const Problem& problem) const;
};

/// Runs the optimisation. Throws InputError if the problem or options are invalid; never throws
/// for what happens during the run (exceptions of the evaluator, NaN, non-convergence,
/// cancellation), which is reported in the result.
OptimizeResult Optimize(const Problem& problem, const OptimizeOptions& options);

}  // namespace design::optimize
