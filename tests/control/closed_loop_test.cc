// Closed-loop assembly against closed forms (single-axis PD/PID/amplifier characteristic
// polynomials), the thesis's literal Eq. 4.11, an independently hand-written non-collocated
// rigid-rotor model, rotational invariance of the control-axis angle, and linearity in (M, C, K).

#include "design/control/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "control_test_util.h"
#include "design/control/closed_loop_modes.h"
#include "design/control/frequency_response.h"
#include "design/core/error.h"
#include "design/core/units.h"
#include "rigid_rotor_fixture.h"

namespace design::control {
namespace {
using Complex = std::complex<double>;
using testing::CubicRoots;
using testing::MatricesNear;
using testing::WorstMatchedRelativeError;

// Eigenvalues from a 4…16-state nonsymmetric eigensolver compared with closed forms: the
// closed-loop poles are ~1e2…1e4 s⁻¹ and conditioning is mild, so 1e-9 relative is generous.
constexpr double kEigenvalueTolerance = 1e-9;

// A point mass (y, z) on one collocated AMB.
struct PointMassOnAmb {
  SecondOrderPlant plant;
  std::vector<AmbPlacement> ambs;
};
PointMassOnAmb MakePointMass(double mass_kg, double angle_rad) {
  PointMassOnAmb s;
  s.plant.mass = mass_kg * Eigen::MatrixXd::Identity(2, 2);
  s.plant.damping = Eigen::MatrixXd::Zero(2, 2);
  s.plant.stiffness = Eigen::MatrixXd::Zero(2, 2);
  s.ambs.resize(1);
  s.ambs[0].amb.control_axis_angle_rad = angle_rad;
  s.ambs[0].actuator_rows = Eigen::MatrixXd::Identity(2, 2);
  s.ambs[0].sensor_rows = Eigen::MatrixXd::Identity(2, 2);
  return s;
}

TEST(ControlClosedLoop, PointMassPdPolesAreTheQuadraticRoots) {
  const double m = 3.0;
  for (double angle : {0.0, 45.0 * units::kDegToRad}) {
    PointMassOnAmb s = MakePointMass(m, angle);
    AxisControllerOptions opt;
    opt.pid = {15000.0, 175.0, 0.0, 0.0};
    const ClosedLoop loop = AssembleClosedLoop(s.plant, UniformFeedback(s.ambs, opt));
    ASSERT_EQ(loop.layout.num_states(), 4);
    const AmbLinearization lin = LinearizeAmb(s.ambs[0].amb);
    const double kx = lin.position_stiffness_N_m;
    const double ki = lin.current_gain_N_A;
    // m s² + k_i k_d s + (k_i k_p − k_x) = 0, each root once per axis.
    const double b = ki * 175.0;
    const double c = ki * 15000.0 - kx;
    const Complex disc = std::sqrt(Complex(b * b - 4.0 * m * c));
    Eigen::VectorXcd ref(4);
    ref << (-b + disc) / (2.0 * m), (-b - disc) / (2.0 * m), (-b + disc) / (2.0 * m),
        (-b - disc) / (2.0 * m);
    std::string where;
    const double err =
        WorstMatchedRelativeError(DescriptorEigenvalues(loop.E, loop.A), ref, 1.0, &where);
    EXPECT_LT(err, kEigenvalueTolerance) << where;
    testing::ReportAchieved("PD poles vs quadratic roots", err);
  }
}

TEST(ControlClosedLoop, PointMassPidPolesSolveTheCubic) {
  const double m = 3.0;
  PointMassOnAmb s = MakePointMass(m, 30.0 * units::kDegToRad);
  AxisControllerOptions opt;
  opt.pid = {15000.0, 175.0, 1000.0, 0.0};
  const ClosedLoop loop = AssembleClosedLoop(s.plant, UniformFeedback(s.ambs, opt));
  ASSERT_EQ(loop.layout.num_states(), 6);  // q, q̇ and one integrator per axis
  const AmbLinearization lin = LinearizeAmb(s.ambs[0].amb);
  const double kx = lin.position_stiffness_N_m;
  const double ki = lin.current_gain_N_A;
  // m s³ + k_i k_d s² + (k_i k_p − k_x) s + k_i k_I = 0 per axis, each root once per axis.
  const Eigen::VectorXcd roots = CubicRoots(m, ki * 175.0, ki * 15000.0 - kx, ki * 1000.0);
  Eigen::VectorXcd ref(6);
  ref << roots, roots;
  const Eigen::VectorXcd ev = DescriptorEigenvalues(loop.E, loop.A);
  std::string where;
  // Relative to the spectral radius: the integrator pole (~0.1 s⁻¹ here) is resolved only to
  // ~eps·‖A‖ in absolute terms.
  const double floor = ref.cwiseAbs().maxCoeff();
  const double err = WorstMatchedRelativeError(ev, ref, floor, &where);
  EXPECT_LT(err, kEigenvalueTolerance) << where;
  testing::ReportAchieved("PID poles vs Cardano roots (relative to spectral radius)", err);
}

TEST(ControlClosedLoop, PointMassWithAmplifierSolvesTheQuartic) {
  const double m = 3.0;
  PointMassOnAmb s = MakePointMass(m, 45.0 * units::kDegToRad);
  AxisControllerOptions opt;
  opt.pid = {15000.0, 175.0, 0.0, 0.0};
  opt.amplifier = FirstOrderLowPassOptions{550.0};
  const ClosedLoop loop = AssembleClosedLoop(s.plant, UniformFeedback(s.ambs, opt));
  const AmbLinearization lin = LinearizeAmb(s.ambs[0].amb);
  const double kx = lin.position_stiffness_N_m;
  const double ki = lin.current_gain_N_A;
  const double wa = 2.0 * units::kPi * 550.0;
  // (m s² − k_x)(s + ω_a) + ω_a k_i (k_p + k_d s) = 0: a cubic per axis.
  const Eigen::VectorXcd roots =
      CubicRoots(m, m * wa, wa * ki * 175.0 - kx, wa * (ki * 15000.0 - kx));
  Eigen::VectorXcd ref(6);
  ref << roots, roots;
  const Eigen::VectorXcd ev = DescriptorEigenvalues(loop.E, loop.A);
  std::string where;
  const double err = WorstMatchedRelativeError(ev, ref, ref.cwiseAbs().maxCoeff(), &where);
  EXPECT_LT(err, kEigenvalueTolerance) << where;
  testing::ReportAchieved("PD + amplifier poles vs Cardano roots", err);
}

TEST(ControlClosedLoop, ModalSummaryOfAPdPointMass) {
  // ω_n = sqrt((k_i k_p − k_x)/m), ζ = k_i k_d / (2 sqrt(m (k_i k_p − k_x))).
  const double m = 30.0;
  PointMassOnAmb s = MakePointMass(m, 0.0);
  AxisControllerOptions opt;
  opt.pid = {15000.0, 10.0, 0.0, 0.0};
  const ClosedLoop loop = AssembleClosedLoop(s.plant, UniformFeedback(s.ambs, opt));
  const AmbLinearization lin = LinearizeAmb(s.ambs[0].amb);
  const double k_net = lin.current_gain_N_A * 15000.0 - lin.position_stiffness_N_m;
  const double wn = std::sqrt(k_net / m);
  const double zeta = lin.current_gain_N_A * 10.0 / (2.0 * std::sqrt(m * k_net));
  const std::vector<ClosedLoopMode> modes = ClosedLoopModes(loop);
  ASSERT_EQ(modes.size(), 2u);  // one pair per axis, listed once
  for (const ClosedLoopMode& mode : modes) {
    EXPECT_NEAR(mode.natural_frequency_hz, wn / (2.0 * units::kPi), 1e-10 * wn);
    EXPECT_NEAR(mode.damping_ratio, zeta, 1e-12);
    EXPECT_NEAR(mode.frequency_hz, wn * std::sqrt(1.0 - zeta * zeta) / (2.0 * units::kPi),
                1e-10 * wn);
  }
  EXPECT_NEAR(SpectralAbscissa(loop), -zeta * wn, 1e-10 * wn);
}

// The thesis's Eq. 4.11 written out literally for pure PID and ideal amplifiers.
TEST(ControlClosedLoop, PurePidReproducesEquation411) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 6;
  auto spd = [&](double scale) {
    Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return u(rng); });
    return Eigen::MatrixXd(scale * (a * a.transpose() + n * Eigen::MatrixXd::Identity(n, n)));
  };
  SecondOrderPlant plant;
  plant.mass = spd(1.0);
  plant.damping = spd(10.0);
  plant.damping(0, 1) += 3.0;  // a gyroscopic-like skew part
  plant.damping(1, 0) -= 3.0;
  plant.stiffness = spd(1e5);
  std::vector<AmbPlacement> ambs(2);
  for (int k = 0; k < 2; ++k) {
    ambs[k].amb.control_axis_angle_rad = (20.0 + 25.0 * k) * units::kDegToRad;
    ambs[k].actuator_rows = Eigen::MatrixXd::NullaryExpr(2, n, [&]() { return u(rng); });
    ambs[k].sensor_rows = Eigen::MatrixXd::NullaryExpr(2, n, [&]() { return u(rng); });
  }
  AxisControllerOptions opt;
  opt.pid = {15000.0, 175.0, 1000.0, 0.0};
  const ClosedLoop loop = AssembleClosedLoop(plant, UniformFeedback(ambs, opt));

  // K_AMB, Q_AMB, P_AMB by hand from the definitions of Eq. 2.73–2.75.
  Eigen::MatrixXd k_amb = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd q_amb(n, 4);
  Eigen::MatrixXd p_amb(4, n);
  for (int k = 0; k < 2; ++k) {
    const double th = ambs[k].amb.control_axis_angle_rad;
    const Eigen::MatrixXd& t = ambs[k].actuator_rows;
    const Eigen::MatrixXd& sr = ambs[k].sensor_rows;
    const double kx = 4.0 * 9.1e-6 * 2.5 * 2.5 / std::pow(500e-6, 3);
    const double ki = 4.0 * 9.1e-6 * 2.5 / std::pow(500e-6, 2);
    k_amb -= kx * (t.row(0).transpose() * t.row(0) + t.row(1).transpose() * t.row(1));
    const Eigen::RowVectorXd b2_act = std::cos(th) * t.row(0) + std::sin(th) * t.row(1);
    const Eigen::RowVectorXd b3_act = -std::sin(th) * t.row(0) + std::cos(th) * t.row(1);
    q_amb.col(2 * k) = ki * b2_act.transpose();
    q_amb.col(2 * k + 1) = ki * b3_act.transpose();
    p_amb.row(2 * k) = std::cos(th) * sr.row(0) + std::sin(th) * sr.row(1);
    p_amb.row(2 * k + 1) = -std::sin(th) * sr.row(0) + std::cos(th) * sr.row(1);
  }
  const int nx = 2 * n + 4;
  Eigen::MatrixXd e = Eigen::MatrixXd::Identity(nx, nx);
  e.block(n, n, n, n) = plant.mass;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(nx, nx);
  a.block(0, n, n, n).setIdentity();
  a.block(n, 0, n, n) = -(plant.stiffness + k_amb + 15000.0 * q_amb * p_amb);
  a.block(n, n, n, n) = -(plant.damping + 175.0 * q_amb * p_amb);
  a.block(n, 2 * n, n, 4) = -1000.0 * q_amb;
  a.block(2 * n, 0, 4, n) = p_amb;
  EXPECT_TRUE(MatricesNear(loop.E, e, 1e-14));
  EXPECT_TRUE(MatricesNear(loop.A, a, 1e-12));
  EXPECT_TRUE(MatricesNear(loop.K_amb, k_amb, 1e-14));
  // Coil currents i = −k_p y − k_d ẏ − k_I y_I (Eq. 4.7).
  Eigen::MatrixXd ci(4, nx);
  ci << -15000.0 * p_amb, -175.0 * p_amb, -1000.0 * Eigen::MatrixXd::Identity(4, 4);
  EXPECT_TRUE(MatricesNear(loop.C_i, ci, 1e-14));
  EXPECT_TRUE(MatricesNear(loop.C_y.leftCols(n), p_amb, 1e-14));
}

