// Configuration I: which nominal modes and which harmonic of the NCV terms form the ~4085 RPM,
// 2500 N m, 8 deg zone of the Table 4.5 design (20 modes, zeta_phi = 0.002 as config1_pid.toml),
// and which model choices the thesis does not state move it.
//   combination: at the baseline's worst point, the dominant multiplier, the modes of the mean
//     (time-averaged) periodic loop near 2 Omega and the Floquet eigenvector's kinetic energy
//     over the basis modes; then the zone (worst max Re lambda over 3700-4500 RPM) with the load
//     inertia removed, halved and doubled (moves the 3.9 Hz torsion mode), at zero load torque,
//     with torsion held at every node (no torsion mode), and with only the 2 Omega or only the
//     4 Omega and higher harmonics.
//   choices: the zone with the material loss factor (and the frequency it is matched at; a
//     bisection for where the zone closes), the sensor side, the bias current and the sign of
//     the load torque changed.
//   orders [N ...]: the zone on N plain modes (default 9, 12, 41, 60) with the loss factors
//     0.002 and 0.01, and the 20-mode zone at 0.01 in 1 RPM steps.
//   box [N]: the Table 4.5 design over config1_pid.toml's box and a uniform 10 RPM box for loss
//     factors 0.002 (default) to 0.01 on N plain modes (default 20; other N: 0.002 and 0.01 on
//     the config1_pid box only).
// Usage: example_config1_zone_combination [combination|choices|orders [N ...]|box [N]]
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "design/control/closed_loop.h"
#include "design/core/units.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"

