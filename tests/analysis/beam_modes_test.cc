// Undamped modes of uniform beams and rods against closed forms: Euler-Bernoulli pinned-pinned,
// free-free and cantilever; Rayleigh and Timoshenko pinned-pinned frequency equations; mesh
// convergence rate; axial load and Euler buckling; Greenhill torque buckling; torsion and axial
// rod modes.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "design/analysis/modes.h"
#include "model/beam_fixtures.h"

namespace design::analysis {
namespace {

using model::BeamTheory;
using model::Dof;
using testing::End;
using testing::kPi;
using testing::SolidSteel;
using testing::UniformBeam;

model::RotorModel Build(const model::RotorSpec& spec, BeamTheory theory) {
  model::BuildOptions o;
  o.element.theory = theory;
  return model::BuildRotorModel(spec, o);
}

Eigen::VectorXd Frequencies(const model::RotorModel& m) {
  const UndampedModesResult r = UndampedModes(m);
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  return r.frequencies_rad_s;
}

// Relative error of frequencies f(offset + k) against expected(k), reporting the worst.
::testing::AssertionResult FrequenciesNear(const Eigen::VectorXd& f, int offset,
                                           const std::vector<double>& expected, double tol) {
  double worst = 0;
  std::size_t at = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const double e = std::abs(f(offset + static_cast<int>(k)) / expected[k] - 1.0);
    if (e > worst) {
      worst = e;
      at = k;
    }
  }
  if (worst <= tol) return ::testing::AssertionSuccess() << "worst " << worst;
  return ::testing::AssertionFailure()
         << "mode " << at << ": " << f(offset + static_cast<int>(at)) << " vs " << expected[at]
         << ", relative " << worst << " > " << tol;
}

// Hermite cubics: relative frequency error ~ (k h)^4 / 1440 for wavenumber k and element
// length h (measured constant on pinned-pinned beams); the tolerance allows ~3x that.
double HermiteTol(double k, double h) { return std::pow(k * h, 4) / 500; }

struct Props {
  double EI, rhoA, rhoI, kGA;
};
Props PropsOf(const model::BeamSection& s) {
  return {s.youngs_modulus_Pa * s.area_moment_m4, s.density_kg_m3 * s.area_m2,
          s.density_kg_m3 * s.area_moment_m4, s.shear_coefficient * s.shear_modulus_Pa * s.area_m2};
}

TEST(BeamModes, PinnedPinnedEulerRayleighTimoshenko) {
  const double L = 0.5, d = 0.05;  // slenderness L/d = 10: shear and rotary inertia visible
  const model::BeamSection s = SolidSteel(d);
  const Props p = PropsOf(s);
  const model::RotorSpec spec = UniformBeam(s, L, 40, End::kPinned, End::kPinned, true);
  std::vector<double> eb, ra, ti;
  for (int n = 1; n <= 3; ++n) {
    const double k = n * kPi / L;
    eb.push_back(k * k * std::sqrt(p.EI / p.rhoA));
    ra.push_back(std::sqrt(p.EI * std::pow(k, 4) / (p.rhoA + p.rhoI * k * k)));
    // det [[kGA k^2 - rhoA w^2, -kGA k], [-kGA k, EI k^2 + kGA - rhoI w^2]] = 0.
    const double a = p.rhoA * p.rhoI;
    const double b = p.rhoA * (p.EI * k * k + p.kGA) + p.rhoI * p.kGA * k * k;
    const double c = p.kGA * p.EI * std::pow(k, 4);
    ti.push_back(std::sqrt((b - std::sqrt(b * b - 4 * a * c)) / (2 * a)));
  }
  const double tol = HermiteTol(3 * kPi / L, L / 40);
  EXPECT_TRUE(FrequenciesNear(Frequencies(Build(spec, BeamTheory::kEulerBernoulli)), 0, eb, tol));
  EXPECT_TRUE(FrequenciesNear(Frequencies(Build(spec, BeamTheory::kRayleigh)), 0, ra, tol));
  // The Timoshenko element (static shape functions, Nelson 1980) holds the shear strain
  // constant per element, so its shear energy converges only as O(h^2): check the rate, and
  // the Richardson extrapolation of the 40- and 80-element results against the closed form.
  const Eigen::VectorXd t40 = Frequencies(Build(spec, BeamTheory::kTimoshenko));
  const Eigen::VectorXd t80 = Frequencies(
      Build(UniformBeam(s, L, 80, End::kPinned, End::kPinned, true), BeamTheory::kTimoshenko));
  std::vector<double> rate;
  Eigen::VectorXd extrapolated(3);
  for (int k = 0; k < 3; ++k) {
    rate.push_back(std::log2((t40(k) - ti[k]) / (t80(k) - ti[k])));
    extrapolated(k) = (4 * t80(k) - t40(k)) / 3;
    EXPECT_NEAR(rate.back(), 2.0, 0.05) << "mode " << k;
  }
  constexpr double kRichardsonTol = 2e-6;
  EXPECT_TRUE(FrequenciesNear(extrapolated, 0, ti, kRichardsonTol));
  // The three theories are really different here (else the test would not discriminate).
  EXPECT_GT(eb[2] / ti[2] - 1, 0.05);
}

TEST(BeamModes, FreeFreeAndCantileverEulerBernoulli) {
  const double L = 1.0;
  const model::BeamSection s = SolidSteel(0.05);
  const Props p = PropsOf(s);
  const double scale = std::sqrt(p.EI / (p.rhoA * std::pow(L, 4)));
  std::vector<double> ff, cf;
  for (double bl : {4.730040745, 7.853204624, 10.99560784}) ff.push_back(bl * bl * scale);
  for (double bl : {1.875104069, 4.694091133, 7.854757438}) cf.push_back(bl * bl * scale);
  // Free-free planar model: two rigid-body modes (v and th_z) come first.
  const Eigen::VectorXd f_ff = Frequencies(
      Build(UniformBeam(s, L, 40, End::kFree, End::kFree, true), BeamTheory::kEulerBernoulli));
  EXPECT_LT(f_ff(1), 1e-3 * ff[0]);
  EXPECT_TRUE(FrequenciesNear(f_ff, 2, ff, HermiteTol(10.9956 / L, L / 40)));
  EXPECT_TRUE(
      FrequenciesNear(Frequencies(Build(UniformBeam(s, L, 40, End::kClamped, End::kFree, true),
                                        BeamTheory::kEulerBernoulli)),
                      0, cf, HermiteTol(7.8548 / L, L / 40)));
}

TEST(BeamModes, MeshConvergenceRateIsFourthOrder) {
  // Hermite cubics with consistent mass: eigenvalue error O(h^{2(p+1-m)}) = O(h^4).
  const double L = 1.0;
  const model::BeamSection s = SolidSteel(0.05);
  const Props p = PropsOf(s);
  const double exact = std::pow(kPi / L, 2) * std::sqrt(p.EI / p.rhoA);
  std::vector<double> err;
  for (int n : {2, 4, 8}) {
    const Eigen::VectorXd f = Frequencies(
        Build(UniformBeam(s, L, n, End::kPinned, End::kPinned, true), BeamTheory::kEulerBernoulli));
    err.push_back(f(0) / exact - 1.0);
    EXPECT_GT(err.back(), 0.0);  // Rayleigh-Ritz: upper bound
  }
  for (int k = 0; k + 1 < 3; ++k) {
    const double rate = std::log2(err[k] / err[k + 1]);
    EXPECT_NEAR(rate, 4.0, 0.3) << "between meshes " << k << " and " << k + 1;
  }
}

TEST(BeamModes, AxialLoadSoftensAndBucklesAtEulerLoad) {
  const double L = 1.0;
  const model::BeamSection s = SolidSteel(0.05);
  const Props p = PropsOf(s);
  const double P_E = kPi * kPi * p.EI / (L * L);
  model::RotorSpec spec = UniformBeam(s, L, 40, End::kPinned, End::kPinned, true);
  const double w0 = Frequencies(Build(spec, BeamTheory::kEulerBernoulli))(0);
  for (double ratio : {-0.5, 0.5, 0.9}) {  // tension (-0.5 means P = +0.5 P_E), compression
    spec.segments[0].axial_force_N = -ratio * P_E;
    const double w = Frequencies(Build(spec, BeamTheory::kEulerBernoulli))(0);
    // omega^2(P) = omega0^2 (1 - P/P_E) holds exactly for the sine mode; the FE error is the
    // mesh error of the two frequencies.
    EXPECT_NEAR(w * w / (w0 * w0), 1.0 - ratio, 1e-5) << "P/P_E = " << ratio;
  }
  // Buckling: K x = P K_P x with K_P the unit axial-load matrix (load_stiffness at -1 N).
  spec.segments[0].axial_force_N = -1.0;
  const model::RotorModel m = Build(spec, BeamTheory::kEulerBernoulli);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(m.stiffness(), -m.load_stiffness());
  EXPECT_NEAR(es.eigenvalues()(0) / P_E, 1.0, 1e-6);
}

TEST(BeamModes, GreenhillTorqueBucklingOfClampedShaft) {
  // Clamped-clamped shaft under axial torque: z = v + i w satisfies EI z'''' - i T z''' = 0,
  // whose clamped-clamped eigencondition is tan(a) = a with a = T L / (2 EI): T_cr = 8.9868 EI/L
  // (Greenhill 1883; 2.8606 pi EI / L). End slopes are zero, so every torque form agrees.
  const double L = 1.0;
  const model::BeamSection s = SolidSteel(0.05);
  const Props p = PropsOf(s);
  model::RotorSpec spec = UniformBeam(s, L, 40, End::kClamped, End::kClamped, false);
  for (int k = 0; k <= 40; ++k)
    spec.constraints.push_back({{0, L * k / 40}, {Dof::kAxial, Dof::kTorsion}});
  const model::RotorModel m = Build(spec, BeamTheory::kEulerBernoulli);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(m.unit_torque_stiffness(),
                                                               m.stiffness());
  const double mu = es.eigenvalues().cwiseAbs().maxCoeff();
  const double a = 4.493409457909064;  // first positive root of tan(a) = a
  EXPECT_NEAR((1.0 / mu) / (2 * a * p.EI / L), 1.0, 1e-5);
}

TEST(BeamModes, TorsionAndAxialRodsFixedFree) {
  const double L = 1.0;
  const int n = 50;
  const model::BeamSection s = SolidSteel(0.05);
  model::RotorSpec spec = UniformBeam(s, L, n, End::kFree, End::kFree, false);
  std::vector<Dof> all(model::kAllDofs.begin(), model::kAllDofs.end());
  spec.constraints.push_back({{0, 0.0}, all});
  auto only = [&](Dof keep) {
    model::RotorSpec sp = spec;
    for (int k = 0; k <= n; ++k) {
      model::ConstraintSpec c;
      c.at = {0, L * k / n};
      for (Dof d : model::kAllDofs) {
        if (d != keep) c.dofs.push_back(d);
      }
      sp.constraints.push_back(c);
    }
    return Frequencies(Build(sp, BeamTheory::kTimoshenko));
  };
  const Eigen::VectorXd ft = only(Dof::kTorsion), fa = only(Dof::kAxial);
  const double ct = std::sqrt(s.shear_modulus_Pa / s.density_kg_m3);
  const double ca = std::sqrt(s.youngs_modulus_Pa / s.density_kg_m3);
  for (int m = 1; m <= 3; ++m) {
    const double k = (2 * m - 1) * kPi / (2 * L), h = L / n;
    // Linear elements with consistent mass: omega_h = omega (1 + (kh)^2/24 + ...); the
    // tolerance is twice that leading term.
    const double tol = (k * h) * (k * h) / 12;
    EXPECT_NEAR(ft(m - 1) / (k * ct), 1.0, tol) << "torsion mode " << m;
    EXPECT_NEAR(fa(m - 1) / (k * ca), 1.0, tol) << "axial mode " << m;
    EXPECT_GT(ft(m - 1), k * ct);  // upper bound
  }
}

}  // namespace
}  // namespace design::analysis
