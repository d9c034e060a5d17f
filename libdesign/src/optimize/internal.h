#pragma once
// Internal machinery shared by the drivers (not installed): finite-difference plans, the
// per-thread evaluator pool, and the per-start evaluation front end that the NLopt and Ipopt
// callbacks call. Nothing here throws out of a solver callback: StartEvaluator catches and
// records.

#include <Eigen/Dense>
#include <atomic>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "design/optimize/gradient.h"
#include "design/optimize/history.h"
#include "design/optimize/optimize.h"
#include "design/optimize/problem.h"
#include "design/parallel/executor.h"
#include "design/parallel/process_group.h"

namespace design::optimize::internal {

/// Writes `message` to *error (if given) and returns false: the IsValid idiom.
inline bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

/// A number for a message, with `digits` significant digits (17: round-trips a double).
inline std::string FormatNumber(double v, int digits = 17) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, v);
  return buffer;
}

/// The perturbed points of a finite-difference gradient around `base` (scaled point u).
struct DifferencePlan {
  /// One entry per continuous parameter: indices into `points` of the + and − evaluations
  /// (−1: the base point) and the scaled distance between them.
  struct Entry {
    int plus{-1};
    int minus{-1};
    double du{0.0};
  };
  std::vector<DesignPoint> points;
  std::vector<Entry> entries;
};

DifferencePlan PlanDifferences(const DesignSpace& space, const DesignPoint& base,
                               const Eigen::VectorXd& u, const FiniteDifferenceOptions& options);

/// Fills out->objective_gradients / constraint_gradients (physical) from the evaluations of
/// plan.points (same order) and of the base point.
void AssembleDifferences(const Problem& problem, const DifferencePlan& plan, const Evaluation& base,
                         const std::vector<Evaluation>& evaluated, const Eigen::VectorXd& u,
                         Evaluation* out);

/// One evaluator per thread id, made on first use (by the thread that uses it).
class EvaluatorPool {
 public:
  EvaluatorPool(const Problem& problem, int num_threads);
  Evaluator& Get(int thread);

 private:
  const Problem& problem_;
  std::vector<std::unique_ptr<Evaluator>> evaluators_;
};

/// Evaluates a list of points (through the store); returns evaluations in order and adds the
/// number of evaluator calls to *evaluations. Throws the first exception (Cancelled first).
using PointsEvaluator =
    std::function<std::vector<Evaluation>(const std::vector<DesignPoint>&, int* evaluations)>;

/// Called with every evaluation a start makes (not its cache hits), from the evaluating thread:
/// how the evaluations of a start on another MPI rank reach rank 0's history. May be empty.
using NewEvaluation =
    std::function<void(const DesignPoint& point, const Evaluation& evaluation, double seconds)>;

/// What stopped a start from our side (the solver is then told to stop).
enum class StopReason { kNone, kEvaluationError, kNan, kCancelled, kBudget };

/// The evaluation front end of one start: values and gradients in the scaled box, best-point
/// bookkeeping, error capture. Used by one thread.
class StartEvaluator {
 public:
  StartEvaluator(const Problem& problem, const OptimizeOptions& options,
                 std::vector<double> discrete, Evaluator& evaluator, EvaluationStore* store,
                 PointsEvaluator points_evaluator, std::atomic<bool>* stop_run,
                 NewEvaluation on_new = {});

  /// F and c at scaled u (n values). False (values unusable) if the evaluation threw, was NaN,
  /// or the start must stop; `stop_reason()` says which.
  bool Values(const double* u, double* f, Eigen::VectorXd* c);
  /// ∂F/∂u and ∂c/∂u (m×n) at u. False as for Values.
  bool Gradients(const double* u, Eigen::VectorXd* df, Eigen::MatrixXd* dc);

  /// True once the start must stop (error, NaN under kStop, cancel, budget).
  bool must_stop() const { return stop_reason_ != StopReason::kNone; }
  StopReason stop_reason() const { return stop_reason_; }
  const std::string& stop_message() const { return stop_message_; }
  /// Records a stop request (e.g. NaN under kStop, decided by the driver).
  void RequestStop(StopReason reason, const std::string& message);

  /// Fills the bookkeeping fields of `result` (best point, counts).
  void Report(StartResult* result) const;

  int requests() const { return requests_; }
  int solver_requests() const { return solver_requests_; }
  int nan_evaluations() const { return nan_evaluations_; }
  bool provides_gradients() const { return evaluator_.ProvidesGradients(); }

 private:
  // The evaluation at scaled u (through the store); false on exception/cancel.
  bool EvaluateAt(const Eigen::VectorXd& u, DesignPoint* point, Evaluation* e);
  void Consider(const DesignPoint& point, const Evaluation& e);
  void Capture();  // inside a catch block: records the exception

  const Problem& problem_;
  const OptimizeOptions& options_;
  std::vector<double> discrete_;
  Evaluator& evaluator_;
  EvaluationStore* store_;
  PointsEvaluator points_evaluator_;
  std::atomic<bool>* stop_run_;
  NewEvaluation on_new_;

  StopReason stop_reason_{StopReason::kNone};
  std::string stop_message_;
  int requests_{0};
  int solver_requests_{0};
  int evaluations_{0};
  int nan_evaluations_{0};

  bool have_best_{false};
  DesignPoint best_;
  Evaluation best_evaluation_;
  double best_f_{0.0};
  double best_violation_{0.0};
};

// ---- A multistart over the ranks of an MPI job (OptimizeOptions::processes), ranks.cc.

/// An evaluation with its point and time appended to *out as doubles, bit for bit.
void AppendEvaluation(const DesignPoint& point, const Evaluation& evaluation, double seconds,
                      std::vector<double>* out);
/// Reads back what AppendEvaluation wrote at *pos (advanced past it).
void ReadEvaluation(const std::vector<double>& in, std::size_t* pos, DesignPoint* point,
                    Evaluation* evaluation, double* seconds);
/// A start's result as doubles, bit for bit (its message one character per double).
std::vector<double> EncodeStart(const StartResult& start);
StartResult DecodeStart(const std::vector<double>& in);
/// Rank 0's cached evaluations inserted into every other rank's store (where missing): a
/// resumed run's history, replayed by rank 0, reaches the starts that run elsewhere.
void ShareStore(parallel::ProcessGroup& group, EvaluationStore* store);
/// Rank 0's start results, its count of replayed evaluations and the starts per rank to every
/// other rank, so that every rank returns the same result.
void ShareStarts(parallel::ProcessGroup& group, std::vector<StartResult>* starts,
                 std::size_t* replayed, std::vector<std::size_t>* starts_per_rank);

/// Runs one start with NLopt from scaled u0; fills result->status/message (bookkeeping by the
/// caller through StartEvaluator::Report). `seed` seeds NLopt's thread-local generator.
void RunNloptStart(const Problem& problem, const OptimizeOptions& options,
                   StartEvaluator* evaluator, const Eigen::VectorXd& u0, std::uint64_t seed,
                   StartResult* result);

/// Runs one start with Ipopt from scaled u0 (never call concurrently from two threads).
void RunIpoptStart(const Problem& problem, const OptimizeOptions& options,
                   StartEvaluator* evaluator, const Eigen::VectorXd& u0, bool warm,
                   StartResult* result);

}  // namespace design::optimize::internal
