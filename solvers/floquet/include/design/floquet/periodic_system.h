#pragma once
// Linear time-periodic systems E(t) x' = A(t) x, E(t + T) = E(t), A(t + T) = A(t)
// (thesis Eq. 3.28 and 4.9: x' = E(t)^-1 A(t) x with period T = pi / Omega).

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace design::floquet {

/// One harmonic of a matrix Fourier series: sine * sin(k w t) + cosine * cos(k w t).
struct MatrixHarmonic {
  int order{1};            ///< k >= 1, multiple of the fundamental w = 2 pi / T
  Eigen::MatrixXd sine;    ///< coefficient of sin(k w t); empty means zero
  Eigen::MatrixXd cosine;  ///< coefficient of cos(k w t); empty means zero
};

/// A real matrix trigonometric polynomial M(t) = M0 + sum_k [S_k sin(k w t) + C_k cos(k w t)].
struct FourierMatrix {
  Eigen::MatrixXd mean;                   ///< M0, the time average over one period
  std::vector<MatrixHarmonic> harmonics;  ///< distinct orders k >= 1

  /// M(t) evaluated at phase psi = w t [rad] into `out` (sized like `mean`). No allocation.
  void EvaluateAtPhase(double phase_rad, Eigen::Ref<Eigen::MatrixXd> out) const;
  /// True when every harmonic coefficient is empty or exactly zero.
  bool IsConstant() const;
  /// Checks shapes (all n x n like `mean`), orders >= 1 and distinct, finite entries.
  bool IsValid(std::string* error) const;
};

/// Shortest period a system may have [s]: far below any drive's (1 ns is 6e10 RPM), and far
/// above where ln(mu)/T loses every digit of the exponent or T/N underflows.
inline constexpr double kMinPeriodS = 1e-12;

/// E(t) x' = A(t) x given by Fourier coefficients (thesis Eq. 4.9 in first-order form).
/// For the NCV drivelines T = pi / Omega (the coupling terms repeat twice per revolution), so the
/// fundamental w = 2 pi / T = 2 Omega and the 2 Omega, 4 Omega terms are orders 1 and 2.
struct PeriodicSystem {
  double period_s{0.0};            ///< T [s] >= kMinPeriodS
  FourierMatrix A;                 ///< state matrix [units of E / s]
  std::optional<FourierMatrix> E;  ///< descriptor matrix, invertible for all t; identity if empty

  /// Number of states n.
  int num_states() const { return static_cast<int>(A.mean.rows()); }
  /// Checks the period, both Fourier matrices and that E and A have the same size.
  bool IsValid(std::string* error) const;
};

/// E(t) x' = A(t) x given by a callable that writes E(t) and A(t) (both n x n, preallocated) for
/// time t in [0, T). It is called from the step loop, so it must not allocate if the caller wants
/// an allocation-free monodromy, and it must be safe to call concurrently if workspaces are used
/// on several threads.
struct CallablePeriodicSystem {
  /// Writes E(t) and A(t). E is preset to the identity before each call.
  using Evaluator =
      std::function<void(double t_s, Eigen::Ref<Eigen::MatrixXd> E, Eigen::Ref<Eigen::MatrixXd> A)>;
  double period_s{0.0};  ///< T [s] >= kMinPeriodS
  int num_states{0};     ///< n > 0
  Evaluator evaluate;    ///< required
  /// Time averages E0, A0 defining the nominal system E0 x' = A0 x and the constant part
  /// E0^-1 A0 that exponential integrators take exactly. Empty: averaged from 64 samples
  /// (exact for trigonometric polynomials of degree < 64).
  std::optional<Eigen::MatrixXd> mean_E, mean_A;
  /// Checks period, size, evaluator and the means' shapes.
  bool IsValid(std::string* error) const;
};

/// The immutable model that the Floquet algorithms run on (Pinocchio's Model): the explicit form
/// x' = (L + P(t)) x with the constant part L = E0^-1 A0 (the nominal, averaged system) and the
/// periodic part P(t) = E(t)^-1 A(t) - L.
///
/// Structure found here and used by every step: states are permuted internally so that the rows
/// where P(t) can be non-zero come first ("active rows", r of them). For the second-order form
/// E = blockdiag(I, M(t)), A = [0 I; -K(t) -C(t)] only the n/2 velocity rows are active, which
/// halves every product with P. If all harmonic orders share a factor g > 1 the system is
/// periodic with T/g; the monodromy is then Phi(T/g)^g (exact), computed by repeated squaring.
class PreparedSystem {
 public:
  /// Builds the model from Fourier coefficients. Throws InputError for invalid input or a
  /// singular mean descriptor block.
  explicit PreparedSystem(const PeriodicSystem& system);
  /// Builds the model from a callable (all rows active; E(t) solved by LU at each node).
  explicit PreparedSystem(const CallablePeriodicSystem& system);

  /// Number of states n.
  int num_states() const { return n_; }
  /// Number of active rows r (rows of P(t) that can be non-zero).
  int num_active_rows() const { return r_; }
  /// The period T [s] the user gave.
  double period_s() const { return period_s_; }
  /// g: the system repeats g times in T (gcd of the harmonic orders; 1 for callables).
  int period_multiplicity() const { return multiplicity_; }
  /// T / g [s], the interval that is integrated.
  double base_period_s() const { return period_s_ / multiplicity_; }
  /// True if P(t) is identically zero: the monodromy is exp(L T) exactly.
  bool is_constant() const { return constant_; }
  /// Largest harmonic order in units of the base fundamental 2 pi g / T (0 if constant).
  int max_harmonic_order() const { return max_order_; }
  /// max_t ||P(t)||_inf in the internal (balanced) coordinates, where position and velocity rows
  /// of a second-order form are comparable [1/s]: a bound from the coefficients, or sampled at
  /// 64 points when E varies or for callables. Sets the lower bound on the step count.
  double periodic_part_norm_bound() const { return p_norm_bound_; }
  /// L = E0^-1 A0 in the user's state order [1/s].
  Eigen::MatrixXd ConstantPart() const;
  /// E0^-1 A0 + P at phase (explicit frozen system) in the user's state order [1/s].
  Eigen::MatrixXd FrozenExplicitMatrix(double phase_rad) const;
  /// L in the internal coordinates: permuted and balanced, D^-1 Pi L Pi^T D.
  const Eigen::MatrixXd& internal_constant_part() const { return l_; }
  /// perm[i] = user index of internal state i.
  const std::vector<int>& permutation() const { return perm_; }
  /// d: internal state i is user state perm[i] divided by d[i]. Powers of two from the
  /// Parlett-Reinsch balancing (see BalancingScale) of |L| + sum of |P(t)| at 8 samples, so the
  /// similarity is exact. Every
  /// computation runs in these coordinates, which makes the results independent of the units
  /// the user chose (metres vs micrometres, A s for controller states).
  const Eigen::VectorXd& balancing_scale() const { return balance_; }
  /// Writes the user-coordinate matrix D M D^-1 (un-permuted) of an internal-coordinate n x n
  /// matrix M (e.g. a monodromy) into `user`. No allocation.
  void InternalToUser(const Eigen::Ref<const Eigen::MatrixXd>& internal,
                      Eigen::Ref<Eigen::MatrixXd> user) const;

  /// A periodic E(t) whose P(t) = E(t)^-1 A(t) - L is evaluated from its Fourier series (the
  /// harmonics above the last kept are below 1e-15 of max(||P||, ||L||), checked between the
  /// samples) instead of by an LU solve of the E rows per evaluation. False for an explicit or
  /// callable system and for a descriptor series that does not converge by 256 samples.
  bool descriptor_as_series() const { return descriptor_as_series_; }
  /// Largest deviation of that series from the solve at the check points, relative to
  /// max(||P||, ||L||) (0 when not converted) [-].
  double descriptor_series_error() const { return series_error_; }

  /// True if the active rows of P(t) are held as a Fourier series (explicit Fourier input, or a
  /// descriptor system converted to a series): then periodic_orders(), periodic_sine() and
  /// periodic_cosine() give P(t) = sum_k S_k sin(k w_b t) + C_k cos(k w_b t) in the internal
  /// coordinates (r x n each, w_b = 2 pi / base period).
  bool has_periodic_series() const { return kind_ == Kind::kExplicitFourier; }
  const std::vector<int>& periodic_orders() const { return orders_; }             ///< k
  const std::vector<Eigen::MatrixXd>& periodic_sine() const { return p_sin_; }    ///< S_k
  const std::vector<Eigen::MatrixXd>& periodic_cosine() const { return p_cos_; }  ///< C_k

  /// Scratch for EvaluatePeriodicRows, sized from the model.
  struct Scratch {
    Eigen::MatrixXd e, a, y;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  };
  /// Allocates scratch of the right sizes.
  Scratch MakeScratch() const;
  /// True if `scratch` (made by MakeScratch of some system) serves this system: a system
  /// with a time-varying E needs the descriptor scratch that an explicit one does not have.
  bool ScratchFits(const Scratch& scratch) const;
  /// Writes the r active rows of P(t) (internal coordinates, r x n) for time t in base-period
  /// coordinates [s]. No allocation with Fourier input.
  void EvaluatePeriodicRows(double t_s, Scratch* scratch, Eigen::Ref<Eigen::MatrixXd> out) const;

 private:
  enum class Kind { kExplicitFourier, kDescriptorFourier, kCallable };
  void Balance();
  void Finish();
  void ConvertDescriptorToSeries(std::vector<Eigen::MatrixXd> samples, Scratch* scratch);
  Kind kind_{Kind::kExplicitFourier};
  int n_{0}, r_{0}, re_{0};  // states, active rows, rows where E differs from identity
  bool e_coupled_{false};    // E[0:re, re:n] not identically zero
  double period_s_{0.0};
  int multiplicity_{1};
  int max_order_{0};
  bool constant_{true};
  double p_norm_bound_{0.0};
  bool descriptor_as_series_{false};  // a descriptor system evaluated as a series,
  double series_error_{0.0};          // with this checked error
  std::vector<int> perm_;
  Eigen::MatrixXd l_;
  Eigen::VectorXd balance_;  // balancing scale d of the permuted L; l_ = D^-1 L D
  // kExplicitFourier: rows 0..r of E0^-1 A_k (sine, cosine), internal order, orders in base units.
  std::vector<int> orders_;
  std::vector<Eigen::MatrixXd> p_sin_, p_cos_;
  // kDescriptorFourier: permuted E and A series.
  FourierMatrix e_perm_, a_perm_;
  // kCallable
  CallablePeriodicSystem::Evaluator evaluator_;
};

}  // namespace design::floquet
