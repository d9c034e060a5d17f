#pragma once
// A small study kind used to test the machinery (input, sweeps, journals, resume, shards)
// independently of any physics: f(x, y) = sin(x)·cos(y) + x·y/7 over a grid, and a column h
// that is NaN, +inf, -inf or x by the point index (non-finite values must survive journals).
// With `[grid] parts = n` every point is computed in n journalled parts (SweepInParts), f being
// the sum of the parts' values: the machinery of full-box maps, whose points are whole boxes.

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>

#include "design/study/study_kind.h"
#include "design/study/sweep.h"

namespace design::study::testing {

/// A toy study file: 23 × 7 points (x over −90…90°, y at seven angles).
inline constexpr const char* kToyStudyText =
    "kind = \"toy\"\n[grid]\nx_deg = { from = -90, to = 90, count = 23 }\n"
    "y_deg = [0, 10, 20, 30, 45, 60, 90]\n";

/// The toy study with every point computed in 5 parts.
inline constexpr const char* kToyPartsStudyText =
    "kind = \"toy\"\n[grid]\nx_deg = { from = -90, to = 90, count = 23 }\n"
    "y_deg = [0, 10, 20, 30, 45, 60, 90]\nparts = 5\n";

/// Per-thread scratch, to check that workspaces do not leak into results.
struct ToyWorkspace {
  std::vector<double> scratch = std::vector<double>(16, 0.0);
};

struct ToyHooks {
  /// Set the cancel flag after this many computed points (0: never).
  std::size_t cancel_after{0};
  std::atomic<std::size_t>* computed{nullptr};
  std::atomic<bool>* cancel{nullptr};
  int sleep_us{0};
  /// Parts computed (parts mode: the cancel flag is then set at the first part from the
  /// `cancel_after`-th on that is not the last of its point).
  std::atomic<std::size_t>* parts_computed{nullptr};

  /// Parts mode: sets *cancel inside a point once `n` parts are computed, counting them in
  /// *count; each part sleeps `sleep_us`.
  static ToyHooks StopAfterParts(std::size_t n, std::atomic<bool>* cancel,
                                 std::atomic<std::size_t>* count, int sleep_us = 0) {
    ToyHooks h;
    h.cancel_after = n;
    h.cancel = cancel;
    h.parts_computed = count;
    h.sleep_us = sleep_us;
    return h;
  }
  /// Parts mode: only counts the parts computed in *count.
  static ToyHooks CountParts(std::atomic<std::size_t>* count) {
    ToyHooks h;
    h.parts_computed = count;
    return h;
  }
};

class ToyStudy final : public PreparedStudy {
 public:
  ToyStudy(Grid grid, int parts, ToyHooks hooks)
      : grid_(std::move(grid)), parts_(parts), hooks_(hooks) {}
  StudyStatus Run(RunContext& context) const override {
    // Written before the sweep, as real studies write their model tables: a run refused for
    // its output folder must not have touched this file.
    CsvTable axes;
    axes.columns = {"axis", "values"};
    for (std::size_t a = 0; a < grid_.axes().size(); ++a) {
      axes.rows.push_back(
          {static_cast<double>(a), static_cast<double>(grid_.axes()[a].values.size())});
    }
    context.output().WriteTable("toy_grid.csv", axes);
    SweepSpec spec{"toy", grid_, {"f", "g", "h"}};
    const SweepResult r =
        parts_ > 0
            ? RunInParts(context, spec)
            : Sweep<ToyWorkspace>(
                  context, spec, [] { return ToyWorkspace{}; },
                  [this](const std::vector<double>& p, std::size_t index, ToyWorkspace& ws) {
                    if (hooks_.sleep_us)
                      std::this_thread::sleep_for(std::chrono::microseconds(hooks_.sleep_us));
                    ws.scratch[index % ws.scratch.size()] += 1.0;  // history must not matter
                    if (hooks_.computed && hooks_.cancel) {
                      if (++*hooks_.computed >= hooks_.cancel_after) hooks_.cancel->store(true);
                    }
                    const double x = p[0], y = p[1];
                    const double inf = std::numeric_limits<double>::infinity();
                    const double h[] = {std::numeric_limits<double>::quiet_NaN(), inf, -inf, x};
                    return std::vector<double>{std::sin(x) * std::cos(y) + x * y / 7.0,
                                               std::exp(-x * x) / (1.0 + y * y), h[index % 4]};
                  });
    if (!r.complete) return IncompleteStatus(context, spec, r);
    context.output().WriteTable("toy.csv", r.table);
    context.results()["points"] = r.table.rows.size();
    return {StudyStatus::Code::kComplete, "toy done"};
  }

 private:
  // f = the sum of `parts_` parts, each a function of the point and the part's key alone.
  SweepResult RunInParts(RunContext& context, const SweepSpec& spec) const {
    return SweepInParts<ToyWorkspace>(
        context, spec, [] { return ToyWorkspace{}; },
        [this](const std::vector<double>& p, std::size_t index, ToyWorkspace&, PointParts& parts) {
          double f = 0.0;
          for (int k = 0; k < parts_; ++k) {
            f += parts.Get(static_cast<std::uint64_t>(k), [&] {
              if (hooks_.sleep_us)
                std::this_thread::sleep_for(std::chrono::microseconds(hooks_.sleep_us));
              // The stop is asked for inside a point (never at its last part), so that this
              // point is left with saved parts.
              const std::size_t n = hooks_.parts_computed ? ++*hooks_.parts_computed : 0;
              if (hooks_.cancel && n >= hooks_.cancel_after && k + 1 < parts_) {
                hooks_.cancel->store(true);
              }
              return std::vector<double>{std::cos(p[0] * (k + 1)) + p[1] / (k + 1)};
            })[0];
          }
          return std::vector<double>{f, static_cast<double>(parts_), static_cast<double>(index)};
        });
  }

  Grid grid_;
  int parts_;
  ToyHooks hooks_;
};

class ToyKind final : public StudyKind {
 public:
  explicit ToyKind(ToyHooks hooks = {}) : hooks_(hooks) {}
  std::string name() const override { return "toy"; }
  std::string summary() const override { return "test study"; }
  std::string needs() const override { return "[grid] x_deg, y_deg"; }
  std::unique_ptr<PreparedStudy> Prepare(const Table& root) const override {
    const Table g = root.Subtable("grid");
    Grid grid({ReadAxis(g, "x_deg", unit::kDegree, Range::Closed(-360, 360), "x_rad"),
               ReadAxis(g, "y_deg", unit::kDegree, Range::Closed(-360, 360), "y_rad")});
    const int parts = static_cast<int>(g.Integer("parts", 0, 100, 0));
    return std::make_unique<ToyStudy>(std::move(grid), parts, hooks_);
  }

 private:
  ToyHooks hooks_;
};

inline StudyRegistry ToyRegistry(ToyHooks hooks = {}) {
  StudyRegistry r;
  r.Add(std::make_unique<ToyKind>(hooks));
  return r;
}

}  // namespace design::study::testing
