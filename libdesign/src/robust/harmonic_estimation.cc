#include "design/robust/harmonic_estimation.h"

#include <cmath>
#include <string>

#include "design/core/error.h"

namespace design::robust {

HarmonicCoefficientEstimator::HarmonicCoefficientEstimator(int num_channels, int num_harmonics) {
  DESIGN_THROW_UNLESS(num_channels >= 1 && num_harmonics >= 0,
                      "harmonic estimator: needs >= 1 channel and >= 0 harmonics (got " +
                          std::to_string(num_channels) + ", " + std::to_string(num_harmonics) +
                          ")");
  sums_ = Eigen::MatrixXd::Zero(num_channels, 2 * num_harmonics + 1);
}

void HarmonicCoefficientEstimator::Add(const Eigen::VectorXd& sample, double angle_rad,
                                       double angle_increment_rad) {
  DESIGN_THROW_UNLESS(sample.size() == sums_.rows(),
                      "harmonic estimator: a sample of " + std::to_string(sample.size()) +
                          " channels for " + std::to_string(sums_.rows()));
  sums_.col(0) += angle_increment_rad * sample;
  for (int m = 1; m <= num_harmonics(); ++m) {
    sums_.col(2 * m - 1) += (angle_increment_rad * std::sin(m * angle_rad)) * sample;
    sums_.col(2 * m) += (angle_increment_rad * std::cos(m * angle_rad)) * sample;
  }
  ++samples_;
  swept_ += angle_increment_rad;
}

Eigen::VectorXd HarmonicCoefficientEstimator::Estimate() const {
  const int nc = num_channels();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(sums_.size());
  if (!(swept_ > 0)) return out;
  out.head(nc) = sums_.col(0) / swept_;
  for (int c = 1; c < sums_.cols(); ++c) out.segment(c * nc, nc) = 2.0 * sums_.col(c) / swept_;
  return out;
}

void HarmonicCoefficientEstimator::Reset() {
  sums_.setZero();
  samples_ = 0;
  swept_ = 0.0;
}

void HarmonicCoefficientEstimator::Restore(const Eigen::MatrixXd& sums, long samples,
                                           double swept_angle_rad) {
  DESIGN_THROW_UNLESS(sums.rows() == sums_.rows() && sums.cols() == sums_.cols(),
                      "harmonic estimator: restored sums of the wrong size");
  sums_ = sums;
  samples_ = samples;
  swept_ = swept_angle_rad;
}

double RelativeCoefficientError(double signal_to_noise_ratio, double window_s,
                                double sample_period_s) {
  DESIGN_THROW_UNLESS(signal_to_noise_ratio > 0 && window_s > 0 && sample_period_s > 0,
                      "coefficient error: SNR, window and sample period must be > 0");
  return std::sqrt(2.0 * sample_period_s / window_s) / signal_to_noise_ratio;
}

Eigen::MatrixXd IdentifyTransferMatrix(const Eigen::MatrixXd& inputs,
                                       const Eigen::MatrixXd& responses) {
  DESIGN_THROW_UNLESS(inputs.cols() == responses.cols() && inputs.cols() > 0,
                      "identification: inputs and responses need the same number (> 0) of "
                      "experiments (columns)");
  // T [U] = [Y] in the least-squares sense is [U]ᵀ Tᵀ = [Y]ᵀ: one QR of [U]ᵀ.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(inputs.transpose());
  DESIGN_THROW_UNLESS(qr.rank() == inputs.rows(),
                      "identification: the " + std::to_string(inputs.cols()) +
                          " input vectors span only " + std::to_string(qr.rank()) + " of " +
                          std::to_string(inputs.rows()) +
                          " dimensions; use more (p >> dimension) random experiments");
  return qr.solve(responses.transpose()).transpose();
}

Eigen::MatrixXd IdentifyTransferMatrixWithOffset(const Eigen::MatrixXd& inputs,
                                                 const Eigen::MatrixXd& responses,
                                                 Eigen::VectorXd* offset) {
  Eigen::MatrixXd augmented(inputs.rows() + 1, inputs.cols());
  augmented.topRows(inputs.rows()) = inputs;
  augmented.row(inputs.rows()).setOnes();
  const Eigen::MatrixXd t = IdentifyTransferMatrix(augmented, responses);
  if (offset) *offset = t.col(inputs.rows());
  return t.leftCols(inputs.rows());
}

}  // namespace design::robust
