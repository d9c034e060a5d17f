#pragma once
// The sweep engine: a grid over named parameters, evaluated point by point on N threads with one
// workspace per thread, every finished point appended to a journal on disk at once.
//
// Guarantees:
//  - results are identical for any thread count: a point's outputs depend only on the point
//    (the workspace is scratch), and the final table is ordered by grid index;
//  - an interrupted run (Ctrl-C, kill -9) loses at most the points in flight; `--resume`
//    recomputes nothing already in the journal (a torn last line is discarded);
//  - under MPI (RunOptions::processes, a group of N ranks) every rank runs the study and calls
//    the same sweeps; rank 0 hands out chunks of the points still to compute (largest cost
//    first where the sweep has a cost model) to whichever rank asks, writes every result to
//    the one journal as it arrives, and sends the finished table to every rank, so each goes
//    on with the same input. Results are byte-identical to a one-thread run for any N and
//    thread count; a killed rank kills the job, and --resume recomputes only missing points;
//  - a point computed in parts (SweepInParts: a design of a full-box map, whose parts are its
//    box points) journals every part the moment it is computed, and a resumed run takes the
//    saved parts instead of computing them again: an interrupt loses at most the parts in
//    flight, not whole points, and the point's values are the same bit for bit;
//  - `--shard i/N` computes the points with index % N == i of every sweep (all points of a
//    sweep marked whole_in_every_shard); `design merge` joins the shard journals and finishes
//    the study exactly as an unsharded run would.
//
// Journal format (`journal-<name>.jsonl`): a header line
//   {"design_journal":1,"sweep":..,"study_hash":..,"grid_size":..,"columns":[..]}
// then one line per point {"i":index,"v":[outputs]} in completion order; doubles round-trip.
// A point computed in parts also has a line per part {"i":index,"p":key,"v":[values]}, written
// before its point's line; once the point's line is there its parts are not read again.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "design/study/input.h"
#include "design/study/output.h"
#include "design/study/run_context.h"
#include "design/study/study_kind.h"

namespace design::study {

/// One axis of a grid: a named parameter (name carries the SI unit) and its values in SI.
struct GridAxis {
  std::string name;
  std::vector<double> values;
};

/// A full-factorial grid; the last axis varies fastest.
class Grid {
 public:
  Grid() = default;
  explicit Grid(std::vector<GridAxis> axes);
  std::size_t size() const;
  const std::vector<GridAxis>& axes() const { return axes_; }
  /// Axis values of point `index` (one per axis).
  std::vector<double> Point(std::size_t index) const;

 private:
  std::vector<GridAxis> axes_;
};

/// Reads a grid axis from a study file: `key = [v0, v1, ...]` or
/// `key = { from = a, to = b, count = n }` (n ≥ 1 evenly spaced values, ends included).
/// Values are range-checked in `unit`; the axis is named `si_name`.
GridAxis ReadAxis(const Table& table, std::string_view key, const Unit& unit, const Range& range,
                  const std::string& si_name);

/// What a sweep computes.
struct SweepSpec {
  /// Journal name: `journal-<name>.jsonl`, and the progress label.
  std::string name;
  Grid grid;
  /// Names (with units) of the outputs a point returns, in order.
  std::vector<std::string> output_columns;
  /// A later sweep of the study needs this one's result (not only its journal): under
  /// `--shard i/N` every shard then computes all of it, so that each shard can go on to its
  /// slice of the later sweep with the same input. Leave false for a sweep nothing else reads.
  bool whole_in_every_shard{false};
  /// Relative cost of a point (any unit, larger = slower) from a cost model. Given, points are
  /// computed largest cost first (ties in index order), so that the slowest points do not end
  /// a run on one thread or rank while the others idle; empty: in index order. It changes the
  /// order of computation only, never a result.
  std::function<double(const std::vector<double>& point, std::size_t index)> relative_cost{};
};

/// Outcome of a sweep.
struct SweepResult {
  /// Every grid point is in the journal; `table` is then the whole grid.
  bool complete{false};
  bool cancelled{false};
  std::size_t computed{0};        ///< points computed by this run
  std::size_t recovered{0};       ///< points read back from the journal
  std::size_t parts_computed{0};  ///< parts computed and journalled by this run (SweepInParts)
  /// Axis columns then output columns, one row per grid point in index order (complete only).
  CsvTable table;
};

/// Type-erased point function: outputs of grid point `index` with axis values `point`, using
/// the thread's workspace.
using PointFunction = std::function<std::vector<double>(const std::vector<double>& point,
                                                        std::size_t index, void* workspace)>;

/// The journalled parts of the sweep point being computed (SweepInParts). A part is any piece
/// of the point's work whose values the point's outputs are made of, named by a key that is
/// the same in every run (a design's box point and pass): Get returns the values an earlier,
/// interrupted run saved for the key, or computes them and saves them to the journal at once.
/// The point's outputs must depend only on the parts' values, so a resumed point equals an
/// uninterrupted one bit for bit. Used on one thread (the one computing the point).
class PointParts {
 public:
  using Saved = std::map<std::uint64_t, std::vector<double>>;
  /// `saved`: the parts of this point found in the journal (may be null); `save(key, values)`
  /// journals a computed part; `cancel` (may be null): when it is set, Get stops the point
  /// (throws parallel::PointAbandoned) rather than compute another part.
  PointParts(const Saved* saved,
             std::function<void(std::uint64_t key, std::vector<double>&& values)> save,
             const std::atomic<bool>* cancel);
  /// The values of part `key`: the saved ones, or `compute()`'s (then saved).
  std::vector<double> Get(std::uint64_t key, const std::function<std::vector<double>()>& compute);
  /// Parts taken from the journal so far.
  std::size_t recovered() const { return recovered_; }

