// Controller blocks against their transfer functions evaluated directly, series composition
// against the product of the parts, and the Padé approximant against the exact delay e^{−sτ}.

#include "design/control/controller_blocks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <vector>

#include "control_test_util.h"
#include "design/control/axis_controller.h"
#include "design/core/error.h"
#include "design/core/units.h"

namespace design::control {
namespace {
using Complex = std::complex<double>;
constexpr double kTwoPi = 2.0 * units::kPi;
// Block realisations vs closed-form transfer functions: a handful of flops each, so agreement to
// 1e-11 relative is expected over 1 Hz … 100 kHz (the LU of sI − A is well conditioned there).
constexpr double kTransferFunctionTolerance = 1e-11;

std::vector<double> TestFrequencies() {
  std::vector<double> w;
  for (double f = 1.0; f <= 1e5; f *= 1.37) w.push_back(kTwoPi * f);
  return w;
}

// Worst relative error of a block against a callable transfer function over TestFrequencies().
template <typename Tf>
double WorstRelativeError(const SisoBlock& block, Tf tf) {
  double worst = 0.0;
  for (double w : TestFrequencies()) {
    const Complex s(0.0, w);
    const Complex ref = tf(s);
    worst = std::max(worst, std::abs(Evaluate(block, s) - ref) / std::max(std::abs(ref), 1e-300));
  }
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  testing::ReportAchieved(std::string(info->name()) + ": G(jw) vs transfer function", worst);
  return worst;
}

TEST(ControlBlocks, PidPureAndRolledOff) {
  PidOptions pid{15000.0, 175.0, 1000.0, 0.0};
  const SisoBlock pure = PidBlock(pid);
  EXPECT_EQ(pure.num_states(), 1);  // the integrator only
  EXPECT_EQ(pure.E, -175.0);
  EXPECT_LT(
      WorstRelativeError(pure, [&](Complex s) { return -(15000.0 + 1000.0 / s + 175.0 * s); }),
      kTransferFunctionTolerance);
  pid.derivative_rolloff_hz = 2000.0;
  const double wd = kTwoPi * 2000.0;
  const SisoBlock rolled = PidBlock(pid);
  EXPECT_TRUE(rolled.IsProper());
  EXPECT_EQ(rolled.num_states(), 2);
  EXPECT_LT(
      WorstRelativeError(
          rolled, [&](Complex s) { return -(15000.0 + 1000.0 / s + 175.0 * s * wd / (s + wd)); }),
      kTransferFunctionTolerance);
  // No integrator state when k_I = 0 (it would be a marginal eigenvalue at zero).
  EXPECT_EQ(PidBlock(PidOptions{5000.0, 4.0, 0.0, 0.0}).num_states(), 0);
}

TEST(ControlBlocks, FiltersMatchTheirTransferFunctions) {
  const double wa = kTwoPi * 550.0;
  EXPECT_LT(
      WorstRelativeError(FirstOrderLowPassBlock({550.0}), [&](Complex s) { return wa / (s + wa); }),
      kTransferFunctionTolerance);
  const double wz = kTwoPi * 100.0;
  const double wp = kTwoPi * 200.0;
  EXPECT_LT(WorstRelativeError(LeadLagBlock({100.0, 200.0}),
                               [&](Complex s) { return (1.0 + s / wz) / (1.0 + s / wp); }),
            kTransferFunctionTolerance);
  // A lag (zero above the pole) as well.
  EXPECT_LT(WorstRelativeError(LeadLagBlock({280.0, 170.0}),
                               [&](Complex s) {
                                 return (1.0 + s / (kTwoPi * 280.0)) / (1.0 + s / (kTwoPi * 170.0));
                               }),
            kTransferFunctionTolerance);
  const double wn = kTwoPi * 800.0;
  const double z = 0.707;
  EXPECT_LT(
      WorstRelativeError(SecondOrderLowPassBlock({800.0, 0.707}),
                         [&](Complex s) { return wn * wn / (s * s + 2.0 * z * wn * s + wn * wn); }),
      kTransferFunctionTolerance);
}

// Padé coefficients straight from the factorial formula (lgamma), independent of the library's
// recursion and its all-pass factorisation.
Complex PadeByFormula(int n, Complex p) {
  Complex num = 0.0;
  Complex den = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double c =
        std::exp(std::lgamma(2 * n - k + 1.0) + std::lgamma(n + 1.0) - std::lgamma(2 * n + 1.0) -
                 std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0));
    num += c * std::pow(-p, k);
    den += c * std::pow(p, k);
  }
  return num / den;
}

