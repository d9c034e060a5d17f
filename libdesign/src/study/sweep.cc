#include "design/study/sweep.h"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "design/core/error.h"
#include "design/parallel/distributed_for.h"
#include "design/parallel/executor.h"
#include "replicated.h"

namespace design::study {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- Grid

Grid::Grid(std::vector<GridAxis> axes) : axes_(std::move(axes)) {
  for (const auto& a : axes_) DESIGN_DEMAND(!a.values.empty());
}

std::size_t Grid::size() const {
  if (axes_.empty()) return 0;
  std::size_t n = 1;
  for (const auto& a : axes_) n *= a.values.size();
  return n;
}

std::vector<double> Grid::Point(std::size_t index) const {
  std::vector<double> p(axes_.size());
  for (std::size_t k = axes_.size(); k-- > 0;) {
    const std::size_t m = axes_[k].values.size();
    p[k] = axes_[k].values[index % m];
    index /= m;
  }
  return p;
}

GridAxis ReadAxis(const Table& table, std::string_view key, const Unit& unit, const Range& range,
                  const std::string& si_name) {
  GridAxis axis;
  axis.name = si_name;
  if (table.IsTable(key)) {
    // Subtable, not OptionalSubtable: the axis is required, as a table or as an array.
    const Table sub = table.Subtable(key);
    const double from = sub.Number("from", range);
    const double to = sub.Number("to", range);
    const auto count = sub.Integer("count", 1, 1000000);
    if (count == 1 && from != to) sub.Fail("count", "count = 1 needs from == to");
    for (long long i = 0; i < count; ++i) {
      const double t = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
      axis.values.push_back(unit.scale * (from + (to - from) * t));
    }
    return axis;
  }
  // An array: reuse the range-checked readers (they also reject a missing key and echo the
  // values in SI, as the table form's from/to/count are).
  axis.values =
      unit.suffix[0] == '\0' ? table.Numbers(key, range, 1) : table.Quantities(key, unit, range, 1);
  return axis;
}

// ---------------------------------------------------------------- journal

namespace {

struct JournalHeader {
  std::string sweep;
  std::string study_hash;
  std::size_t grid_size{0};
  std::vector<std::string> columns;
};

nlohmann::json HeaderJson(const JournalHeader& h) {
  return {{"design_journal", 1},
          {"sweep", h.sweep},
          {"study_hash", h.study_hash},
          {"grid_size", h.grid_size},
          {"columns", h.columns}};
}

// A journal row's values: numbers, or "nan", "inf", "-inf" (see LineOf); null (how earlier
// journals stored NaN) reads as NaN.
std::vector<double> ValuesOf(const nlohmann::json& v, const std::string& path) {
  std::vector<double> out;
  out.reserve(v.size());
  for (const nlohmann::json& x : v) {
    if (x.is_number()) {
      out.push_back(x.get<double>());
    } else if (x.is_string() && x.get<std::string>() == "inf") {
      out.push_back(std::numeric_limits<double>::infinity());
    } else if (x.is_string() && x.get<std::string>() == "-inf") {
      out.push_back(-std::numeric_limits<double>::infinity());
    } else if (x.is_null() || (x.is_string() && x.get<std::string>() == "nan")) {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
    } else {
      throw InputError(path + ": a journal value is not a number: " + x.dump());
    }
  }
  return out;
}

struct JournalContents {
  bool exists{false};
  JournalHeader header;
  std::map<std::size_t, std::vector<double>> rows;
  // Parts of points computed in parts (SweepInParts), by point and key.
  std::map<std::size_t, PointParts::Saved> parts;
  std::uintmax_t good_bytes{0};  // length of the intact prefix (a torn last line is dropped)
};

JournalContents ReadJournal(const std::string& path) {
  JournalContents c;
  std::ifstream is(path, std::ios::binary);
  if (!is) return c;
  c.exists = true;
  std::string line;
  std::uintmax_t offset = 0;
  bool first = true;
  while (std::getline(is, line)) {
    const bool complete_line = !is.eof();  // getline hit '\n'
    if (!complete_line) break;             // torn tail from a killed writer
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      break;  // a torn or garbled line: everything before it is intact
    }
    if (first) {
      if (!j.contains("design_journal")) {
        throw InputError(path + ": not a design journal");
      }
      c.header.sweep = j.at("sweep").get<std::string>();
      c.header.study_hash = j.at("study_hash").get<std::string>();
      c.header.grid_size = j.at("grid_size").get<std::size_t>();
      c.header.columns = j.at("columns").get<std::vector<std::string>>();
      first = false;
    } else if (j.contains("p")) {
      // Kept only while the point has no line of its own: a resume needs the parts of the
      // points in flight, and a full-box map's journal holds millions of finished ones.
      const std::size_t i = j.at("i").get<std::size_t>();
      if (!c.rows.count(i)) {
        c.parts[i].emplace(j.at("p").get<std::uint64_t>(), ValuesOf(j.at("v"), path));
      }
    } else {
      const std::size_t i = j.at("i").get<std::size_t>();
      c.rows.emplace(i, ValuesOf(j.at("v"), path));
      c.parts.erase(i);
    }
    offset += line.size() + 1;
    c.good_bytes = offset;
  }
  if (first) c.exists = false;  // empty or only a torn header: start afresh
  return c;
}

void CheckHeader(const JournalContents& c, const JournalHeader& expected, const std::string& path) {
  if (c.header.study_hash != expected.study_hash) {
    throw InputError(path + " was written by a different study (inputs hash " +
                     c.header.study_hash + ", this study " + expected.study_hash +
                     "): use a fresh --out folder");
  }
  if (c.header.sweep != expected.sweep || c.header.grid_size != expected.grid_size ||
      c.header.columns != expected.columns) {
    throw InputError(path + " belongs to another sweep or grid: use a fresh --out folder");
  }
}

// A journal line {"i":index,"v":[...]}, or {"i":index,"p":part,"v":[...]} for a part.
std::string LineOf(std::size_t index, const std::vector<double>& v,
                   const std::uint64_t* part = nullptr) {
  nlohmann::json values = nlohmann::json::array();
  for (double x : v) {
    // JSON has no NaN or infinity (nlohmann writes them as null); a study's NaN ("not
    // computed") and +-inf must come back as they were.
    if (std::isfinite(x)) {
      values.push_back(x);
    } else {
      values.push_back(std::isnan(x) ? "nan" : x > 0 ? "inf" : "-inf");
    }
  }
  nlohmann::json j{{"i", index}, {"v", values}};
  if (part) j["p"] = *part;
  return j.dump() + "\n";
}

}  // namespace

