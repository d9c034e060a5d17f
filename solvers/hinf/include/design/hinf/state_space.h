#pragma once
// Continuous-time state-space systems ẋ = A x + B u, y = C x + D u, and the generalised plant
// of H∞ synthesis, partitioned as
//
//        | A  | B1   B2  |        inputs  [w; u]: w exogenous (m1), u controls (m2)
//   P =  |----|----------|        outputs [z; y]: z performance (p1), y measurements (p2)
//        | C1 | D11  D12 |
//        | C2 | D21  D22 |
//
// with the controller u = K y, K = (Ak, Bk, Ck, Dk), closing the lower linear fractional
// transformation F_l(P, K) from w to z (Zhou, Doyle & Glover, Robust and Optimal Control, 1996,
// Sec. 10.2). Everything here is Eigen only: it is the independent side of the checks of the
// SLICOT-based synthesis (the closed loop is formed here, not by SLICOT's SB10LD).

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

namespace design::hinf {

/// A continuous-time LTI system (A, B, C, D): n states, m inputs, p outputs.
struct StateSpace {
  Eigen::MatrixXd A;  ///< n × n
  Eigen::MatrixXd B;  ///< n × m
  Eigen::MatrixXd C;  ///< p × n
  Eigen::MatrixXd D;  ///< p × m
  int num_states() const { return static_cast<int>(A.rows()); }
  int num_inputs() const { return static_cast<int>(D.cols()); }
  int num_outputs() const { return static_cast<int>(D.rows()); }
  /// Checks that the four shapes agree and every entry is finite, naming the bad matrix.
  bool IsValid(std::string* error) const;
};

/// The generalised plant P of H∞ synthesis: a StateSpace whose last `num_controls` inputs are
/// u and whose last `num_measurements` outputs are y.
struct GeneralizedPlant {
  StateSpace system;        ///< (A, [B1 B2], [C1; C2], [D11 D12; D21 D22])
  int num_controls{0};      ///< m2 ≥ 1: columns of B2
  int num_measurements{0};  ///< p2 ≥ 1: rows of C2
  /// Checks the system and that 1 ≤ m2 < m and 1 ≤ p2 < p (w and z must not be empty).
  bool IsValid(std::string* error) const;

  int num_disturbances() const { return system.num_inputs() - num_controls; }      ///< m1
  int num_performance() const { return system.num_outputs() - num_measurements; }  ///< p1
  Eigen::MatrixXd B1() const { return system.B.leftCols(num_disturbances()); }
  Eigen::MatrixXd B2() const { return system.B.rightCols(num_controls); }
  Eigen::MatrixXd C1() const { return system.C.topRows(num_performance()); }
  Eigen::MatrixXd C2() const { return system.C.bottomRows(num_measurements); }
  Eigen::MatrixXd D11() const {
    return system.D.topLeftCorner(num_performance(), num_disturbances());
  }
  Eigen::MatrixXd D12() const { return system.D.topRightCorner(num_performance(), num_controls); }
  Eigen::MatrixXd D21() const {
    return system.D.bottomLeftCorner(num_measurements, num_disturbances());
  }
  Eigen::MatrixXd D22() const { return system.D.bottomRightCorner(num_measurements, num_controls); }
};

/// Builds a GeneralizedPlant from its nine blocks (shapes checked by IsValid, not here).
GeneralizedPlant MakeGeneralizedPlant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B1,
                                      const Eigen::MatrixXd& B2, const Eigen::MatrixXd& C1,
                                      const Eigen::MatrixXd& C2, const Eigen::MatrixXd& D11,
                                      const Eigen::MatrixXd& D12, const Eigen::MatrixXd& D21,
                                      const Eigen::MatrixXd& D22);

/// The closed loop F_l(P, K) from w to z of the plant and a controller K (n_K states, p2 inputs,
/// m2 outputs), states [x; x_K]. With D22 ≠ 0 the loop needs I − D22 Dk invertible; throws
/// InputError if it is not (the interconnection is ill-posed) or if the shapes disagree.
StateSpace LowerLft(const GeneralizedPlant& plant, const StateSpace& controller);

/// max Re λ(A): the system is asymptotically stable iff this is < 0 [1/s]. −∞ for n = 0.
double SpectralAbscissa(const Eigen::MatrixXd& A);

/// G(jω) = C (jωI − A)⁻¹ B + D at one frequency [rad/s] (a dense LU, no factorisation reuse).
Eigen::MatrixXcd FrequencyResponse(const StateSpace& system, double omega_rad_s);

/// The singular values of G(jω), largest first, at each frequency (rows: frequencies).
Eigen::MatrixXd SingularValuesOverFrequency(const StateSpace& system,
                                            const std::vector<double>& omega_rad_s);

}  // namespace design::hinf