// Hand-written first-order model of the non-collocated rigid rotor with PID at a control-axis
// angle: ẋ = f(x) written with scalar formulas, then its matrix by unit vectors.
Eigen::MatrixXd HandWrittenRigidRotor(const testing::RigidRotor& r, double kp, double kd,
                                      double ki_gain) {
  const double kx = 4.0 * 9.1e-6 * 2.5 * 2.5 / std::pow(500e-6, 3);
  const double ki = 4.0 * 9.1e-6 * 2.5 / std::pow(500e-6, 2);
  const double c = std::cos(r.axis_angle_rad);
  const double s = std::sin(r.axis_angle_rad);
  auto f = [&](const Eigen::VectorXd& x) {
    // x = [y z θy θz | ẏ ż θ̇y θ̇z | I(1,b2) I(1,b3) I(2,b2) I(2,b3)]
    const double y = x(0), z = x(1), ty = x(2), tz = x(3);
    const double yd = x(4), zd = x(5), tyd = x(6), tzd = x(7);
    double qy = 0.0, qz = 0.0, qty = 0.0, qtz = 0.0;
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(12);
    for (int k = 0; k < 2; ++k) {
      const double a = r.actuator_x_m[k];
      const double sp = a + r.sensor_offset_m[k];
      const double va = y + a * tz, wa = z - a * ty;    // actuator plane
      const double vs = y + sp * tz, ws = z - sp * ty;  // sensor plane
      const double vsd = yd + sp * tzd, wsd = zd - sp * tyd;
      const double xb[2] = {c * va + s * wa, -s * va + c * wa};
      const double sb[2] = {c * vs + s * ws, -s * vs + c * ws};
      const double sbd[2] = {c * vsd + s * wsd, -s * vsd + c * wsd};
      double fb[2];
      for (int ax = 0; ax < 2; ++ax) {
        const double integral = x(8 + 2 * k + ax);
        const double current = -kp * sb[ax] - kd * sbd[ax] - ki_gain * integral;
        fb[ax] = kx * xb[ax] + ki * current;
        dx(8 + 2 * k + ax) = sb[ax];
      }
      const double fy = c * fb[0] - s * fb[1];
      const double fz = s * fb[0] + c * fb[1];
      qy += fy;
      qz += fz;
      qtz += a * fy;   // virtual work: F_y δv_a = F_y (δy + a δθ_z)
      qty += -a * fz;  // F_z δw_a = F_z (δz − a δθ_y)
    }
    const double gyro = r.polar_inertia_kg_m2 * r.speed_rad_s;
    dx(0) = yd;
    dx(1) = zd;
    dx(2) = tyd;
    dx(3) = tzd;
    dx(4) = qy / r.mass_kg;
    dx(5) = qz / r.mass_kg;
    dx(6) = (qty - gyro * tzd) / r.transverse_inertia_kg_m2;
    dx(7) = (qtz + gyro * tyd) / r.transverse_inertia_kg_m2;
    return dx;
  };
  Eigen::MatrixXd a(12, 12);
  for (int j = 0; j < 12; ++j) a.col(j) = f(Eigen::VectorXd::Unit(12, j));
  return a;
}