namespace {

// Bytes of the finished sweep rank 0 sends to the other ranks: the counts, then (complete
// only) every point's outputs in index order, doubles bit for bit.
void PutU64(std::string* s, std::uint64_t v) { s->append(reinterpret_cast<const char*>(&v), 8); }
void PutF64(std::string* s, double v) { s->append(reinterpret_cast<const char*>(&v), 8); }
// CPU seconds of the calling thread (a point's cost whatever the machine's load).
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <typename T>
T GetPod(const std::string& s, std::size_t* pos) {
  DESIGN_DEMAND(*pos + sizeof(T) <= s.size());
  T v;
  std::memcpy(&v, s.data() + *pos, sizeof(T));
  *pos += sizeof(T);
  return v;
}

}  // namespace

PointParts::PointParts(const Saved* saved,
                       std::function<void(std::uint64_t key, std::vector<double>&& values)> save,
                       const std::atomic<bool>* cancel)
    : saved_(saved), save_(std::move(save)), cancel_(cancel) {}

std::vector<double> PointParts::Get(std::uint64_t key,
                                    const std::function<std::vector<double>()>& compute) {
  if (saved_) {
    if (const auto it = saved_->find(key); it != saved_->end()) {
      ++recovered_;
      return it->second;
    }
  }
  if (cancel_ && cancel_->load(std::memory_order_relaxed)) throw parallel::PointAbandoned();
  std::vector<double> values = compute();
  save_(key, std::vector<double>(values));
  return values;
}

SweepResult RunSweep(RunContext& context, const SweepSpec& spec,
                     const std::function<ErasedWorkspace()>& make_workspace,
                     const PointFunction& point_function) {
  return RunSweepInParts(
      context, spec, make_workspace,
      [&point_function](const std::vector<double>& point, std::size_t index, void* ws,
                        PointParts&) { return point_function(point, index, ws); });
}

