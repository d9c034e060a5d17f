#include "design/study/results/hinf.h"

#include <cmath>

#include "design/study/output.h"

namespace design::study {

bool HasController(const hinf::HinfSynthesisResult& r) {
  return r.status == hinf::SynthesisStatus::kOk || r.status == hinf::SynthesisStatus::kNotConverged;
}

nlohmann::json ToJson(const HinfStudyResults& r) {
  nlohmann::json j;
  j["states"] = r.states;
  j["disturbances"] = r.disturbances;
  j["controls"] = r.controls;
  j["performance_outputs"] = r.performance_outputs;
  j["measurements"] = r.measurements;
  const hinf::HinfSynthesisResult& s = r.synthesis;
  j["status"] = hinf::StatusName(s.status);
  j["message"] = s.message;
  j["summary"] = s.BriefReport();
  nlohmann::json zeros = nlohmann::json::array();
  for (const auto& z : r.control_path_zeros.zeros) zeros.push_back({z.real(), z.imag()});
  j["control_path_zeros_per_s"] = zeros;
  if (!HasController(s)) return j;
  j["gamma"] = s.gamma;
  j["gamma_lower"] = s.gamma_lower;
  j["cheap_lower_bound"] = s.cheap_lower_bound;
  j["initial_gamma_given"] = s.initial_gamma_given;
  j["initial_gamma_used"] = s.initial_gamma_used;
  j["sb10fd_calls"] = s.iterations;
  j["relative_tolerance"] = r.relative_tolerance;
  j["rcond"] = {s.rcond[0], s.rcond[1], s.rcond[2], s.rcond[3]};
  j["regularization"] = {{"control_weight_used", s.control_weight_used},
                         {"measurement_noise_weight_used", s.measurement_noise_weight_used},
                         {"gamma_at_tenth_weights", std::isfinite(s.gamma_at_tenth_weights)
                                                        ? nlohmann::json(s.gamma_at_tenth_weights)
                                                        : nlohmann::json(nullptr)}};
  j["controller"] = {{"A", MatrixRows(s.controller.A)},
                     {"B", MatrixRows(s.controller.B)},
                     {"C", MatrixRows(s.controller.C)},
                     {"D", MatrixRows(s.controller.D)}};
  j["closed_loop_spectral_abscissa_per_s"] = s.closed_loop_spectral_abscissa;
  if (r.closed_loop_norm) {
    const HinfClosedLoopNormCheck& c = *r.closed_loop_norm;
    j["closed_loop_norm"] = {{"ab13dd", c.ab13dd.norm},
                             {"hamiltonian_bisection", c.hamiltonian_bisection.norm},
                             {"relative_difference", c.relative_difference},
                             {"peak_frequency_rad_s", c.ab13dd.peak_frequency_rad_s},
                             {"plant_as_given_ab13dd", c.plant_as_given.norm},
                             {"within_gamma_bracket", c.within_gamma_bracket}};
  }
  return j;
}

}  // namespace design::study
