#include "design/analysis/frequency_response.h"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "design/core/error.h"

namespace design::analysis {

using cd = std::complex<double>;

bool FrequencyResponseOptions::IsValid(std::string* error) const {
  if (!(singular_tolerance > 0 && singular_tolerance < 1)) {
    if (error) *error = "singular_tolerance must be in (0, 1)";
    return false;
  }
  return true;
}

Eigen::VectorXcd FrequencyResponse::Entry(int output, int input) const {
  Eigen::VectorXcd h(static_cast<Eigen::Index>(response.size()));
  for (std::size_t k = 0; k < response.size(); ++k) {
    DESIGN_THROW_UNLESS(
        output >= 0 && output < response[k].rows() && input >= 0 && input < response[k].cols(),
        "FrequencyResponse::Entry: output or input out of range");
    h(static_cast<Eigen::Index>(k)) = response[k](output, input);
  }
  return h;
}

Eigen::VectorXd FrequencyResponse::Magnitude(int output, int input) const {
  return Entry(output, input).cwiseAbs();
}

Eigen::VectorXd FrequencyResponse::PhaseRad(int output, int input) const {
  const Eigen::VectorXcd h = Entry(output, input);
  Eigen::VectorXd p(h.size());
  for (Eigen::Index k = 0; k < h.size(); ++k) p(k) = std::arg(h(k));
  return p;
}

FrequencyResponse SecondOrderFrequencyResponse(const Eigen::MatrixXd& M, const Eigen::MatrixXd& C,
                                               const Eigen::MatrixXd& K, const Eigen::MatrixXd& B,
                                               const Eigen::MatrixXd& Cout,
                                               const std::vector<double>& omega,
                                               const FrequencyResponseOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "FrequencyResponseOptions." + error);
  const Eigen::Index n = K.rows();
  DESIGN_THROW_UNLESS(
      n > 0 && K.cols() == n && M.rows() == n && M.cols() == n && C.rows() == n && C.cols() == n,
      "SecondOrderFrequencyResponse: M, C, K must be square of one size");
  DESIGN_THROW_UNLESS(B.rows() == n && Cout.cols() == n,
                      "SecondOrderFrequencyResponse: input matrix needs n rows, output matrix n "
                      "columns");
  for (double w : omega) {
    DESIGN_THROW_UNLESS(w >= 0 && std::isfinite(w),
                        "SecondOrderFrequencyResponse: frequencies must be >= 0");
  }
  FrequencyResponse r;
  r.omega_rad_s = omega;
  r.response.reserve(omega.size());
  const cd i(0.0, 1.0);
  const Eigen::MatrixXcd Bc = B.cast<cd>();
  const int order = options.quantity == ResponseQuantity::kDisplacement ? 0
                    : options.quantity == ResponseQuantity::kVelocity   ? 1
                                                                        : 2;
  for (double w : omega) {
    const Eigen::MatrixXcd Z = (K - w * w * M).cast<cd>() + (i * w) * C.cast<cd>();
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(Z);
    const Eigen::MatrixXcd Q = lu.solve(Bc);
    const double residual = (Z * Q - Bc).norm();
    if (!Q.allFinite() || residual > options.singular_tolerance * std::max(Bc.norm(), 1e-300)) {
      std::ostringstream os;
      os << "dynamic stiffness singular at " << w << " rad/s (undamped resonance?)";
      r.message = os.str();
      return r;
    }
    r.response.push_back(std::pow(i * w, order) * (Cout.cast<cd>() * Q));
  }
  r.status = Status::kSuccess;
  r.message = std::to_string(Cout.rows()) + " outputs x " + std::to_string(B.cols()) +
              " inputs at " + std::to_string(omega.size()) + " frequencies";
  return r;
}

FrequencyResponse RotorFrequencyResponse(const model::RotorModel& model, double speed_rad_s,
                                         const std::vector<ForceInput>& inputs,
                                         const std::vector<ResponseOutput>& outputs,
                                         const std::vector<double>& omega,
                                         const FrequencyResponseOptions& options) {
  DESIGN_THROW_UNLESS(!inputs.empty() && !outputs.empty(),
                      "RotorFrequencyResponse: need at least one input and one output");
  const int n = model.num_dofs();
  Eigen::MatrixXd B(n, inputs.size()), Cout(outputs.size(), n);
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    B.col(static_cast<Eigen::Index>(k)) = model.DofRow(inputs[k].at, inputs[k].dof).transpose();
  }
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    Cout.row(static_cast<Eigen::Index>(k)) = model.DofRow(outputs[k].at, outputs[k].dof);
  }
  const model::SystemMatrices m = model.MatricesAt(speed_rad_s);
  return SecondOrderFrequencyResponse(m.mass, m.damping, m.stiffness, B, Cout, omega, options);
}

}  // namespace design::analysis