TEST(ControlClosedLoop, NonCollocatedRigidRotorMatchesHandWrittenModel) {
  testing::RigidRotor r;
  r.sensor_offset_m[0] = -0.0254;  // sensors outboard of the coils on both ends
  r.sensor_offset_m[1] = 0.0254;
  r.axis_angle_rad = 45.0 * units::kDegToRad;
  const double kp = 15000.0, kd = 175.0, kI = 1000.0;
  AxisControllerOptions opt;
  opt.pid = {kp, kd, kI, 0.0};
  const ClosedLoop loop = AssembleClosedLoop(testing::RigidRotorPlant(r),
                                             UniformFeedback(testing::RigidRotorAmbs(r), opt));
  const Eigen::MatrixXd hand = HandWrittenRigidRotor(r, kp, kd, kI);
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(12, 12);
  const Eigen::VectorXcd ev_hand = DescriptorEigenvalues(identity, hand);
  const Eigen::VectorXcd ev = DescriptorEigenvalues(loop.E, loop.A);
  std::string where;
  const double err = WorstMatchedRelativeError(ev, ev_hand, 1.0, &where);
  EXPECT_LT(err, kEigenvalueTolerance) << where;
  testing::ReportAchieved("non-collocated rigid rotor vs hand-written model", err);

  // The offset matters: the collocated rotor's eigenvalues differ far beyond the tolerance, so
  // the comparison above can fail.
  testing::RigidRotor collocated = r;
  collocated.sensor_offset_m[0] = collocated.sensor_offset_m[1] = 0.0;
  const Eigen::VectorXcd ev_col =
      DescriptorEigenvalues(identity, HandWrittenRigidRotor(collocated, kp, kd, kI));
  const double offset_effect = WorstMatchedRelativeError(ev, ev_col, 1.0);
  EXPECT_GT(offset_effect, 1e-3);
  testing::ReportAchieved("effect of the 25.4 mm offset on the eigenvalues", offset_effect);
}

