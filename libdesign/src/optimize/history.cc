#include "design/optimize/history.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "design/core/error.h"

namespace design::optimize {
namespace {

using nlohmann::json;

// The exact bit patterns of every value: two points share a key iff they are the same vector.
std::string Key(const DesignPoint& point) {
  const std::size_t nc = static_cast<std::size_t>(point.continuous.size());
  std::string key((nc + point.discrete.size()) * sizeof(double) + 1, '\0');
  if (nc > 0) std::memcpy(&key[0], point.continuous.data(), nc * sizeof(double));
  key[nc * sizeof(double)] = '|';  // separates a continuous value from a discrete one
  if (!point.discrete.empty()) {
    std::memcpy(&key[nc * sizeof(double) + 1], point.discrete.data(),
                point.discrete.size() * sizeof(double));
  }
  return key;
}

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

double FromJson(const json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

json Array(const double* v, std::size_t n) {
  json a = json::array();
  for (std::size_t i = 0; i < n; ++i) a.push_back(Number(v[i]));
  return a;
}

std::vector<double> Doubles(const json& a) {
  std::vector<double> v;
  v.reserve(a.size());
  for (const auto& e : a) v.push_back(FromJson(e));
  return v;
}

Eigen::VectorXd Vector(const json& a) {
  const std::vector<double> v = Doubles(a);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

json Header(const Problem& problem) {
  json h;
  json c = json::array(), d = json::array(), o = json::array(), g = json::array();
  for (const auto& p : problem.space.continuous) c.push_back(p.name);
  for (const auto& p : problem.space.discrete) d.push_back(p.name);
  for (const auto& p : problem.objectives) o.push_back(p.name);
  for (const auto& p : problem.constraints) g.push_back(p.name);
  h["continuous"] = c;
  h["discrete"] = d;
  h["objectives"] = o;
  h["constraints"] = g;
  return json{{"header", h}};
}

json Line(const DesignPoint& point, const Evaluation& e, double seconds) {
  json line;
  line["x"] = Array(point.continuous.data(), static_cast<std::size_t>(point.continuous.size()));
  line["discrete"] = Array(point.discrete.data(), point.discrete.size());
  line["objectives"] = Array(e.objectives.data(), e.objectives.size());
  line["constraints"] = Array(e.constraints.data(), e.constraints.size());
  line["seconds"] = seconds;
  if (!e.objective_gradients.empty() || !e.constraint_gradients.empty()) {
    json og = json::array(), cg = json::array();
    for (const auto& g : e.objective_gradients) {
      og.push_back(Array(g.data(), static_cast<std::size_t>(g.size())));
    }
    for (const auto& g : e.constraint_gradients) {
      cg.push_back(Array(g.data(), static_cast<std::size_t>(g.size())));
    }
    line["objective_gradients"] = og;
    line["constraint_gradients"] = cg;
  }
  return line;
}

}  // namespace

bool HistoryOptions::IsValid(std::string* /*error*/) const { return true; }

EvaluationStore::EvaluationStore(const Problem& problem, const HistoryOptions& options)
    : problem_(problem) {
  if (options.path.empty()) return;
  const json header = Header(problem);
  bool have_header = false;
  bool cut_short = false;
  std::vector<std::string> good_lines;  // to rewrite the file if its last line was cut short
  if (options.resume) {
    std::ifstream in(options.path);
    std::string text;
    std::size_t line_number = 0;
    while (in && std::getline(in, text)) {
      ++line_number;
      if (text.empty()) continue;
      json line = json::parse(text, nullptr, /*allow_exceptions=*/false);
      // A line cut short by the interruption is the only one allowed to be unreadable.
      if (line.is_discarded()) {
        DESIGN_THROW_UNLESS(
            in.peek() == std::char_traits<char>::eof(),
            "history " + options.path + ": line " + std::to_string(line_number) + " is not JSON");
        cut_short = true;
        break;
      }
      if (line.contains("header")) {
        DESIGN_THROW_UNLESS(line == header, "history " + options.path +
                                                ": written for another problem (header " +
                                                line.dump() + ", expected " + header.dump() + ")");
        have_header = true;
        good_lines.push_back(text);
        continue;
      }
      DESIGN_THROW_UNLESS(have_header,
                          "history " + options.path + ": evaluations before the header line");
      DesignPoint point;
      point.continuous = Vector(line.at("x"));
      point.discrete = Doubles(line.at("discrete"));
      CachedEvaluation cached;
      cached.evaluation.objectives = Doubles(line.at("objectives"));
      cached.evaluation.constraints = Doubles(line.at("constraints"));
      if (line.contains("objective_gradients")) {
        for (const auto& g : line["objective_gradients"]) {
          cached.evaluation.objective_gradients.push_back(Vector(g));
        }
        for (const auto& g : line["constraint_gradients"]) {
          cached.evaluation.constraint_gradients.push_back(Vector(g));
        }
      }
      cached.seconds = line.value("seconds", 0.0);
      cached.replayed = true;
      DESIGN_THROW_UNLESS(point.continuous.size() == problem.space.num_continuous() &&
                              point.discrete.size() == problem.space.discrete.size() &&
                              cached.evaluation.objectives.size() == problem.objectives.size() &&
                              cached.evaluation.constraints.size() == problem.constraints.size(),
                          "history " + options.path + ": line " + std::to_string(line_number) +
                              " has the wrong sizes");
      if (cache_.emplace(Key(point), std::move(cached)).second) ++replayed_;
      good_lines.push_back(text);
    }
  }
  const bool append = have_header && !cut_short;
  history_.open(options.path, append ? std::ios::app : std::ios::trunc);
  DESIGN_THROW_UNLESS(history_.good(), "history " + options.path + ": cannot open for writing");
  if (have_header && cut_short) {
    for (const auto& text : good_lines) history_ << text << '\n';
    history_.flush();
  } else if (!have_header) {
    history_ << header.dump() << '\n';
    history_.flush();
  }
}

EvaluationStore::~EvaluationStore() = default;

bool EvaluationStore::Lookup(const DesignPoint& point, CachedEvaluation* out) const {
  const std::string key = Key(point);
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = cache_.find(key);
  if (it == cache_.end()) return false;
  if (out) *out = it->second;
  return true;
}

bool EvaluationStore::Insert(const DesignPoint& point, const Evaluation& evaluation,
                             double seconds) {
  std::string key = Key(point);
  std::lock_guard<std::mutex> lock(mutex_);
  CachedEvaluation cached{evaluation, seconds, false};
  if (!cache_.emplace(std::move(key), std::move(cached)).second) return false;
  if (history_.is_open()) {
    history_ << Line(point, evaluation, seconds).dump() << '\n';
    history_.flush();  // the line survives an interruption of the process
  }
  ++inserted_;
  if (hook_) hook_(inserted_);
  return true;
}

std::size_t EvaluationStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cache_.size();
}

std::vector<std::pair<DesignPoint, CachedEvaluation>> EvaluationStore::Entries() const {
  const std::size_t nc = static_cast<std::size_t>(problem_.space.num_continuous());
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::pair<DesignPoint, CachedEvaluation>> out;
  out.reserve(cache_.size());
  for (const auto& [key, cached] : cache_) {
    // The key's layout (Key above): nc continuous doubles, '|', the discrete doubles.
    DesignPoint point;
    point.continuous.resize(static_cast<Eigen::Index>(nc));
    if (nc > 0) std::memcpy(point.continuous.data(), key.data(), nc * sizeof(double));
    point.discrete.resize((key.size() - 1) / sizeof(double) - nc);
    if (!point.discrete.empty()) {
      std::memcpy(point.discrete.data(), key.data() + nc * sizeof(double) + 1,
                  point.discrete.size() * sizeof(double));
    }
    out.emplace_back(std::move(point), cached);
  }
  return out;
}

Evaluation EvaluateThroughStore(const Problem& problem, Evaluator& evaluator,
                                EvaluationStore* store, const DesignPoint& point, bool* cached,
                                double* seconds) {
  if (store) {
    CachedEvaluation hit;
    if (store->Lookup(point, &hit)) {
      if (cached) *cached = true;
      if (seconds) *seconds = hit.seconds;
      return hit.evaluation;
    }
  }
  if (cached) *cached = false;
  Evaluation e;
  const auto t0 = std::chrono::steady_clock::now();
  evaluator.Evaluate(point, &e);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  DESIGN_THROW_UNLESS(e.objectives.size() == problem.objectives.size(),
                      "evaluator returned " + std::to_string(e.objectives.size()) +
                          " objectives for " + std::to_string(problem.objectives.size()));
  DESIGN_THROW_UNLESS(e.constraints.size() == problem.constraints.size(),
                      "evaluator returned " + std::to_string(e.constraints.size()) +
                          " constraints for " + std::to_string(problem.constraints.size()));
  if (evaluator.ProvidesGradients()) {
    const Eigen::Index n = problem.space.num_continuous();
    bool sizes = e.objective_gradients.size() == e.objectives.size() &&
                 e.constraint_gradients.size() == e.constraints.size();
    for (const auto& g : e.objective_gradients) sizes = sizes && g.size() == n;
    for (const auto& g : e.constraint_gradients) sizes = sizes && g.size() == n;
    DESIGN_THROW_UNLESS(sizes,
                        "evaluator provides gradients but returned the wrong number or "
                        "size of objective_gradients / constraint_gradients");
  }
  if (seconds) *seconds = dt;
  if (store) store->Insert(point, e, dt);
  return e;
}

}  // namespace design::optimize
