#include "design/study/results/floquet.h"

#include <cmath>

namespace design::study {

std::string FloquetVerdictName(floquet::Verdict v) {
  switch (v) {
    case floquet::Verdict::kStable:
      return "stable";
    case floquet::Verdict::kUnstable:
      return "unstable";
    default:
      return "marginal";
  }
}

nlohmann::json ToJson(const FloquetStudyResults& r) {
  nlohmann::json j;
  j["states"] = r.states;
  j["period_s"] = r.period_s;
  if (r.frozen_phase) {
    const floquet::FrozenPhaseResult& f = *r.frozen_phase;
    j["frozen_phase"] = {{"message", f.message},
                         {"worst_phase_rad", f.worst_phase_rad},
                         {"max_real_exponent_per_s", f.max_real_exponent_per_s},
                         {"verdict", FloquetVerdictName(f.verdict)}};
  }
  if (r.floquet) {
    const floquet::FloquetResult& f = *r.floquet;
    j["status"] = f.status == floquet::FloquetStatus::kConverged        ? "converged"
                  : f.status == floquet::FloquetStatus::kVerdictDecided ? "verdict_decided"
                  : f.status == floquet::FloquetStatus::kNotConverged   ? "not_converged"
                                                                        : "failed";
    j["message"] = f.message;
    j["summary"] = f.BriefReport();
    j["verdict"] = FloquetVerdictName(f.verdict);
    j["max_real_exponent_per_s"] = f.max_real_exponent_per_s;
    j["spectral_radius"] = f.spectral_radius;
    j["steps_per_base_period"] = f.steps;
    j["period_multiplicity"] = f.period_multiplicity;
    j["estimated_multiplier_error"] = f.estimated_multiplier_error;
    nlohmann::json list = nlohmann::json::array();
    for (const floquet::FloquetMultiplier& m : f.multipliers) {
      list.push_back({{"multiplier", {m.multiplier.real(), m.multiplier.imag()}},
                      {"abs", std::abs(m.multiplier)},
                      {"exponent_per_s", {m.exponent_per_s.real(), m.exponent_per_s.imag()}},
                      {"frequency_rad_s", m.frequency_rad_s},
                      {"nominal_mode", m.nominal_mode},
                      {"participation", m.participation},
                      {"convergence_error", m.convergence_error}});
    }
    j["multipliers"] = list;
  }
  return j;
}

}  // namespace design::study