// Spillover: a flexible mode whose node lies between coil and sensor sees the derivative
// feedback with the opposite sign, i.e. as negative damping c_eff = c + k_i k_d φ_a φ_s.
TEST(ControlClosedLoop, NonCollocatedDerivativeFeedbackDestabilisesAModeWithANodeBetween) {
  const double m = 5.0;                            // modal masses [kg]
  const double w_flex = 2.0 * units::kPi * 900.0;  // flexible mode [rad/s]
  const double c_flex = 2.0 * 0.01 * m * w_flex;   // 1 % modal damping
  SecondOrderPlant plant;  // q = (η_rigid,y, η_flex,y, η_rigid,z, η_flex,z)
  plant.mass = m * Eigen::MatrixXd::Identity(4, 4);
  plant.damping = Eigen::MatrixXd::Zero(4, 4);
  plant.damping(1, 1) = plant.damping(3, 3) = c_flex;
  plant.stiffness = Eigen::MatrixXd::Zero(4, 4);
  plant.stiffness(1, 1) = plant.stiffness(3, 3) = m * w_flex * w_flex;
  auto rows = [](double phi) {
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(2, 4);
    t(0, 0) = t(1, 2) = 1.0;
    t(0, 1) = t(1, 3) = phi;
    return t;
  };
  AxisControllerOptions opt;
  opt.pid = {15000.0, 20.0, 0.0, 0.0};
  auto abscissa = [&](double phi_sensor) {
    std::vector<AmbPlacement> ambs(1);
    ambs[0].actuator_rows = rows(0.5);
    ambs[0].sensor_rows = rows(phi_sensor);
    return SpectralAbscissa(AssembleClosedLoop(plant, UniformFeedback(ambs, opt)));
  };
  const double collocated = abscissa(0.5);
  const double node_between = abscissa(-0.5);
  EXPECT_LT(collocated, 0.0);
  EXPECT_GT(node_between, 0.0);
  // First-order estimate of the growth rate, −c_eff/(2m); the rigid mode's coupling through the
  // k_p and k_x terms shifts it slightly, hence 2 %.
  const double ki = LinearizeAmb(AmbOptions{}).current_gain_N_A;
  const double growth = -(c_flex + ki * 20.0 * 0.5 * -0.5) / (2.0 * m);
  EXPECT_NEAR(node_between, growth, 0.02 * growth);
  std::printf(
      "[ achieved ] spectral abscissa collocated / node between: %.3e / %.3e 1/s "
      "(estimate %.3e)\n",
      collocated, node_between, growth);
}