namespace {

// Bytes of the parts of the points `todo` that the journal holds (rank 0 sends them to the
// other ranks, which may be handed any of those points).
std::string EncodeParts(const std::map<std::size_t, PointParts::Saved>& parts,
                        const std::vector<std::size_t>& todo) {
  std::string bytes;
  for (std::size_t i : todo) {
    const auto it = parts.find(i);
    if (it == parts.end()) continue;
    for (const auto& [key, values] : it->second) {
      PutU64(&bytes, i);
      PutU64(&bytes, key);
      PutU64(&bytes, values.size());
      for (double v : values) PutF64(&bytes, v);
    }
  }
  return bytes;
}

std::map<std::size_t, PointParts::Saved> DecodeParts(const std::string& bytes) {
  std::map<std::size_t, PointParts::Saved> parts;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const auto i = static_cast<std::size_t>(GetPod<std::uint64_t>(bytes, &pos));
    const std::uint64_t key = GetPod<std::uint64_t>(bytes, &pos);
    std::vector<double> values(static_cast<std::size_t>(GetPod<std::uint64_t>(bytes, &pos)));
    for (double& v : values) v = GetPod<double>(bytes, &pos);
    parts[i].emplace(key, std::move(values));
  }
  return parts;
}

}  // namespace

SweepResult RunSweepInParts(RunContext& context, const SweepSpec& spec,
                            const std::function<ErasedWorkspace()>& make_workspace,
                            const PartedPointFunction& point_function) {
  const RunOptions& opt = context.options();
  parallel::ProcessGroup* group =
      opt.processes != nullptr && opt.processes->size() > 1 ? opt.processes : nullptr;
  const bool root = group == nullptr || group->rank() == 0;
  const std::string path = context.output().File("journal-" + spec.name + ".jsonl");
  const std::size_t n = spec.grid.size();
  const std::size_t num_columns = spec.output_columns.size();
  JournalHeader header{spec.name, context.study_hash(), n, spec.output_columns};
  if (group) {
    std::string step = "sweep " + spec.name + " of " + std::to_string(n) + " points:";
    for (const auto& c : spec.output_columns) step += " " + c;
    internal::AgreeOnStep(*group, step);
  }

  // Rank 0 (or the one process) owns the journal: it reads what is saved, decides what is left
  // to compute, and appends every result. The other ranks only compute what it hands out.
  JournalContents journal;
  std::vector<std::size_t> todo;
  std::size_t mine = 0;
  std::FILE* f = nullptr;
  struct FileCloser {
    std::FILE*& f;
    ~FileCloser() {
      if (f) std::fclose(f);
    }
  } closer{f};
  // Every journal write is checked: a full disk stops the sweep at once (the exception ends the
  // parallel loop and the program exits 4) instead of computing on with nothing saved. What
  // was written stays resumable: a torn last line is dropped on --resume.
  auto write = [&](const std::string& text) {
    errno = 0;
    if (std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fflush(f) != 0) {
      const int e = errno;
      throw std::runtime_error("cannot write journal " + path + ": " +
                               (e ? std::strerror(e) : "write failed") +
                               "; the points saved so far are kept: free space, then run again "
                               "with --resume");
    }
  };
  const std::string saved_parts = internal::OnRootForAll(group, [&]() -> std::string {
    journal = ReadJournal(path);
    if (journal.exists) {
      if (!opt.resume) {
        throw InputError(path +
                         " exists: run with --resume to continue it, or choose another --out");
      }
      CheckHeader(journal, header, path);
      fs::resize_file(path, journal.good_bytes);  // drop a torn last line before appending
    } else {
      journal.rows.clear();
    }
    // Points this run is responsible for and still has to compute.
    const std::size_t shard_count =
        spec.whole_in_every_shard ? 1 : static_cast<std::size_t>(opt.shard_count);
    const std::size_t shard_index = spec.whole_in_every_shard ? 0 : opt.shard_index;
    for (std::size_t i = 0; i < n; ++i) {
      if (i % shard_count != shard_index) continue;
      ++mine;
      if (!journal.rows.count(i)) todo.push_back(i);
    }
    if (!todo.empty() && opt.no_compute) {
      throw InputError("sweep " + spec.name + ": " + std::to_string(todo.size()) + " of " +
                       std::to_string(n) + " points are missing from the merged journals " +
                       "(is a shard missing?)");
    }
    if (spec.relative_cost && opt.cost_order) {
      // Largest cost first, ties (and a NaN cost, read as the least) in index order.
      std::vector<double> cost(n, -HUGE_VAL);
      for (std::size_t i : todo) {
        const double c = spec.relative_cost(spec.grid.Point(i), i);
        cost[i] = std::isnan(c) ? -HUGE_VAL : c;
      }
      std::stable_sort(todo.begin(), todo.end(),
                       [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    }
    if (!todo.empty()) {
      f = std::fopen(path.c_str(), journal.exists ? "ab" : "wb");
      if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
      if (!journal.exists) write(HeaderJson(header).dump() + "\n");
    }
    return group ? EncodeParts(journal.parts, todo) : std::string();
  });
  if (!root) journal.parts = DecodeParts(saved_parts);

  SweepResult result;
  result.recovered = journal.rows.size();
  std::mutex mutex;  // guards the journal file, the in-memory rows and progress
  std::size_t done_mine = mine - todo.size();
  // A finished point: written and flushed to the kernel before it counts as done (a kill -9
  // after this loses nothing). Called with `mutex` held, or on rank 0's talking thread.
  std::size_t recorded = 0;
  auto record = [&](std::size_t index, std::vector<double>&& out) {
    DESIGN_DEMAND(out.size() == num_columns);
    write(LineOf(index, out));
    journal.rows.emplace(index, std::move(out));
    ++recorded;
    context.progress().Update(++done_mine);
  };
  // A part of a point: journalled at once (with `mutex` held, or on rank 0's talking thread).
  auto record_part = [&](std::size_t index, std::uint64_t key, std::vector<double>&& values) {
    write(LineOf(index, values, &key));
    ++result.parts_computed;
  };
  const int threads = std::max(1, opt.parallelism.num_threads);
  std::vector<ErasedWorkspace> workspaces;
  workspaces.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) workspaces.emplace_back(nullptr, [](void*) {});
  // `journal.parts` is only read while the points are computed.
  auto compute = [&](std::size_t index, int thread, const parallel::PartEmitter& emit) {
    ErasedWorkspace& ws = workspaces[static_cast<std::size_t>(thread)];
    if (!ws) ws = make_workspace();
    const auto saved = journal.parts.find(index);
    PointParts parts(saved == journal.parts.end() ? nullptr : &saved->second, emit,
                     context.cancel());
    return point_function(spec.grid.Point(index), index, ws.get(), parts);
  };

  if (root) context.progress().Start(spec.name, mine, done_mine);
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json schedule{
      {"sweep", spec.name}, {"ranks", group ? group->size() : 1}, {"threads_per_rank", threads}};
  if (group == nullptr) {
    std::vector<double> busy(static_cast<std::size_t>(threads), 0.0);
    std::vector<double> cpu(static_cast<std::size_t>(threads), 0.0);
    const parallel::ParallelForSummary summary = parallel::ParallelForIndex(
        opt.parallelism, todo.size(),
        [&](std::size_t k, int thread) {
          const auto start = std::chrono::steady_clock::now();
          const double cpu_start = ThreadCpuSeconds();
          const parallel::PartEmitter emit = [&, k](std::uint64_t key,
                                                    std::vector<double>&& values) {
            std::lock_guard<std::mutex> lock(mutex);
            record_part(todo[k], key, std::move(values));
          };
          std::vector<double> out;
          bool abandoned = false;
          try {
            out = compute(todo[k], thread, emit);
          } catch (const parallel::PointAbandoned&) {
            abandoned = true;  // stopped between two parts: those saved are kept
          }
          busy[static_cast<std::size_t>(thread)] +=
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          cpu[static_cast<std::size_t>(thread)] += ThreadCpuSeconds() - cpu_start;
          if (abandoned) return;
          std::lock_guard<std::mutex> lock(mutex);
          record(todo[k], std::move(out));
        },
        context.cancel());
    result.computed = recorded;
    // A point abandoned between two parts after every index was claimed also leaves the
    // sweep interrupted.
    result.cancelled = summary.cancelled || (context.cancelled() && recorded < todo.size());
    schedule["busy_s_per_thread"] = busy;
    schedule["cpu_s_per_thread"] = cpu;
  } else {
    const parallel::DistributedForSummary summary = parallel::DistributedFor(
        *group, opt.parallelism, todo, compute, record, record_part, context.cancel());
    result.computed = summary.completed;
    result.cancelled = summary.cancelled;
    schedule["busy_s"] = summary.busy_s;
    schedule["cpu_s"] = summary.cpu_s;
    schedule["points"] = summary.points;
    schedule["chunks"] = summary.chunks;
  }
  if (root) context.progress().Finish();
  schedule["computed"] = result.computed;
  if (result.parts_computed > 0) schedule["parts_computed"] = result.parts_computed;
  schedule["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Rank 0 closes the journal and tells every rank how the sweep ended, with the whole table
  // when it is complete: every rank then goes on with the same input.
  const std::string outcome = internal::OnRootForAll(group, [&]() -> std::string {
    if (f) {
      const bool synced = ::fsync(fileno(f)) == 0 || errno == EINVAL;  // EINVAL: no fsync (pipe)
      const int e = errno;
      const bool closed = std::fclose(f) == 0;
      f = nullptr;
      if (!synced || !closed) {
        throw std::runtime_error("cannot write journal " + path + ": " + std::strerror(e));
      }
    }
    bool complete = journal.rows.size() >= n;
    for (std::size_t i = 0; complete && i < n; ++i) {
      if (!journal.rows.count(i)) complete = false;
    }
    std::string bytes;
    if (group == nullptr) {
      result.complete = complete;
      return bytes;
    }
    PutU64(&bytes, complete ? 1 : 0);
    PutU64(&bytes, result.cancelled ? 1 : 0);
    PutU64(&bytes, result.computed);
    PutU64(&bytes, result.recovered);
    for (std::size_t i = 0; complete && i < n; ++i) {
      for (double v : journal.rows.at(i)) PutF64(&bytes, v);
    }
    return bytes;
  });
  if (group) {
    std::size_t pos = 0;
    result.complete = GetPod<std::uint64_t>(outcome, &pos) != 0;
    result.cancelled = GetPod<std::uint64_t>(outcome, &pos) != 0;
    result.computed = GetPod<std::uint64_t>(outcome, &pos);
    result.recovered = GetPod<std::uint64_t>(outcome, &pos);
    if (!root && result.complete) {
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<double> v(num_columns);
        for (double& x : v) x = GetPod<double>(outcome, &pos);
        journal.rows.emplace(i, std::move(v));
      }
    }
  }
  if (result.computed > 0 && root) context.schedule().push_back(schedule);
  if (!result.complete) return result;

  for (const auto& a : spec.grid.axes()) result.table.columns.push_back(a.name);
  for (const auto& c : spec.output_columns) result.table.columns.push_back(c);
  result.table.rows.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> row = spec.grid.Point(i);
    const auto& out = journal.rows.at(i);
    row.insert(row.end(), out.begin(), out.end());
    result.table.rows.push_back(std::move(row));
  }
  return result;
}

