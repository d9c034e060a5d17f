// What a multistart over the ranks of an MPI job sends (internal.h): evaluations, start results
// and the store's contents as doubles or bytes, bit for bit (the ranks run the same program on
// the same kind of machine, so a value arrives as it was computed).

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "design/core/error.h"
#include "internal.h"

namespace design::optimize::internal {
namespace {

// Message tags of the optimiser (design/parallel uses 101-108, the study engine 201-202).
constexpr int kTagStore = 301;
constexpr int kTagStarts = 302;

void PutCount(std::size_t n, std::vector<double>* out) { out->push_back(static_cast<double>(n)); }

std::size_t GetCount(const std::vector<double>& in, std::size_t* pos) {
  DESIGN_DEMAND(*pos < in.size());
  const double v = in[(*pos)++];
  DESIGN_DEMAND(v >= 0 && v == static_cast<double>(static_cast<std::size_t>(v)));
  return static_cast<std::size_t>(v);
}

void PutVector(const double* v, std::size_t n, std::vector<double>* out) {
  PutCount(n, out);
  out->insert(out->end(), v, v + n);
}

std::vector<double> GetVector(const std::vector<double>& in, std::size_t* pos) {
  const std::size_t n = GetCount(in, pos);
  DESIGN_DEMAND(*pos + n <= in.size());
  std::vector<double> v(in.begin() + static_cast<std::ptrdiff_t>(*pos),
                        in.begin() + static_cast<std::ptrdiff_t>(*pos + n));
  *pos += n;
  return v;
}

void PutEigen(const Eigen::VectorXd& v, std::vector<double>* out) {
  PutVector(v.data(), static_cast<std::size_t>(v.size()), out);
}

Eigen::VectorXd GetEigen(const std::vector<double>& in, std::size_t* pos) {
  const std::vector<double> v = GetVector(in, pos);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

void PutVectors(const std::vector<Eigen::VectorXd>& vs, std::vector<double>* out) {
  PutCount(vs.size(), out);
  for (const Eigen::VectorXd& v : vs) PutEigen(v, out);
}

std::vector<Eigen::VectorXd> GetVectors(const std::vector<double>& in, std::size_t* pos) {
  std::vector<Eigen::VectorXd> vs(GetCount(in, pos));
  for (Eigen::VectorXd& v : vs) v = GetEigen(in, pos);
  return vs;
}

std::string ToBytes(const std::vector<double>& v) {
  std::string s(v.size() * sizeof(double), '\0');
  if (!v.empty()) std::memcpy(s.data(), v.data(), s.size());
  return s;
}

std::vector<double> FromBytes(const std::string& s) {
  DESIGN_DEMAND(s.size() % sizeof(double) == 0);
  std::vector<double> v(s.size() / sizeof(double));
  if (!v.empty()) std::memcpy(v.data(), s.data(), s.size());
  return v;
}

}  // namespace

void AppendEvaluation(const DesignPoint& point, const Evaluation& evaluation, double seconds,
                      std::vector<double>* out) {
  PutEigen(point.continuous, out);
  PutVector(point.discrete.data(), point.discrete.size(), out);
  PutVector(evaluation.objectives.data(), evaluation.objectives.size(), out);
  PutVector(evaluation.constraints.data(), evaluation.constraints.size(), out);
  PutVectors(evaluation.objective_gradients, out);
  PutVectors(evaluation.constraint_gradients, out);
  out->push_back(seconds);
}

void ReadEvaluation(const std::vector<double>& in, std::size_t* pos, DesignPoint* point,
                    Evaluation* evaluation, double* seconds) {
  point->continuous = GetEigen(in, pos);
  point->discrete = GetVector(in, pos);
  evaluation->objectives = GetVector(in, pos);
  evaluation->constraints = GetVector(in, pos);
  evaluation->objective_gradients = GetVectors(in, pos);
  evaluation->constraint_gradients = GetVectors(in, pos);
  DESIGN_DEMAND(*pos < in.size());
  *seconds = in[(*pos)++];
}

std::vector<double> EncodeStart(const StartResult& r) {
  std::vector<double> out;
  for (const double v : {static_cast<double>(r.start), static_cast<double>(r.combination),
                         static_cast<double>(static_cast<int>(r.status)), r.best_objective,
                         r.best_violation, r.feasible ? 1.0 : 0.0, static_cast<double>(r.requests),
                         static_cast<double>(r.evaluations), static_cast<double>(r.nan_evaluations),
                         static_cast<double>(r.iterations), r.wall_seconds}) {
    out.push_back(v);
  }
  PutCount(r.message.size(), &out);
  for (const char c : r.message) out.push_back(static_cast<double>(static_cast<unsigned char>(c)));
  PutEigen(r.start_point, &out);
  AppendEvaluation(r.best, r.best_evaluation, 0.0, &out);
  const IpoptWarmStart& w = r.ipopt_multipliers;
  for (const Eigen::VectorXd* v : {&w.scaled_point, &w.constraint_multipliers,
                                   &w.lower_bound_multipliers, &w.upper_bound_multipliers}) {
    PutEigen(*v, &out);
  }
  return out;
}

StartResult DecodeStart(const std::vector<double>& in) {
  StartResult r;
  DESIGN_DEMAND(in.size() >= 11);
  std::size_t pos = 0;
  r.start = static_cast<int>(in[pos++]);
  r.combination = static_cast<std::size_t>(in[pos++]);
  r.status = static_cast<Status>(static_cast<int>(in[pos++]));
  r.best_objective = in[pos++];
  r.best_violation = in[pos++];
  r.feasible = in[pos++] != 0.0;
  r.requests = static_cast<int>(in[pos++]);
  r.evaluations = static_cast<int>(in[pos++]);
  r.nan_evaluations = static_cast<int>(in[pos++]);
  r.iterations = static_cast<int>(in[pos++]);
  r.wall_seconds = in[pos++];
  const std::size_t length = GetCount(in, &pos);
  DESIGN_DEMAND(pos + length <= in.size());
  for (std::size_t k = 0; k < length; ++k) r.message.push_back(static_cast<char>(in[pos++]));
  r.start_point = GetEigen(in, &pos);
  double unused = 0.0;
  ReadEvaluation(in, &pos, &r.best, &r.best_evaluation, &unused);
  IpoptWarmStart& w = r.ipopt_multipliers;
  for (Eigen::VectorXd* v : {&w.scaled_point, &w.constraint_multipliers, &w.lower_bound_multipliers,
                             &w.upper_bound_multipliers}) {
    *v = GetEigen(in, &pos);
  }
  DESIGN_DEMAND(pos == in.size());
  return r;
}

void ShareStore(parallel::ProcessGroup& group, EvaluationStore* store) {
  std::vector<double> all;
  if (group.rank() == 0) {
    for (const auto& [point, cached] : store->Entries()) {
      AppendEvaluation(point, cached.evaluation, cached.seconds, &all);
    }
  }
  std::string bytes = ToBytes(all);
  parallel::Broadcast(group, 0, kTagStore, &bytes);
  if (group.rank() == 0) return;
  all = FromBytes(bytes);
  for (std::size_t pos = 0; pos < all.size();) {
    DesignPoint point;
    Evaluation evaluation;
    double seconds = 0.0;
    ReadEvaluation(all, &pos, &point, &evaluation, &seconds);
    store->Insert(point, evaluation, seconds);
  }
}

void ShareStarts(parallel::ProcessGroup& group, std::vector<StartResult>* starts,
                 std::size_t* replayed, std::vector<std::size_t>* starts_per_rank) {
  std::vector<double> all;
  if (group.rank() == 0) {
    PutCount(*replayed, &all);
    PutCount(starts_per_rank->size(), &all);
    for (std::size_t n : *starts_per_rank) PutCount(n, &all);
    for (const StartResult& r : *starts) {
      const std::vector<double> one = EncodeStart(r);
      PutVector(one.data(), one.size(), &all);
    }
  }
  std::string bytes = ToBytes(all);
  parallel::Broadcast(group, 0, kTagStarts, &bytes);
  if (group.rank() == 0) return;
  all = FromBytes(bytes);
  std::size_t pos = 0;
  *replayed = GetCount(all, &pos);
  starts_per_rank->resize(GetCount(all, &pos));
  for (std::size_t& n : *starts_per_rank) n = GetCount(all, &pos);
  for (StartResult& r : *starts) r = DecodeStart(GetVector(all, &pos));
  DESIGN_DEMAND(pos == all.size());
}

}  // namespace design::optimize::internal