TEST(ControlClosedLoop, ControlAxisAngleLeavesAxisymmetricRotorUnchanged) {
  testing::RigidRotor r;
  r.sensor_offset_m[0] = -0.0254;
  r.sensor_offset_m[1] = 0.0254;
  AxisControllerOptions opt;
  opt.pid = {15000.0, 175.0, 1000.0, 0.0};
  opt.amplifier = FirstOrderLowPassOptions{550.0};
  opt.lead_lag = LeadLagOptions{100.0, 200.0};
  opt.delay = PadeDelayOptions{1.5e-4, 2};
  auto eigenvalues = [&](double angle_deg) {
    r.axis_angle_rad = angle_deg * units::kDegToRad;
    const ClosedLoop loop = AssembleClosedLoop(testing::RigidRotorPlant(r),
                                               UniformFeedback(testing::RigidRotorAmbs(r), opt));
    return DescriptorEigenvalues(loop.E, loop.A);
  };
  const Eigen::VectorXcd ref = eigenvalues(0.0);
  double worst = 0.0;
  for (double angle : {30.0, 45.0, 90.0, 137.0}) {
    std::string where;
    const double err = WorstMatchedRelativeError(eigenvalues(angle), ref, 1.0, &where);
    EXPECT_LT(err, kEigenvalueTolerance) << angle << " deg: " << where;
    worst = std::max(worst, err);
  }
  testing::ReportAchieved("eigenvalues at 30/45/90/137 deg vs 0 deg", worst);
}