void CheckOutputFolder(const std::string& dir, const std::string& study_hash, bool resume,
                       const std::string& ignore) {
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st)) throw InputError("output folder " + dir + " is a file, not a folder");
  bool ours = false, empty = true;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name == ignore) continue;
    empty = false;
    const std::string path = e.path().string();
    if (name.rfind("journal-", 0) == 0 && e.path().extension() == ".jsonl") {
      const JournalContents c = ReadJournal(path);
      if (!c.exists) continue;  // an empty or torn header: RunSweep starts it afresh
      if (c.header.study_hash != study_hash) {
        throw InputError(path + " was written by a different study (inputs hash " +
                         c.header.study_hash + ", this study " + study_hash +
                         "): use a fresh --out folder");
      }
      if (!resume) {
        throw InputError(path +
                         " exists: run with --resume to continue it, or choose another --out");
      }
      ours = true;
    } else if (name.rfind("history", 0) == 0 && e.path().extension() == ".jsonl") {
      // An optimiser's evaluation history (design/optimize/history.h): the only record an
      // interrupted optimisation leaves before its first sweep. Its header is checked against
      // the problem when it is replayed, so here it only has to be resumed, not overwritten.
      if (!resume) {
        throw InputError(path +
                         " exists: run with --resume to continue it, or choose another --out");
      }
      ours = true;
    } else if (e.path().extension() == ".checkpoint") {
      // A time simulation's checkpoint (design/robust/avc_simulation.h); the kind checks its
      // study hash when it reads it.
      if (!resume) {
        throw InputError(path +
                         " exists: run with --resume to continue it, or choose another --out");
      }
      ours = true;
    } else if (name == "results.json") {
      nlohmann::json j;
      try {
        std::ifstream is(path);
        j = nlohmann::json::parse(is);
      } catch (const std::exception&) {
      }
      const nlohmann::json* hash = j.is_object() && j.contains("study") && j["study"].is_object() &&
                                           j["study"].contains("inputs_hash")
                                       ? &j["study"]["inputs_hash"]
                                       : nullptr;
      if (!hash || !hash->is_string() || hash->get<std::string>() != study_hash) {
        throw InputError(path +
                         " holds the results of a different study: use a fresh --out folder");
      }
      ours = true;
    }
  }
  if (ec) throw InputError("cannot read output folder " + dir + ": " + ec.message());
  if (!empty && !ours) {
    throw InputError("output folder " + dir +
                     " is not empty and holds no journal or results of this study: choose a new "
                     "or empty --out folder");
  }
}

