#pragma once
// Matrix exponential and the phi-functions of exponential integrators, into preallocated storage.

#include <Eigen/Dense>

namespace design::floquet {

/// What Expm() did: Pade degree (3, 5, 7, 9 or 13) and number of squarings.
struct ExpmInfo {
  int pade_degree{0};  ///< degree m of the [m/m] Pade approximant used
  int squarings{0};    ///< s in exp(A) = r_m(A / 2^s)^(2^s)
};

/// Preallocated storage for Expm() on n x n matrices. One per thread; reusing it for matrices of
/// the size it was built for performs no heap allocation.
class ExpmWorkspace {
 public:
  /// Storage for n x n exponentials (n >= 0).
  explicit ExpmWorkspace(int n = 0);
  /// Re-sizes the storage (allocates); a no-op when n is the current size.
  void Resize(int n);
  /// The matrix size this workspace serves.
  int size() const { return static_cast<int>(a_.rows()); }

 private:
  friend ExpmInfo Expm(const Eigen::Ref<const Eigen::MatrixXd>& a, ExpmWorkspace* ws,
                       Eigen::Ref<Eigen::MatrixXd> out);
  Eigen::MatrixXd a_, a2_, a4_, a6_, u_, v_, tmp_;
  Eigen::VectorXd scale_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

/// Writes exp(a) into `out` by scaling and squaring with the [m/m] Pade approximants of
/// Higham, "The scaling and squaring method for the matrix exponential revisited", SIAM J. Matrix
/// Anal. Appl. 26 (2005) 1179-1193, Alg. 2.3 (theta_m table, m in {3,5,7,9,13}), after an exact
/// power-of-two diagonal balancing (Parlett-Reinsch) which lowers the norm of second-order
/// state matrices [0 I; -K/m -C/m] from ~omega^2 to ~omega. `a` and `out` are n x n with
/// n = ws->size() and must not alias. No heap allocation for n up to ~120 (beyond that Eigen's
/// GEMM takes its packing buffers from the heap).
ExpmInfo Expm(const Eigen::Ref<const Eigen::MatrixXd>& a, ExpmWorkspace* ws,
              Eigen::Ref<Eigen::MatrixXd> out);

/// Exact power-of-two diagonal scaling d with D^-1 A D balanced (Parlett & Reinsch, Numer.
/// Math. 13 (1969) 293-304; LAPACK dgebal without permutations).
Eigen::VectorXd BalancingScale(const Eigen::MatrixXd& a);

/// The functions phi_0 = exp, phi_1, phi_2, phi_3 of one n x n matrix Z, where
/// phi_k(Z) = sum_j Z^j / (j + k)!  (Hochbruck & Ostermann, "Exponential integrators",
/// Acta Numerica 19 (2010) 209-286, Eq. 2.10).
struct PhiFunctions {
  Eigen::MatrixXd phi[4];  ///< phi[k] = phi_k(Z)
};

/// phi_0..phi_3 of `z`: balancing, scaling by 2^-s to norm <= 1/2, a degree-16 Taylor sum for
/// phi_3 (truncation < 1e-19), phi_2, phi_1, phi_0 from phi_{k-1}(Z) = Z phi_k(Z) + I/(k-1)!,
/// then s doublings phi_k(2Z) = 2^-k [phi_0(Z) phi_k(Z) + sum_{j=1..k} phi_j(Z)/(k-j)!]
/// (Skaflestad & Wright, Appl. Numer. Math. 59 (2009) 783-799, Eq. 3.2). Set-up cost only:
/// this allocates.
PhiFunctions ComputePhiFunctions(const Eigen::MatrixXd& z);

/// phi_k(2Z) from phi_k(Z), k = 0..3, by the doubling relation above.
PhiFunctions DoublePhiFunctions(const PhiFunctions& half);

}  // namespace design::floquet