TEST(ControlClosedLoop, LinearInThePlantForThePeriodicParts) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 5;
  auto random = [&](double scale) {
    return Eigen::MatrixXd(scale * Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return u(rng); }));
  };
  SecondOrderPlant p0{random(1.0) + 5.0 * Eigen::MatrixXd::Identity(n, n), random(10.0),
                      random(1e5)};
  SecondOrderPlant d1{random(0.1), random(1.0), random(1e4)};
  SecondOrderPlant d2{random(0.1), random(1.0), random(1e4)};
  std::vector<AmbPlacement> ambs(1);
  ambs[0].actuator_rows = Eigen::MatrixXd::NullaryExpr(2, n, [&]() { return u(rng); });
  ambs[0].sensor_rows = Eigen::MatrixXd::NullaryExpr(2, n, [&]() { return u(rng); });
  AxisControllerOptions opt;
  opt.amplifier = FirstOrderLowPassOptions{550.0};
  opt.low_pass = SecondOrderLowPassOptions{800.0, 0.707};
  const AmbFeedback fb = UniformFeedback(ambs, opt);
  const ClosedLoop base = AssembleClosedLoop(p0, fb);
  const SecondOrderPlant sum{p0.mass + d1.mass, p0.damping + d1.damping,
                             p0.stiffness + d1.stiffness};
  const ClosedLoop shifted = AssembleClosedLoop(sum, fb);
  const DescriptorPair h1 = AssemblePlantHarmonic(d1, base.layout);
  // Assemble(P0 + ΔP) = Assemble(P0) + Harmonic(ΔP).
  EXPECT_TRUE(MatricesNear(shifted.E, base.E + h1.E, 1e-14, 1.0));
  EXPECT_TRUE(MatricesNear(shifted.A, base.A + h1.A, 1e-14, 1.0));
  // Harmonic(ΔP1 + ΔP2) = Harmonic(ΔP1) + Harmonic(ΔP2), and scaling.
  const SecondOrderPlant d12{d1.mass + 2.0 * d2.mass, d1.damping + 2.0 * d2.damping,
                             d1.stiffness + 2.0 * d2.stiffness};
  const DescriptorPair h2 = AssemblePlantHarmonic(d2, base.layout);
  const DescriptorPair h12 = AssemblePlantHarmonic(d12, base.layout);
  EXPECT_TRUE(MatricesNear(h12.E, h1.E + 2.0 * h2.E, 1e-14, 1.0));
  EXPECT_TRUE(MatricesNear(h12.A, h1.A + 2.0 * h2.A, 1e-14, 1.0));
  // Only the plant blocks are touched: controller rows and columns stay zero.
  const int nq = 2 * n;
  EXPECT_EQ(h1.A.bottomRows(h1.A.rows() - nq).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(h1.A.rightCols(h1.A.cols() - nq).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(h1.E.topRows(n).cwiseAbs().maxCoeff(), 0.0);
  // A harmonic with a stiffness term only.
  SecondOrderPlant only_k;
  only_k.stiffness = d1.stiffness;
  const DescriptorPair hk = AssemblePlantHarmonic(only_k, base.layout);
  EXPECT_TRUE(MatricesNear(hk.A.block(n, 0, n, n), -d1.stiffness, 0.0));
  EXPECT_EQ(hk.E.cwiseAbs().maxCoeff(), 0.0);
}

TEST(ControlClosedLoop, PortsAndValidation) {
  testing::RigidRotor r;
  const SecondOrderPlant plant = testing::RigidRotorPlant(r);
  AmbFeedback fb = UniformFeedback(testing::RigidRotorAmbs(r), AxisControllerOptions{});
  ClosedLoopPorts ports;
  ports.disturbance_forces = ForceAtDofs(4, {0, 3});
  ports.performance_rows = testing::RowsAt(0.0);
  const ClosedLoop loop = AssembleClosedLoop(plant, fb, ports);
  EXPECT_EQ(loop.B_d.cols(), 2);
  EXPECT_EQ(loop.B_d(4 + 0, 0), 1.0);
  EXPECT_EQ(loop.B_d(4 + 3, 1), 1.0);
  EXPECT_EQ(loop.C_z.rows(), 2);
  EXPECT_EQ(loop.B_u.cols(), 4);
  // Ideal amplifiers: the command reaches the q̇ rows as Q_AMB.
  EXPECT_TRUE(MatricesNear(loop.B_u.middleRows(4, 4), loop.Q_amb, 1e-15));

  fb.axes.pop_back();
  EXPECT_THROW(AssembleClosedLoop(plant, fb), InputError);
  std::string error;
  EXPECT_FALSE(fb.IsValid(4, &error));
  EXPECT_NE(error.find("axes"), std::string::npos);
  fb = UniformFeedback(testing::RigidRotorAmbs(r), AxisControllerOptions{});
  fb.ambs[1].sensor_rows = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_FALSE(fb.IsValid(4, &error));
  EXPECT_EQ(error, "ambs[1].sensor_rows must be 2 x 4");
}

// A large, perfectly conditioned E with small entries (as a mass matrix in kg with many DOFs):
// det E = 1e-3^400 underflows to 0, which must not read as singular; the eigenvalues of
// (1e-3 I)⁻¹ A are 1e3 × those of A, and the frequency response 1e-3-scaled likewise.
TEST(ControlClosedLoop, SmallEntriesInALargeDescriptorAreNotSingular) {
  const int n = 400;
  const Eigen::MatrixXd E = 1e-3 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd A = -Eigen::VectorXd::LinSpaced(n, 1.0, 2.0).asDiagonal().toDenseMatrix();
  const Eigen::VectorXcd ev = DescriptorEigenvalues(E, A);
  EXPECT_NEAR(ev.real().maxCoeff(), -1e3, 1e-9);
  EXPECT_NEAR(ev.real().minCoeff(), -2e3, 1e-9);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, 1);
  B(0, 0) = 1.0;
  const Eigen::MatrixXd C = B.transpose();
  const std::vector<Eigen::MatrixXcd> h = DescriptorFrequencyResponse(E, A, B, C, {}, {0.0});
  EXPECT_NEAR(std::abs(h[0](0, 0)), 1.0, 1e-12);  // (0 − A/1e-3·1e-3)⁻¹ = 1 for the first state
  EXPECT_THROW(DescriptorEigenvalues(Eigen::MatrixXd::Zero(n, n), A), InputError);
}

}  // namespace
}  // namespace design::control