TEST(ControlBlocks, PadeMatchesItsRationalForm) {
  const double tau = 1.5e-4;
  for (int n = 1; n <= 8; ++n) {
    const SisoBlock g = PadeDelayBlock({tau, n});
    EXPECT_EQ(g.num_states(), n);
    EXPECT_LT(WorstRelativeError(g, [&](Complex s) { return PadeByFormula(n, s * tau); }), 1e-10)
        << "order " << n;
  }
  // The textbook low orders written out.
  EXPECT_LT(WorstRelativeError(PadeDelayBlock({tau, 1}),
                               [&](Complex s) {
                                 const Complex p = s * tau;
                                 return (1.0 - p / 2.0) / (1.0 + p / 2.0);
                               }),
            kTransferFunctionTolerance);
  EXPECT_LT(WorstRelativeError(PadeDelayBlock({tau, 2}),
                               [&](Complex s) {
                                 const Complex p = s * tau;
                                 return (1.0 - p / 2.0 + p * p / 12.0) /
                                        (1.0 + p / 2.0 + p * p / 12.0);
                               }),
            kTransferFunctionTolerance);
  // Zero delay is the unit gain.
  const SisoBlock unit = PadeDelayBlock({0.0, 3});
  EXPECT_EQ(unit.num_states(), 0);
  EXPECT_EQ(unit.D, 1.0);
}

// Phase of the realised Padé block against the exact delay, unwrapped along a fine grid.
TEST(ControlBlocks, PadePhaseAgainstExactDelayBelowValidityLimit) {
  const double tau = PadeDelayOptions::DigitalControllerDelay(10e3, 1.0);  // 1.5 samples at 10 kHz
  EXPECT_NEAR(tau, 1.5e-4, 1e-18);
  constexpr double kPhaseTolerance = 1e-2;  // rad (0.57°)
  for (int n = 1; n <= 6; ++n) {
    const double x_limit = PadeValidityLimit(n, kPhaseTolerance);
    const SisoBlock g = PadeDelayBlock({tau, n});
    double phase = 0.0;
    Complex prev = 1.0;
    double worst_inside = 0.0;
    double worst_magnitude = 0.0;
    const int steps = 4000;
    const double x_end = 1.3 * x_limit;
    double error_beyond = 0.0;
    for (int k = 1; k <= steps; ++k) {
      const double x = x_end * k / steps;
      const Complex v = Evaluate(g, Complex(0.0, x / tau));
      phase += std::arg(v / prev);  // increments are tiny on this grid
      prev = v;
      worst_magnitude = std::max(worst_magnitude, std::abs(std::abs(v) - 1.0));
      const double err = std::abs(phase + x);  // exact delay phase is −ωτ = −x
      if (x <= x_limit) {
        worst_inside = std::max(worst_inside, err);
      } else {
        error_beyond = std::max(error_beyond, err);
      }
    }
    EXPECT_LE(worst_inside, kPhaseTolerance * (1.0 + 1e-6)) << "order " << n;
    std::printf(
        "[ achieved ] Pade order %d: phase error <= %.3e rad for w*tau <= %.4f (%.0f Hz at "
        "tau = 150 us); |G| - 1 = %.1e\n",
        n, worst_inside, x_limit, x_limit / tau / kTwoPi, worst_magnitude);
    EXPECT_GT(error_beyond, kPhaseTolerance) << "order " << n << ": the limit is not sharp";
    EXPECT_LT(worst_magnitude, 1e-12) << "order " << n << ": Padé [N/N] is all-pass";
  }
  // The limit grows with the order (a check that higher orders buy bandwidth).
  EXPECT_GT(PadeValidityLimit(4, kPhaseTolerance), 2.0 * PadeValidityLimit(1, kPhaseTolerance));
}