 private:
  const Saved* saved_;
  std::function<void(std::uint64_t, std::vector<double>&&)> save_;
  const std::atomic<bool>* cancel_;
  std::size_t recovered_{0};
};

/// Type-erased point function of a point computed in parts.
using PartedPointFunction = std::function<std::vector<double>(
    const std::vector<double>& point, std::size_t index, void* workspace, PointParts& parts)>;

/// A workspace behind a type-erased owner.
using ErasedWorkspace = std::unique_ptr<void, void (*)(void*)>;

/// Type-erased engine; prefer the typed Sweep<Workspace> below.
SweepResult RunSweep(RunContext& context, const SweepSpec& spec,
                     const std::function<ErasedWorkspace()>& make_workspace,
                     const PointFunction& point_function);

/// Type-erased engine of points computed in parts; prefer SweepInParts<Workspace> below.
SweepResult RunSweepInParts(RunContext& context, const SweepSpec& spec,
                            const std::function<ErasedWorkspace()>& make_workspace,
                            const PartedPointFunction& point_function);

/// Runs `spec` with one `Workspace` per thread made by `make_workspace()`;
/// `fn(point, index, workspace)` returns the point's outputs.
template <typename Workspace, typename MakeWorkspace, typename Fn>
SweepResult Sweep(RunContext& context, const SweepSpec& spec, MakeWorkspace make_workspace, Fn fn) {
  return RunSweep(
      context, spec,
      [make_workspace]() {
        return ErasedWorkspace(new Workspace(make_workspace()),
                               [](void* p) { delete static_cast<Workspace*>(p); });
      },
      [fn](const std::vector<double>& point, std::size_t index, void* ws) {
        return fn(point, index, *static_cast<Workspace*>(ws));
      });
}

/// As Sweep, for points computed in journalled parts: `fn(point, index, workspace, parts)`
/// gets every part through `parts.Get` (PointParts).
template <typename Workspace, typename MakeWorkspace, typename Fn>
SweepResult SweepInParts(RunContext& context, const SweepSpec& spec, MakeWorkspace make_workspace,
                         Fn fn) {
  return RunSweepInParts(
      context, spec,
      [make_workspace]() {
        return ErasedWorkspace(new Workspace(make_workspace()),
                               [](void* p) { delete static_cast<Workspace*>(p); });
      },
      [fn](const std::vector<double>& point, std::size_t index, void* ws, PointParts& parts) {
        return fn(point, index, *static_cast<Workspace*>(ws), parts);
      });
}

/// The status a study returns when a sweep did not complete: a shard's part done, or
/// interrupted with the points so far saved (names the journal and how to finish).
StudyStatus IncompleteStatus(const RunContext& context, const SweepSpec& spec,
                             const SweepResult& result);

/// For a study of several sweeps: whether to go on to the next part after a part that returned
/// `part`. A complete part goes on; so does a shard's finished slice (the shard must do its
/// slice of every sweep in one go), recorded in `*pending` for the study to return at its end
/// (return `*pending` if its code is kPartial); an interrupted part stops the study (false).
bool ContinueAfter(const RunContext& context, const StudyStatus& part, StudyStatus* pending);

/// Checks output folder `dir` before a run of the study `study_hash` writes anything to it
/// (reads only). Accepted: a folder that does not exist, an empty one, or one that holds journals
/// or a results.json of this study (journals only with `resume`). Throws InputError naming the
/// file otherwise: a journal or results.json of another study, a journal without --resume, a
/// file in place of the folder, or a non-empty folder with nothing of this study in it (`--out /`).
/// `ignore` names files to pass over (the run's lock file).
void CheckOutputFolder(const std::string& dir, const std::string& study_hash, bool resume,
                       const std::string& ignore = {});

/// Joins shard journals `journal_files` (all written for `study_hash`) into one journal at
/// `merged_path`. Throws InputError when a journal belongs to another study or sweep, or when two
/// journals hold different values for one point (compared bit for bit: a NaN equals a NaN).
/// Returns the number of distinct points merged.
std::size_t MergeJournals(const std::vector<std::string>& journal_files,
                          const std::string& study_hash, const std::string& merged_path);

}  // namespace design::study
