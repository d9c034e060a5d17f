#pragma once
// The robust (min-max) design driver: minimise the worst value of an evaluator g(x, p) over an
// uncertainty grid p ∈ P (and nominal constraints), when one evaluation over the whole grid is
// far too expensive to put inside an optimiser. An outer approximation of the semi-infinite
// problem (an active-set loop):
//
//   round 0   the start design over the full grid; the critical set C is its worst points;
//   round r   minimise max_{p ∈ C} g(x, p) (the problem's objective 0) with the drivers of
//             design/optimize (any NLopt or Ipopt driver, multistart, journalled); verify the
//             optimum over its full grid; if the grid's worst exceeds the set's by more than the
//             agreement tolerance, add the grid's worst points to C and repeat.
//
// The result says how many verifications it took and whether they agreed. Nothing here knows
// what g is: the Configuration I PID study uses the worst Floquet exponent (thesis Eq. 4.28),
// the tests a closed-form min-max problem. The grid of a design may depend on the design (the
// Floquet studies refine speeds at each design's own combination speeds), so the grid points are
// values (a speed and a kinematic case), not indices of one fixed grid.
//
//   class MyProblem : public RobustDesignProblem { ... };
//   RobustDesignOptions o;
//   o.optimize = [&](int round) { optimize::OptimizeOptions oo; ...; return oo; };
//   const RobustDesignResult r = SolveRobustDesign(MyProblem{}, start, o);

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "design/optimize/optimize.h"

namespace design::parametric {

/// One point of an uncertainty grid: a speed and a kinematic case (an index into the grid's
/// (torque, misalignment, temperature, …) combinations, robust::OperatingBox::CaseOf), and for
/// grids whose temperature and parameter axes are a set of models (the design layer's Floquet
/// evaluators: one reduced model per combination of a δT and the parameter perturbations,
/// EvaluatorSettings::NumModels) the index into it.
struct GridPoint {
  double speed_rad_s{0.0};
  std::size_t case_index{0};
  std::size_t model_index{0};
  bool operator==(const GridPoint& o) const {
    return speed_rad_s == o.speed_rad_s && case_index == o.case_index &&
           model_index == o.model_index;
  }
};

/// One design over its full grid.
struct GridVerification {
  bool complete{false};             ///< false: interrupted (nothing below is meaningful)
  std::vector<GridPoint> points{};  ///< every grid point
  std::vector<double> values{};     ///< g per point (larger is worse; NaN counts as worst)
  double worst{0.0};                ///< the worst over the grid, as the problem defines it
};

/// The problem the driver solves.
class RobustDesignProblem {
 public:
  virtual ~RobustDesignProblem() = default;
  /// The optimisation problem over the critical set `critical`: objective 0 must be
  /// max_{p ∈ critical} g(x, p) (further objectives and constraints are the problem's).
  /// `start` is start 0. `critical` outlives the returned problem.
  virtual optimize::Problem Problem(const std::vector<GridPoint>& critical,
                                    const std::vector<double>& start) const = 0;
  /// Evaluates design `x` over its full grid. `tag` names the verification ("full_box_thesis",
  /// "full_box_round1", …) for journals and files. Returns complete = false if interrupted.
  virtual GridVerification Verify(const std::vector<double>& x, const std::string& tag) const = 0;
};

/// The active-set loop's settings.
struct ActiveSetOptions {
  int initial_points{8};             ///< worst points of the start design that seed C, ≥ 1
  int points_added{4};               ///< worst points added per round, ≥ 1
  double agreement_tolerance{1e-3};  ///< grid worst ≤ set worst + this: agreed, ≥ 0
  int max_rounds{4};                 ///< optimisation rounds, ≥ 1
  std::string start_tag{"full_box_thesis"};  ///< tag of the start design's verification
  std::string round_tag{"full_box_round"};   ///< + round number: tag of a round's verification

  /// True if usable; otherwise names the bad field in *error.
  bool IsValid(std::string* error) const;
};

/// Options of SolveRobustDesign.
struct RobustDesignOptions {
  ActiveSetOptions active_set{};
  /// The optimiser's options for round r (1-based): driver, starts, history journal, cancel.
  std::function<optimize::OptimizeOptions(int round)> optimize{};
  /// Progress lines ("round 2: optimising over 12 critical points"); may be empty.
  std::function<void(const std::string&)> note{};
  /// Polled after each round's optimisation (e.g. a signal flag); may be empty.
  std::function<bool()> cancelled{};
  /// Called when round r's optimisation returns (before its verification); may be empty.
  std::function<void(int round, const optimize::OptimizeResult&)> optimised{};
};

/// One round.
struct RobustRound {
  int round{0};
  std::size_t critical_points{0};  ///< size of C in this round
  optimize::OptimizeResult result{};
  std::vector<double> x{};        ///< the round's optimum (SI, as the problem's space)
  double set_worst{0.0};          ///< objective 0 at x over C
  GridVerification verification;  ///< x over its full grid
};

/// What SolveRobustDesign found.
struct RobustDesignResult {
  enum class Status {
    kAgreed,      ///< the last verification agreed with its critical set
    kNotAgreed,   ///< max_rounds reached, or no new grid point to add
    kIncomplete,  ///< a verification was interrupted (see incomplete_tag)
    kCancelled,   ///< an optimisation round was cancelled
    kFailed,      ///< a round evaluated no design successfully (see message)
  };
  Status status{Status::kFailed};
  std::string message{};         ///< one line
  std::string incomplete_tag{};  ///< the interrupted verification (kIncomplete)
  int interrupted_round{0};      ///< the cancelled round (kCancelled)
  GridVerification start;        ///< the start design over its grid
  std::vector<RobustRound> rounds{};
  std::vector<GridPoint> final_set{};  ///< C of the last round
  /// The round whose optimum has the best verified (full-grid) worst value among the rounds
  /// whose optimum met the problem's constraints (the last round if none did). Every round's
  /// optimum is verified, so this is the best design the loop has proven, agreed or not: when
  /// the set keeps moving with the design (its grid refined per design), a later round can be
  /// worse over the full grid than an earlier one.
  std::size_t best_round{0};
  std::vector<double> x{};     ///< the best round's optimum (the start if no round ran)
  int verifications{0};        ///< full-grid evaluations, the start's included
  std::size_t evaluations{0};  ///< optimiser evaluations over all rounds
  std::size_t replayed{0};     ///< of which replayed from journals

  const RobustRound* last() const { return rounds.empty() ? nullptr : &rounds.back(); }
  const RobustRound* best() const { return rounds.empty() ? nullptr : &rounds[best_round]; }
};

/// Adds up to `count` of the worst points of `v` (largest value first, NaN first of all, ties
/// in grid order) that are not yet in `set`.
void AddWorstPoints(const GridVerification& v, int count, std::vector<GridPoint>* set);

/// Runs the active-set loop from `start`. Throws InputError on bad options; never throws on
/// non-agreement (see status).
RobustDesignResult SolveRobustDesign(const RobustDesignProblem& problem,
                                     const std::vector<double>& start,
                                     const RobustDesignOptions& options);

std::string ToString(RobustDesignResult::Status status);

}  // namespace design::parametric