TEST(ControlBlocks, SeriesIsTheProductOfTransferFunctions) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random_block = [&](int n, bool derivative) {
    SisoBlock b;
    b.A = Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return 1e3 * u(rng); });
    b.A.diagonal().array() -= 3e3;  // keep it away from the imaginary axis
    b.B = Eigen::VectorXd::NullaryExpr(n, [&]() { return 1e3 * u(rng); });
    b.C = Eigen::RowVectorXd::NullaryExpr(n, [&]() { return u(rng); });
    b.D = u(rng);
    b.E = derivative ? 1e-3 * u(rng) : 0.0;
    return b;
  };
  // The derivative block first, in the middle and last, as the PID may sit anywhere.
  for (int position = 0; position < 3; ++position) {
    std::vector<SisoBlock> blocks = {random_block(2, position == 0), random_block(3, position == 1),
                                     random_block(1, position == 2)};
    const SisoBlock chain = SeriesChain(blocks);
    double worst = 0.0;
    for (double w : TestFrequencies()) {
      const Complex s(0.0, w);
      Complex ref = 1.0;
      for (const SisoBlock& b : blocks) ref *= Evaluate(b, s);
      worst = std::max(worst, std::abs(Evaluate(chain, s) - ref) / std::abs(ref));
    }
    EXPECT_LT(worst, 1e-10) << "derivative block at position " << position;
    testing::ReportAchieved("series vs product, derivative block at " + std::to_string(position),
                            worst);
  }
  EXPECT_THROW(Series(random_block(1, true), random_block(1, true)), InputError);
}

TEST(ControlBlocks, Table73RigChain) {
  AxisControllerOptions opt;
  opt.pid = {5000.0, 4.0, 1000.0, 0.0};
  opt.delay = PadeDelayOptions{1.5e-4, 2};
  opt.low_pass = SecondOrderLowPassOptions{800.0, 0.707};
  opt.lead_lag = LeadLagOptions{100.0, 200.0};
  opt.amplifier = FirstOrderLowPassOptions{550.0};
  const AxisController axis = MakeAxisController(opt);
  // 2 Padé + 2 low-pass + 1 lead-lag + 1 integrator; the amplifier separately.
  EXPECT_EQ(axis.controller.num_states(), 6);
  EXPECT_EQ(axis.amplifier.num_states(), 1);
  const double wn = kTwoPi * 800.0;
  const double wz = kTwoPi * 100.0;
  const double wp = kTwoPi * 200.0;
  const double tau = 1.5e-4;
  EXPECT_LT(WorstRelativeError(axis.controller,
                               [&](Complex s) {
                                 const Complex p = s * tau;
                                 const Complex pade = (1.0 - p / 2.0 + p * p / 12.0) /
                                                      (1.0 + p / 2.0 + p * p / 12.0);
                                 const Complex lp = wn * wn / (s * s + 1.414 * wn * s + wn * wn);
                                 const Complex ll = (1.0 + s / wz) / (1.0 + s / wp);
                                 const Complex pid = -(5000.0 + 1000.0 / s + 4.0 * s);
                                 return pade * lp * ll * pid;
                               }),
            1e-10);
  std::string error;
  opt.low_pass->damping_ratio = 0.0;
  EXPECT_FALSE(opt.IsValid(&error));
  EXPECT_EQ(error.rfind("low_pass.damping_ratio", 0), 0u) << error;
}

}  // namespace
}  // namespace design::control
