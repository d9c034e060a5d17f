#pragma once
// The signal processing of the sampled harmonic adaptive controller (thesis Ch. 4.5.2 and
// 7.3.2, Figs. 4.16, 7.14, 7.16): the harmonic Fourier-coefficient (HFC) estimator that turns
// sampled measurements into Ŷ_i, its noise statistics (Eq. 7.9–7.15, Fig. 7.17), and the
// batch least-squares identification of T̂_yu from random harmonic inputs (Eq. 7.16).
//
// The estimator is the moving-average correlation of Eq. 7.8 evaluated once per AVC update over
// the window of length T_conv that ends at the update (Fig. 7.16): a moving-average filter read
// at the update instant equals the window sum, so only the window's sums are kept (no sample
// history; a simulation checkpoint stays small). With the shaft angle θ_k at each sample and
// the angle increment Δθ_k = Ω_k T_s, the rectangle rule of Eq. 7.8 over the angle is
//
//   ŷ_0 = Σ y_k Δθ_k / Σ Δθ_k,   ŷ_sm = 2 Σ y_k sin(mθ_k) Δθ_k / Σ Δθ_k,   (cos alike),
//
// which at constant speed is (2/N) Σ y_k sin(mθ_k) over the N samples of N_p revolutions, and
// during a run-up still integrates over the angle the window swept. Stacking as Eq. 4.18 / 7.7:
// [y_0; y_s1; y_c1; …; y_sn_h; y_cn_h], each block one entry per channel.
//
// Noise (Eq. 7.10–7.14): with white sampled noise of standard deviation σ_e on every sample,
// the estimate of y_sm has variance 2σ_e²/N (N samples in the window), so its error relative to
// the coefficient is Δ = (1/SNR) √(2/N) = (1/SNR) √(2 T_s / T_conv), SNR = |y_sm| / σ_e
// (Eq. 7.13). The thesis writes the continuous-time form 2σ_e²/(N_p T_p), which is the same
// with σ_e² read per unit bandwidth of the sampled noise (σ_e² T_s).

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace design::robust {

/// The window sums of Eq. 7.8 for `num_channels` channels and harmonics 1..num_harmonics.
class HarmonicCoefficientEstimator {
 public:
  /// Sums for `num_channels` ≥ 1 channels and `num_harmonics` ≥ 0 harmonics (throws InputError
  /// otherwise).
  HarmonicCoefficientEstimator(int num_channels, int num_harmonics);

  /// Adds one sample y (num_channels) taken at shaft angle θ [rad] with angle increment Δθ =
  /// Ω T_s [rad] (> 0; the weight of the sample).
  void Add(const Eigen::VectorXd& sample, double angle_rad, double angle_increment_rad);
  /// Ŷ stacked as Eq. 7.7 ((2 n_h + 1) num_channels); zero before any sample.
  Eigen::VectorXd Estimate() const;
  /// Forgets the window (the next one starts).
  void Reset();

  int num_channels() const { return static_cast<int>(sums_.rows()); }
  int num_harmonics() const { return static_cast<int>((sums_.cols() - 1) / 2); }
  /// Number of samples since the last Reset.
  long samples() const { return samples_; }
  /// Σ Δθ since the last Reset [rad].
  double swept_angle_rad() const { return swept_; }

  /// The raw state (for checkpoints): sums (channels × (2 n_h + 1)), samples, swept angle.
  const Eigen::MatrixXd& sums() const { return sums_; }
  /// Restores a state written by sums() and the two counters (sizes must match).
  void Restore(const Eigen::MatrixXd& sums, long samples, double swept_angle_rad);

 private:
  Eigen::MatrixXd sums_;  // column 0: Σ y Δθ; 2m − 1: Σ y sin mθ Δθ; 2m: Σ y cos mθ Δθ
  long samples_{0};
  double swept_{0.0};
};

/// Δ of Eq. 7.14: the relative standard deviation (1/SNR) √(2/N) of a sine or cosine
/// coefficient estimated from N = T_conv / T_s samples at signal-to-noise ratio SNR (> 0).
double RelativeCoefficientError(double signal_to_noise_ratio, double window_s,
                                double sample_period_s);

/// T̂_yu by batch least squares from p input/response pairs (Eq. 7.16):
///   T̂ = [Y_1 … Y_p][U_1 … U_p]ᵀ ([U_1 … U_p][U_1 … U_p]ᵀ)⁻¹,
/// solved by a column-pivoting QR of [U]ᵀ (not by forming the normal equations). `inputs` and
/// `responses` are one column per experiment (the response with the disturbance part removed,
/// or with a constant column appended to the inputs). Throws InputError when the inputs do not
/// span their space (p below their dimension, or repeated experiments).
Eigen::MatrixXd IdentifyTransferMatrix(const Eigen::MatrixXd& inputs,
                                       const Eigen::MatrixXd& responses);

/// The same with an unknown constant response Y_d (Y_i = T U_i + Y_d): the inputs are augmented
/// by a row of ones and the last column of the solution is returned in `*offset`.
Eigen::MatrixXd IdentifyTransferMatrixWithOffset(const Eigen::MatrixXd& inputs,
                                                 const Eigen::MatrixXd& responses,
                                                 Eigen::VectorXd* offset);

}  // namespace design::robust