namespace {

using namespace design;

// Which harmonic orders of E(t), A(t) to keep (order 1 is 2 Omega, order 2 is 4 Omega).
enum class Harmonics { kAll, kFirstOnly, kSecondAndUp };

floquet::PeriodicSystem Keep(floquet::PeriodicSystem s, Harmonics keep) {
  auto filter = [keep](floquet::FourierMatrix* f) {
    std::vector<floquet::MatrixHarmonic>& h = f->harmonics;
    h.erase(std::remove_if(h.begin(), h.end(),
                           [keep](const floquet::MatrixHarmonic& x) {
                             return (keep == Harmonics::kFirstOnly && x.order > 1) ||
                                    (keep == Harmonics::kSecondAndUp && x.order == 1);
                           }),
            h.end());
  };
  filter(&s.A);
  if (s.E) filter(&*s.E);
  return s;
}

// One driveline at 8 deg and `torque_N_m` under the Table 4.5 gains; Analyze at a speed.
struct Case {
  explicit Case(const robust::NcvAmbDrivelineSpec& spec, double torque_N_m = 2500)
      : d(spec), fb(control::UniformFeedback(d.ambs(), study::ConfigurationOneController())) {
    p.load_torque_N_m = torque_N_m;
    p.misalignment_v_rad = 8 * units::kDegToRad;
    kin = d.Kinematics(p);
  }
  floquet::FloquetResult Analyze(double rpm, Harmonics keep, bool associate,
                                 floquet::Method method = floquet::Method::kAutomatic) {
    p.speed_rad_s = rpm * units::kRpmToRadPerS;
    const floquet::PreparedSystem sys(Keep(robust::ClosedLoopSystem(d.Plant(p, kin), fb), keep));
    floquet::FloquetWorkspace ws(sys);
    floquet::FloquetOptions o;
    o.multiplier_tolerance = 1e-6;
    o.associate_nominal_modes = associate;
    o.method = method;
    return floquet::AnalyzeFloquet(sys, o, &ws);
  }
  robust::NcvAmbDriveline d;
  control::AmbFeedback fb;
  robust::DrivelineOperatingPoint p;
  robust::NcvDrivelineKinematics kin;
};

// `spec` with the material loss factor eta in place of the default 0.002 (both as xi K at 50 Hz).
robust::NcvAmbDrivelineSpec WithLossFactor(robust::NcvAmbDrivelineSpec spec, double eta) {
  for (model::SegmentSpec& seg : spec.rotor.segments)
    seg.section.structural_damping_s *= eta / 0.002;
  return spec;
}

double BasisTorsionHz(const robust::NcvAmbDriveline& d) {
  for (int i = 0; i < d.num_modes(); ++i)
    if (d.torsion_modes()[i]) return d.basis_frequencies_rad_s()(i) / (2 * units::kPi);
  return 0;
}

// The worst max Re lambda over 3700-4500 RPM (10 RPM steps, then 1 RPM steps within +-10 RPM
// of the worst), printed with the dominant multiplier there and the mean loop's mode nearest
// 2 Omega (a principal resonance 2 f = 4 Omega puts it at f = 2 Omega).
struct ZoneWorst {
  double exponent_per_s, rpm;
};
ZoneWorst Zone(const char* what, Case* c, Harmonics keep = Harmonics::kAll) {
  double worst = -1e300, at = 0, first_unstable = 0, last_unstable = 0;
  auto visit = [&](double rpm) {
    const double x = c->Analyze(rpm, keep, false).max_real_exponent_per_s;
    if (x > worst) worst = x, at = rpm;
    if (x > 0 && first_unstable == 0) first_unstable = rpm;
    if (x > 0) last_unstable = rpm;
  };
  for (double rpm = 3700; rpm <= 4500; rpm += 10) visit(rpm);
  if (first_unstable > 0)
    std::printf("%s: unstable on the 10 RPM grid from %.0f to %.0f RPM\n", what, first_unstable,
                last_unstable);
  const double coarse = at;
  for (double rpm = coarse - 10; rpm <= coarse + 10; rpm += 1) visit(rpm);
  const floquet::FloquetResult r = c->Analyze(at, keep, true);
  const std::complex<double> mu = r.multipliers.front().multiplier;
  const double two_omega_hz = at / 30;
  double near_hz = 0, near_zeta = 0;
  for (const std::complex<double>& s : r.nominal_eigenvalues) {
    const double f = s.imag() / (2 * units::kPi);
    if (f > 0 && std::abs(f - two_omega_hz) < std::abs(near_hz - two_omega_hz))
      near_hz = f, near_zeta = -s.real() / std::abs(s);
  }
  std::printf(
      "%-44s worst %+.4f 1/s at %4.0f RPM (2 Omega %.2f Hz); mu %+.5f%+.5fi; mean-loop mode "
      "nearest 2 Omega %.2f Hz (zeta %.5f); basis torsion mode %.3f Hz\n",
      what, worst, at, two_omega_hz, mu.real(), mu.imag(), near_hz, near_zeta,
      BasisTorsionHz(c->d));
  std::fflush(stdout);
  return {worst, at};
}

// The dominant Floquet eigenvector at `rpm`: its velocity part's kinetic energy
// Re(conj(v_i) (M v)_i) / v^H M v over the basis modes (M the nominal modal mass with J_L), and
// over DOF kinds on the FE model (without J_L).
void Participation(Case* c, double rpm) {
  const floquet::FloquetResult r = c->Analyze(rpm, Harmonics::kAll, true);
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(r.monodromy.cast<std::complex<double>>());
  Eigen::Index k = 0;
  es.eigenvalues().cwiseAbs().maxCoeff(&k);
  const int n = c->d.num_modes();
  const Eigen::VectorXcd vel = es.eigenvectors().col(k).segment(n, n);
  const Eigen::MatrixXd m = c->d.NominalPlant(rpm * units::kRpmToRadPerS).mass;
  const Eigen::VectorXcd mv = m * vel;
  const double total = vel.dot(mv).real();
  std::printf("dominant multiplier at %.0f RPM: %+.6f%+.6fi, arg %.2e rad\n", rpm,
              es.eigenvalues()(k).real(), es.eigenvalues()(k).imag(),
              std::arg(es.eigenvalues()(k)));
  for (floquet::Method method : {floquet::Method::kExponentialRK4, floquet::Method::kMagnus4}) {
    const floquet::FloquetResult x = c->Analyze(rpm, Harmonics::kAll, false, method);
    std::printf("  second method check, %s: mu %+.6f%+.6fi, %d steps\n",
                method == floquet::Method::kMagnus4 ? "Magnus4" : "ExponentialRK4",
                x.multipliers.front().multiplier.real(), x.multipliers.front().multiplier.imag(),
                x.steps);
  }
  std::printf("  mean-loop modes (E0^-1 A0 at 2500 N m, 8 deg) below 10 Hz and 100-200 Hz:\n");
  for (const std::complex<double>& s : r.nominal_eigenvalues) {
    const double f = s.imag() / (2 * units::kPi);
    if ((f > 0 && f < 10) || (f > 100 && f < 200))
      std::printf("    %8.3f Hz, zeta %.5f\n", f, -s.real() / std::abs(s));
  }
  std::printf("  kinetic energy of its velocity over the basis modes (> 1 %%):\n");
  double by_kind[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const double e = (std::conj(vel(i)) * mv(i)).real() / total;
    const model::ModeKind kind = c->d.basis_mode_kinds()[i];
    by_kind[static_cast<int>(kind)] += e;
    if (std::abs(e) > 0.01)
      std::printf("    basis mode %2d, %7.2f Hz (%s): %.3f\n", i,
                  c->d.basis_frequencies_rad_s()(i) / (2 * units::kPi), model::ModeKindName(kind),
                  e);
  }
  const model::ModeEnergySplit fe =
      model::SplitModeEnergy(c->d.fe_model(), Eigen::VectorXcd(c->d.basis() * vel));
  std::printf(
      "  by basis-mode kind: lateral %.4f, torsion %.4f, axial %.4f; on the FE DOFs (without "
      "J_L): lateral %.4f, torsion %.4f, axial %.4f\n",
      by_kind[0], by_kind[1], by_kind[2], fe.lateral, fe.torsional, fe.axial);
  std::fflush(stdout);
}

robust::NcvAmbDrivelineSpec HoldTorsionEverywhere(robust::NcvAmbDrivelineSpec s) {
  std::vector<model::Station> at;
  for (int g = 0; g < static_cast<int>(s.rotor.segments.size()); ++g) {
    const model::SegmentSpec& seg = s.rotor.segments[g];
    for (int k = (g == 0 ? 1 : 0); k <= seg.num_elements; ++k)  // x = 0 is held already
      at.push_back({g, seg.start_m + seg.length_m * k / seg.num_elements});
  }
  for (const robust::AmbSite& a : s.ambs) {
    at.push_back(a.at);
    at.push_back(a.SensorStation());
  }
  for (const model::Station& st : at) s.rotor.constraints.push_back({st, {model::Dof::kTorsion}});
  return s;
}

// The Table 4.5 design over config1_pid.toml's box (6 base speeds refined at the combination
// speeds, 0 and 2500 N m, 0 and 8 deg) and, on 20 modes, over a uniform 10 RPM axis 0-5000 RPM
// (2004 points; on 41 modes it had not finished after 8 CPU minutes).
void BoxVerdict(double eta, const robust::NcvAmbDrivelineSpec& spec) {
  const robust::NcvAmbDriveline d(spec);
  const control::AmbFeedback fb =
      control::UniformFeedback(d.ambs(), study::ConfigurationOneController());
  floquet::FloquetOptions o;
  o.multiplier_tolerance = 1e-6;
  for (int uniform = 0; uniform <= (d.num_modes() == 20 ? 1 : 0); ++uniform) {
    robust::OperatingBox box = robust::DefaultBox(uniform ? 501 : 6, 2, 2);
    if (!uniform) box.speeds_rad_s = robust::RefineSpeedsAtCombinations(d, fb, box.speeds_rad_s);
    const robust::RobustStabilityResult r = robust::EvaluateRobustStabilityParallel(
        d, robust::ComputeBoxKinematics(d, box), fb, o, parallel::Parallelism{1});
    const robust::DrivelineOperatingPoint w = box.Point(r.worst_point);
    std::printf(
        "%d modes, loss factor %.3f, %s box (%zu points): S %.4f, %zu unstable, worst %+.4f 1/s "
        "at %.0f RPM, %.0f N m, %.0f deg\n",
        d.num_modes(), eta, uniform ? "uniform 10 RPM" : "config1_pid", box.size(), r.index,
        r.unstable_count, r.worst_exponent_per_s, w.speed_rad_s / units::kRpmToRadPerS,
        w.load_torque_N_m, w.misalignment_v_rad / units::kDegToRad);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string group = argc > 1 ? argv[1] : "combination";
  robust::NcvAmbDrivelineSpec base = study::ConfigurationOneSpec();
  base.torsion_damping_ratio = 0.002;
  if (group == "combination") {
    Case c(base);
    const double at = Zone("baseline", &c).rpm;
    Participation(&c, at);
    for (double scale : {0.0, 0.5, 2.0}) {
      robust::NcvAmbDrivelineSpec s = base;
      s.load_inertia_kg_m2 *= scale;
      s.complete_repeated_groups = true;  // without J_L the tube's torsion modes split 20
      Case v(s);
      Zone(("load inertia x" + std::to_string(scale).substr(0, 3)).c_str(), &v);
    }
    Case untorqued(base, 0);
    Zone("load torque 0", &untorqued);
    Case held(HoldTorsionEverywhere(base));
    Zone("torsion held at every node", &held);
    Zone("2 Omega harmonic only", &c, Harmonics::kFirstOnly);
    Zone("4 Omega and higher harmonics only", &c, Harmonics::kSecondAndUp);
  } else if (group == "choices") {
    for (double eta : {0.001, 0.004, 0.01}) {
      Case v(WithLossFactor(base, eta));
      Zone(("loss factor " + std::to_string(eta).substr(0, 5)).c_str(), &v);
    }
    {  // the same loss factor matched at the zone's 134 Hz instead of 50 Hz
      Case v(WithLossFactor(base, 0.002 * 50 / 134));
      Zone("loss factor 0.002 matched at 134 Hz", &v);
    }
    double stable = 0.01, unstable = 0.004;  // the loss factor where the zone closes
    while (stable - unstable > 2.5e-4) {
      const double eta = 0.5 * (stable + unstable);
      Case v(WithLossFactor(base, eta));
      (Zone(("loss factor " + std::to_string(eta).substr(0, 6)).c_str(), &v).exponent_per_s > 0
           ? unstable
           : stable) = eta;
    }
    for (double offset_mm : {0.0, -25.4}) {
      robust::NcvAmbDrivelineSpec s = base;
      for (robust::AmbSite& a : s.ambs) a.amb.sensor_offset_m = offset_mm * 1e-3;
      Case v(s);
      Zone(offset_mm == 0 ? "sensors collocated" : "sensors 25.4 mm upstream", &v);
    }
    for (double bias : {2.0, 3.0}) {
      robust::NcvAmbDrivelineSpec s = base;
      for (robust::AmbSite& a : s.ambs) a.amb.bias_current_A = bias;
      Case v(s);
      Zone(bias == 2.0 ? "bias current 2.0 A" : "bias current 3.0 A", &v);
    }
    Case reversed(base, -2500);
    Zone("load torque -2500 N m", &reversed);
  } else if (group == "orders") {
    std::vector<int> orders;  // default: the orders of docs/validation/config1.md
    for (int i = 2; i < argc; ++i) orders.push_back(std::atoi(argv[i]));
    if (orders.empty()) orders = {9, 12, 41, 60};
    for (int modes : orders) {
      for (double eta : {0.002, 0.01}) {
        robust::NcvAmbDrivelineSpec s = base;
        s.num_modes = modes;
        s.complete_repeated_groups = true;
        s = WithLossFactor(s, eta);
        Case v(s);
        Zone((std::to_string(modes) + " plain modes, loss factor " +
              std::to_string(eta).substr(0, 5))
                 .c_str(),
             &v);
      }
    }
    Case v(WithLossFactor(base, 0.01));  // the 20-mode zone's speeds at 1 RPM
    double worst = -1e300, at = 0;
    for (double rpm = 4040; rpm <= 4110; rpm += 1) {
      const double x = v.Analyze(rpm, Harmonics::kAll, false).max_real_exponent_per_s;
      if (x > worst) worst = x, at = rpm;
    }
    std::printf("loss factor 0.01, 4040-4110 RPM in 1 RPM steps: worst %+.4f 1/s at %.0f RPM\n",
                worst, at);
  } else if (group == "box") {
    const int modes = argc > 2 ? std::atoi(argv[2]) : 20;
    const std::vector<double> etas = modes == 20 ? std::vector<double>{0.002, 0.006, 0.008, 0.01}
                                                 : std::vector<double>{0.002, 0.01};
    for (double eta : etas) {
      robust::NcvAmbDrivelineSpec s = base;
      s.num_modes = modes;
      s.complete_repeated_groups = true;
      s = WithLossFactor(s, eta);
      BoxVerdict(eta, s);
    }
  }
  return 0;
}