namespace design::control {
namespace {

// The shapes of ClosedLoopModeShapes: the same eigenvalues as ClosedLoopModes; each q block
// solves the closed loop's second-order equation λ² M q = A₂₁ q + λ A₂₂ q (a PD loop: no
// controller states, so the state is (q, q̇) and the eigenvector is (q, λq)); and the whirl
// the shape implies follows the gyroscopic splitting of a spinning rigid rotor: of each pair
// of tilt modes the higher one whirls forward (with the spin), the lower one backward.
TEST(ControlClosedLoop, ModeShapesSolveTheLoopAndWhirlAsTheGyroscopicSplittingSays) {
  testing::RigidRotor r;
  r.polar_inertia_kg_m2 = 0.3;  // strong gyroscopics: a wide split at 500 rad/s
  r.actuator_x_m[0] = -0.3;     // symmetric: translation and tilt decouple
  r.actuator_x_m[1] = 0.3;
  AxisControllerOptions opt;
  opt.pid = {15000.0, 5.0, 0.0, 0.0};  // light damping: every mode oscillates (ζ ≈ 0.14)
  const ClosedLoop loop = AssembleClosedLoop(testing::RigidRotorPlant(r),
                                             UniformFeedback(testing::RigidRotorAmbs(r), opt));
  ASSERT_EQ(loop.layout.num_controller_states, 0);
  const std::vector<ClosedLoopModeShape> shapes = ClosedLoopModeShapes(loop);
  const Eigen::VectorXcd ev = DescriptorEigenvalues(loop.E, loop.A);
  std::vector<std::complex<double>> upper;
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    if (ev(k).imag() > 0) upper.push_back(ev(k));
  }
  ASSERT_EQ(shapes.size(), upper.size());
  ASSERT_EQ(shapes.size(), 4u);  // two translation and two tilt modes, all oscillating
  const int n = loop.layout.num_dofs;
  const Eigen::MatrixXd m = loop.E.block(n, n, n, n);
  const Eigen::MatrixXd a21 = loop.A.block(n, 0, n, n), a22 = loop.A.block(n, n, n, n);
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const std::complex<double> l = shapes[k].eigenvalue;
    EXPECT_EQ(l, upper[k]);  // bit for bit
    const Eigen::VectorXcd& q = shapes[k].plant_shape;
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    const Eigen::VectorXcd res = l * l * (m.cast<std::complex<double>>() * q) -
                                 a21.cast<std::complex<double>>() * q -
                                 l * (a22.cast<std::complex<double>>() * q);
    const double scale =
        std::abs(l) * std::abs(l) * m.norm() + a21.norm() + std::abs(l) * a22.norm();
    EXPECT_LT(res.norm(), 1e-10 * scale) << "mode " << k;
  }
  // Tilt modes: the shape in (θ_y, θ_z) only. Forward amplitude |V + iW| of a point at
  // a = 1 m (v = θ_z, w = −θ_y) against backward |V − iW|.
  std::vector<std::pair<double, double>> tilt;  // (frequency, forward index)
  for (const ClosedLoopModeShape& s : shapes) {
    const Eigen::VectorXcd& q = s.plant_shape;
    if (q.tail(2).norm() < 0.99) continue;
    const std::complex<double> v = q(3), w = -q(2), i(0.0, 1.0);
    const double rf = std::abs(v + i * w), rb = std::abs(v - i * w);
    tilt.emplace_back(s.eigenvalue.imag(), (rf - rb) / (rf + rb));
  }
  ASSERT_EQ(tilt.size(), 2u);
  std::sort(tilt.begin(), tilt.end());
  EXPECT_LT(tilt[0].second, -0.99);  // the lower tilt mode: backward
  EXPECT_GT(tilt[1].second, 0.99);   // the higher: forward
}

}  // namespace
}  // namespace design::control