std::size_t MergeJournals(const std::vector<std::string>& journal_files,
                          const std::string& study_hash, const std::string& merged_path) {
  DESIGN_THROW_UNLESS(!journal_files.empty(), "merge: no journals given");
  JournalHeader header;
  std::map<std::size_t, std::vector<double>> rows;
  for (std::size_t k = 0; k < journal_files.size(); ++k) {
    const JournalContents c = ReadJournal(journal_files[k]);
    if (!c.exists) throw InputError("merge: " + journal_files[k] + " is not a journal");
    if (k == 0) {
      header = c.header;
      if (header.study_hash != study_hash) {
        throw InputError("merge: " + journal_files[k] + " was written by a different study");
      }
    } else {
      CheckHeader(c, header, journal_files[k]);
    }
    for (const auto& [i, v] : c.rows) {
      auto [it, inserted] = rows.emplace(i, v);
      // Bit for bit: shards computed the same point the same way, and NaN ("not computed")
      // must equal NaN (operator== said "differs" for the same shard merged twice).
      const bool same =
          it->second.size() == v.size() &&
          (v.empty() || std::memcmp(it->second.data(), v.data(), v.size() * sizeof(double)) == 0);
      if (!inserted && !same) {
        throw InputError("merge: point " + std::to_string(i) + " differs between shards");
      }
    }
  }
  std::ofstream os(merged_path, std::ios::binary | std::ios::trunc);
  os << HeaderJson(header).dump() << '\n';
  for (const auto& [i, v] : rows) os << LineOf(i, v);
  if (!os) throw std::runtime_error("cannot write " + merged_path);
  return rows.size();
}

}  // namespace design::study

