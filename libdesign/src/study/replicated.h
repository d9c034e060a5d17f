#pragma once
// How the ranks of an MPI job stay in step while running one study (internal to the study
// engine): every rank runs the whole study, and wherever only rank 0 acts (the output folder,
// the journals) the others learn how it went and end the same way.

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

#include "design/core/error.h"
#include "design/parallel/process_group.h"

namespace design::study::internal {

// Message tags of the study engine (design/parallel/distributed_for.cc uses 101-107).
constexpr int kTagStep = 201;     // AgreeOnStep
constexpr int kTagOutcome = 202;  // OnRootForAll

/// Every rank states the step it is at (a sweep's name and size, "end of study"); rank 0's is
/// sent to the others. A rank at another step means the ranks' runs diverged (a study kind that
/// decides on something only rank 0 has, such as an optimiser history it replays): that rank
/// says so and ends the job, rather than waiting forever for a message that never comes.
inline void AgreeOnStep(parallel::ProcessGroup& group, const std::string& step) {
  std::string root_step = step;
  parallel::Broadcast(group, 0, kTagStep, &root_step);
  if (root_step != step) {
    std::fprintf(stderr,
                 "design (rank %d): the ranks diverged: rank 0 is at \"%s\", this rank at "
                 "\"%s\"; this study kind cannot yet run under MPI in this state\n",
                 group.rank(), root_step.c_str(), step.c_str());
    std::fflush(stderr);
    group.Abort(4);
  }
}

/// Runs `step` on rank 0 only (or in the one process without a group) and returns its payload
/// on every rank; when it throws, every rank throws the same kind (InputError or
/// std::runtime_error) with the same message.
inline std::string OnRootForAll(parallel::ProcessGroup* group,
                                const std::function<std::string()>& step) {
  if (group == nullptr || group->size() == 1) return step();
  std::string outcome;
  if (group->rank() == 0) {
    try {
      outcome = "k" + step();
    } catch (const InputError& e) {
      outcome = std::string("i") + e.what();
    } catch (const std::exception& e) {
      outcome = std::string("r") + e.what();
    }
  }
  parallel::Broadcast(*group, 0, kTagOutcome, &outcome);
  if (outcome.empty()) throw std::runtime_error("rank 0 sent no outcome");
  if (outcome[0] == 'i') throw InputError(outcome.substr(1));
  if (outcome[0] == 'r') throw std::runtime_error(outcome.substr(1));
  return outcome.substr(1);
}

}  // namespace design::study::internal