namespace design::study {

StudyStatus IncompleteStatus(const RunContext& context, const SweepSpec& spec,
                             const SweepResult& result) {
  StudyStatus s;
  s.code = StudyStatus::Code::kPartial;
  const RunOptions& o = context.options();
  const std::string where = context.output().File("journal-" + spec.name + ".jsonl");
  if (result.cancelled) {
    s.message =
        "interrupted: " + std::to_string(result.recovered + result.computed) + " of " +
        std::to_string(spec.grid.size()) + " points of sweep '" + spec.name + "' are saved in " +
        where +
        (result.parts_computed > 0 ? ", with the " + std::to_string(result.parts_computed) +
                                         " parts this run computed (a full-box map's box points)"
                                   : std::string()) +
        "; run again with --resume to finish";
  } else {
    s.message = "shard " + std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count) +
                " done: its slice of every sweep is in the output folder (first: " + where +
                "); join the shards with `design merge`";
  }
  return s;
}

bool ContinueAfter(const RunContext& context, const StudyStatus& part, StudyStatus* pending) {
  if (part.code == StudyStatus::Code::kComplete) return true;
  if (context.cancelled() || context.options().shard_count == 1) {
    *pending = part;
    return false;
  }
  if (pending->code == StudyStatus::Code::kComplete) *pending = part;
  return true;
}

}  // namespace design::study
