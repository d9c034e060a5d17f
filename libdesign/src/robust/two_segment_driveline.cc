#include "design/robust/two_segment_driveline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/core/validation.h"
#include "design/coupling/dual.h"

namespace design::robust {
namespace {

using units::kPi;

// Mode shape sin(nπx̄) and its slope nπ cos(nπx̄) at the shaft ends x̄ = 0, 1.
double SlopeAtStart(int n) { return n * kPi; }
double SlopeAtEnd(int n) { return n * kPi * ((n % 2 == 0) ? 1.0 : -1.0); }

// sin(nπ/2) exactly (the even modes have their node at the damper).
double MidSpanValue(int n) { return n % 2 == 0 ? 0.0 : (n % 4 == 1 ? 1.0 : -1.0); }

// A constant series.
// Per-mode scalars of bending mode n (one shaft, one plane).
struct BendingModeScalars {
  double mass{0}, stiffness{0}, internal{0}, external{0}, gyroscopic{0};
};

BendingModeScalars ModeScalars(const TwoSegmentModalModel& model, int n) {
  const int v = model.BendingIndex(0, 1, n);
  const int w = model.BendingIndex(1, 1, n);
  BendingModeScalars s;
  s.mass = model.mass(v, v);
  s.stiffness = model.stiffness(v, v);
  s.internal = model.internal_damping(v, v);
  s.external = model.external_damping(v, v);
  s.gyroscopic = model.gyroscopic_per_speed(v, w);
  return s;
}

// First-order state matrix of a second-order system M q̈ + C q̇ + K q = 0.
Eigen::MatrixXd StateMatrix(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c,
                            const Eigen::MatrixXd& k) {
  const int n = static_cast<int>(m.rows());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(m);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -lu.solve(k);
  a.bottomRightCorner(n, n) = -lu.solve(c);
  return a;
}

// Nominal M, C, K at speed f0 restricted to `indices` (load inertia on η_φ included).
void NominalBlock(const TwoSegmentModalModel& model, double speed, const std::vector<int>& idx,
                  Eigen::MatrixXd* m, Eigen::MatrixXd* c, Eigen::MatrixXd* k) {
  const int b = static_cast<int>(idx.size());
  m->resize(b, b);
  c->resize(b, b);
  k->resize(b, b);
  for (int i = 0; i < b; ++i) {
    for (int j = 0; j < b; ++j) {
      const int r = idx[static_cast<std::size_t>(i)], s = idx[static_cast<std::size_t>(j)];
      (*m)(i, j) = model.mass(r, s);
      (*c)(i, j) = model.internal_damping(r, s) + model.external_damping(r, s) +
                   speed * model.gyroscopic_per_speed(r, s);
      (*k)(i, j) = model.stiffness(r, s) + speed * model.circulatory_per_speed(r, s);
      if (r == model.TorsionIndex() && s == r) (*m)(i, j) += model.parameters.load_inertia;
    }
  }
}

double MaxRealEigenvalue(const Eigen::MatrixXd& a) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < es.eigenvalues().size(); ++i)
    worst = std::max(worst, es.eigenvalues()(i).real());
  return worst;
}

std::vector<int> AllIndices(int n) {
  std::vector<int> idx(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) idx[static_cast<std::size_t>(i)] = i;
  return idx;
}

// Bending coordinates of shaft 1 (both planes), all modes.
std::vector<int> ShaftOneIndices(const TwoSegmentModalModel& model) {
  std::vector<int> idx;
  for (int plane = 0; plane < 2; ++plane)
    for (int n = 1; n <= model.bending_modes; ++n) idx.push_back(model.BendingIndex(plane, 1, n));
  return idx;
}

// Positive imaginary parts of the eigenvalues of a real state matrix, ascending.
std::vector<double> PositiveFrequencies(const Eigen::MatrixXd& a) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  std::vector<double> f;
  for (int i = 0; i < es.eigenvalues().size(); ++i) {
    if (es.eigenvalues()(i).imag() > 0) f.push_back(es.eigenvalues()(i).imag());
  }
  std::sort(f.begin(), f.end());
  return f;
}

}  // namespace

bool TwoSegmentDrivelineParameters::IsValid(std::string* error) const {
  if (!(slenderness > 0 && slenderness < 0.2))
    return Fail(error, "slenderness must be in (0, 0.2)");
  if (!(bending_damping_ratio >= 0 && bending_damping_ratio < 1))
    return Fail(error, "bending_damping_ratio must be in [0, 1)");
  if (!(torsion_damping_ratio >= 0 && torsion_damping_ratio < 1))
    return Fail(error, "torsion_damping_ratio must be in [0, 1)");
  if (!(shear_yield_strain > 0 && shear_yield_strain < 1))
    return Fail(error, "shear_yield_strain must be in (0, 1)");
  if (!(poisson_ratio > -1 && poisson_ratio <= 0.5))
    return Fail(error, "poisson_ratio must be in (-1, 0.5]");
  if (!(load_inertia > 0 && std::isfinite(load_inertia)))
    return Fail(error, "load_inertia must be > 0 and finite");
  if (!(damper_coefficient >= 0 && std::isfinite(damper_coefficient)))
    return Fail(error, "damper_coefficient must be >= 0 and finite");
  if (bending_modes_per_shaft < 1 || bending_modes_per_shaft > 6)
    return Fail(error, "bending_modes_per_shaft must be in 1 ... 6");
  if (joint_phases_rad.size() != 3)
    return Fail(error, "joint_phases_rad needs 3 entries (A, B, C)");
  for (double p : joint_phases_rad) {
    if (!std::isfinite(p)) return Fail(error, "joint_phases_rad must be finite");
  }
  return true;
}

TwoSegmentModalModel BuildTwoSegmentModalModel(const TwoSegmentDrivelineParameters& p) {
  std::string error;
  DESIGN_THROW_UNLESS(p.IsValid(&error), "TwoSegmentDrivelineParameters: " + error);
  TwoSegmentModalModel m;
  m.parameters = p;
  m.bending_modes = p.bending_modes_per_shaft;
  const int nb = m.bending_modes;
  const int n = 4 * nb + 1;
  m.num_modes = n;
  const double eps2 = p.slenderness * p.slenderness;
  m.mass = Eigen::MatrixXd::Zero(n, n);
  m.stiffness = Eigen::MatrixXd::Zero(n, n);
  m.internal_damping = Eigen::MatrixXd::Zero(n, n);
  m.external_damping = Eigen::MatrixXd::Zero(n, n);
  m.gyroscopic_per_speed = Eigen::MatrixXd::Zero(n, n);
  m.circulatory_per_speed = Eigen::MatrixXd::Zero(n, n);
  m.coordinate_names.assign(static_cast<std::size_t>(n), "");

  for (int shaft = 1; shaft <= 2; ++shaft) {
    for (int mode = 1; mode <= nb; ++mode) {
      const double npi2 = mode * mode * kPi * kPi;
      // ½∫[v̇² + (ε²/16) v̇'²] dx̄ with v = sin(nπx̄): translational + rotary (I_m = m d²/16).
      const double mass = 0.5 * (1.0 + (p.rotary_inertia ? npi2 * eps2 / 16.0 : 0.0));
      // ½∫ (EI/(m L⁴ Ω_ND²)) v''² dx̄ = (1/π⁴)(nπ)⁴/2.
      const double stiffness = 0.5 * std::pow(mode, 4);
      const double omega = std::sqrt(stiffness / mass);
      const double internal = 2.0 * p.bending_damping_ratio * omega * mass;
      // J_p = m d²/8 per length: ∫ (ε²/8)(nπ cos)² dx̄ = ε² n²π²/16.
      const double gyro = p.gyroscopic ? eps2 * npi2 / 16.0 : 0.0;
      const int v = m.BendingIndex(0, shaft, mode);
      const int w = m.BendingIndex(1, shaft, mode);
      for (int idx : {v, w}) {
        m.mass(idx, idx) = mass;
        m.stiffness(idx, idx) = stiffness;
        m.internal_damping(idx, idx) = internal;
      }
      // Spin Ω about +m1 with the section frame Tilt(v', w')·Spin: the body spin rate is
      // Ω + ½(w'v̇' − v'ẇ'), so T ⊃ ½ J_p Ω (w'v̇' − v'ẇ') and the forces are +J_pΩ ẇ' on v',
      // −J_pΩ v̇' on w' (forward whirl stiffens).
      m.gyroscopic_per_speed(v, w) = gyro;
      m.gyroscopic_per_speed(w, v) = -gyro;
      // Kelvin–Voigt in the rotating frame: strain rates (v̇ + Ωw, ẇ − Ωv) give forces
      // C(v̇ + Ωw) on v and C(ẇ − Ωv) on w.
      m.circulatory_per_speed(v, w) = internal;
      m.circulatory_per_speed(w, v) = -internal;
      m.coordinate_names[static_cast<std::size_t>(v)] =
          "v" + std::to_string(shaft) + "_" + std::to_string(mode);
      m.coordinate_names[static_cast<std::size_t>(w)] =
          "w" + std::to_string(shaft) + "_" + std::to_string(mode);
    }
    // Mid-span damper of shaft s in both planes: D = (C_d/2)(v̇² + ẇ²) at x̄ = ½.
    for (int plane = 0; plane < 2; ++plane) {
      for (int a = 1; a <= nb; ++a) {
        for (int b = 1; b <= nb; ++b) {
          m.external_damping(m.BendingIndex(plane, shaft, a), m.BendingIndex(plane, shaft, b)) =
              0.5 * p.damper_coefficient * MidSpanValue(a) * MidSpanValue(b);
        }
      }
    }
  }

  const int t = m.TorsionIndex();
  m.coordinate_names[static_cast<std::size_t>(t)] = "phi";
  // φ(x̄) = x̄/2 on [0, 2]: ∫ (ε²/8)(x̄/2)² dx̄ = ε²/12; GJ/(m L⁴ Ω²) ∫ (1/2)² dx̄ = 1/(2π⁴(1+υ)).
  m.mass(t, t) = eps2 / 12.0;
  m.torsion_stiffness = 1.0 / (2.0 * std::pow(kPi, 4) * (1.0 + p.poisson_ratio));
  m.stiffness(t, t) = m.torsion_stiffness;
  const double torsion_mass = p.load_inertia + eps2 / 12.0;
  m.torsion_frequency = std::sqrt(m.torsion_stiffness / torsion_mass);
  m.internal_damping(t, t) = 2.0 * p.torsion_damping_ratio * m.torsion_frequency * torsion_mass;

  m.bending_frequency_1 = std::sqrt(m.stiffness(0, 0) / m.mass(0, 0));
  m.bending_frequency_2 =
      nb >= 2 ? std::sqrt(m.stiffness(1, 1) / m.mass(1, 1))
              : 4.0 / std::sqrt(1.0 + (p.rotary_inertia ? kPi * kPi * eps2 / 4 : 0.0));
  m.max_torque =
      2.0 * p.shear_yield_strain / (std::pow(kPi, 4) * p.slenderness * (1.0 + p.poisson_ratio));

  // S: coupling coordinates of the chain A (joint 0), B (1), C (2).
  using coupling::JointSide;
  using coupling::SlopeIndex;
  using coupling::SlopePlane;
  m.coupling_from_modal = Eigen::MatrixXd::Zero(16, n);
  for (int plane = 0; plane < 2; ++plane) {
    const SlopePlane sp = plane == 0 ? SlopePlane::kV : SlopePlane::kW;
    for (int mode = 1; mode <= nb; ++mode) {
      // Shaft 1 runs from A (its start) to B (its end); shaft 2 from B to C.
      m.coupling_from_modal(SlopeIndex(0, JointSide::kOutput, sp), m.BendingIndex(plane, 1, mode)) =
          SlopeAtStart(mode);
      m.coupling_from_modal(SlopeIndex(1, JointSide::kInput, sp), m.BendingIndex(plane, 1, mode)) =
          SlopeAtEnd(mode);
      m.coupling_from_modal(SlopeIndex(1, JointSide::kOutput, sp), m.BendingIndex(plane, 2, mode)) =
          SlopeAtStart(mode);
      m.coupling_from_modal(SlopeIndex(2, JointSide::kInput, sp), m.BendingIndex(plane, 2, mode)) =
          SlopeAtEnd(mode);
    }
  }
  m.coupling_from_modal(coupling::TwistIndex(1), t) = 0.5;
  m.coupling_from_modal(coupling::TwistIndex(2), t) = 0.5;
  return m;
}

coupling::NcvChain MakeTwoSegmentChain(const TwoSegmentModalModel& model,
                                       double offset_misalignment_rad) {
  DESIGN_THROW_UNLESS(std::isfinite(offset_misalignment_rad),
                      "MakeTwoSegmentChain: misalignment must be finite");
  coupling::NcvChain chain;
  chain.joints.resize(3);
  for (int j = 0; j < 3; ++j) {
    chain.joints[static_cast<std::size_t>(j)].phase_rad =
        model.parameters.joint_phases_rad[static_cast<std::size_t>(j)];
  }
  chain.joints[0].misalignment_v_rad = offset_misalignment_rad;   // δ at A
  chain.joints[2].misalignment_v_rad = -offset_misalignment_rad;  // γ = −δ at C
  return chain;
}

double TwoSegmentStaticWindup(const TwoSegmentModalModel& model, const coupling::NcvChain& chain,
                              double torque) {
  DESIGN_THROW_UNLESS(std::isfinite(torque), "TwoSegmentStaticWindup: torque must be finite");
  if (torque == 0.0) return 0.0;
  using D = coupling::Dual<double, 1>;
  const auto frames = coupling::StaticShaftFrames(chain);
  constexpr int kSamples = 64;  // far beyond the harmonic tail of bends below ~30°
  double eta = -torque / model.torsion_stiffness;
  for (int iteration = 0; iteration < 100; ++iteration) {
    std::vector<D> q(16, D(0.0));
    D half = D::Variable(0.5 * eta, 0);
    half.v[0] = 0.5;  // dτ1/dη_φ = dτ2/dη_φ = ½
    q[static_cast<std::size_t>(coupling::TwistIndex(1))] = half;
    q[static_cast<std::size_t>(coupling::TwistIndex(2))] = half;
    double mean = 0.0;
    for (int j = 0; j < kSamples; ++j) {
      const D f = coupling::LoadAngleDeviation(chain, frames, D(kPi * j / kSamples), q);
      mean += f.v[0];
    }
    mean /= kSamples;
    const double next = -torque * mean / model.torsion_stiffness;
    const double change = std::abs(next - eta);
    eta = next;
    if (change <= 1e-15 * (1.0 + std::abs(eta))) break;
  }
  return eta;
}

coupling::NcvFourierOptions TwoSegmentFourierOptions() { return coupling::NcvFourierOptions{}; }

TwoSegmentKinematics ComputeTwoSegmentKinematics(const TwoSegmentModalModel& model,
                                                 double offset_misalignment_rad, double torque,
                                                 const coupling::NcvFourierOptions& options) {
  TwoSegmentKinematics k;
  k.offset_misalignment_rad = offset_misalignment_rad;
  k.torque = torque;
  k.chain = MakeTwoSegmentChain(model, offset_misalignment_rad);
  k.static_windup = TwoSegmentStaticWindup(model, k.chain, torque);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(16);
  q[coupling::TwistIndex(1)] = 0.5 * k.static_windup;
  q[coupling::TwistIndex(2)] = 0.5 * k.static_windup;
  k.series = coupling::ComputeNcvKinematicSeries(k.chain, q, options);
  return k;
}

TwoSegmentPeriodicMatrices AssembleTwoSegmentMatrices(const TwoSegmentModalModel& model,
                                                      const TwoSegmentKinematics& kinematics,
                                                      double speed, double harmonic_tolerance) {
  DESIGN_THROW_UNLESS(speed >= 0 && std::isfinite(speed),
                      "AssembleTwoSegmentMatrices: speed must be >= 0 and finite");
  DESIGN_THROW_UNLESS(harmonic_tolerance >= 0,
                      "AssembleTwoSegmentMatrices: tolerance must be >= 0");
  coupling::NcvOperatingPoint op;
  op.shaft_speed_rad_s = speed;
  op.load_inertia_kg_m2 = model.parameters.load_inertia;
  op.load_torque_N_m = kinematics.torque;
  op.equilibrium = kinematics.series.equilibrium;
  const coupling::NcvPeriodicTerms terms =
      coupling::AssembleNcvPeriodicTerms(kinematics.series, op);
  TwoSegmentPeriodicMatrices out;
  out.speed = speed;
  out.ncv = coupling::ToModelCoordinates(terms, model.coupling_from_modal);
  out.mass = coupling::PeriodicMatrix::Constant(model.mass) + out.ncv.Mass();
  out.damping = coupling::PeriodicMatrix::Constant(model.internal_damping + model.external_damping +
                                                   speed * model.gyroscopic_per_speed) +
                out.ncv.Damping();
  out.stiffness =
      coupling::PeriodicMatrix::Constant(model.stiffness + speed * model.circulatory_per_speed) +
      out.ncv.Stiffness();
  // Entries below tolerance × the nominal scale of their matrix (stiffness, mass, and the
  // critical-damping scale √(k m) for damping) are dropped, then all-zero trailing harmonics:
  // this removes the series' round-off floor (≈ 1e-12 of the nominal stiffness), which would
  // otherwise keep hundreds of noise harmonics when the misalignment is tiny.
  const double k_scale = model.stiffness.cwiseAbs().maxCoeff();
  const double m_scale = model.mass.cwiseAbs().maxCoeff() + model.parameters.load_inertia;
  out.stiffness.Chop(harmonic_tolerance * k_scale);
  out.mass.Chop(harmonic_tolerance * m_scale);
  out.damping.Chop(harmonic_tolerance * std::sqrt(k_scale * m_scale));
  return out;
}

floquet::PeriodicSystem ToFloquetSystem(const TwoSegmentPeriodicMatrices& matrices) {
  DESIGN_THROW_UNLESS(matrices.speed > 0, "ToFloquetSystem: speed must be > 0");
  const int n = matrices.mass.rows();
  floquet::PeriodicSystem sys;
  sys.period_s = kPi / matrices.speed;
  auto first_order_a = [n](const Eigen::MatrixXd& k, const Eigen::MatrixXd& c, bool mean) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    if (mean) a.topRightCorner(n, n).setIdentity();
    a.bottomLeftCorner(n, n) = -k;
    a.bottomRightCorner(n, n) = -c;
    return a;
  };
  auto first_order_e = [n](const Eigen::MatrixXd& m, bool mean) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    if (mean) e.topLeftCorner(n, n).setIdentity();
    e.bottomRightCorner(n, n) = m;
    return e;
  };
  auto coefficient = [n](const coupling::PeriodicMatrix& p, int h, bool cosine) {
    if (h > p.num_harmonics()) return Eigen::MatrixXd(Eigen::MatrixXd::Zero(n, n));
    return Eigen::MatrixXd(cosine ? p.cos(h) : p.sin(h));
  };
  sys.A.mean = first_order_a(matrices.stiffness.mean(), matrices.damping.mean(), true);
  const int ha = std::max(matrices.stiffness.num_harmonics(), matrices.damping.num_harmonics());
  for (int h = 1; h <= ha; ++h) {
    floquet::MatrixHarmonic mh;
    mh.order = h;
    mh.sine = first_order_a(coefficient(matrices.stiffness, h, false),
                            coefficient(matrices.damping, h, false), false);
    mh.cosine = first_order_a(coefficient(matrices.stiffness, h, true),
                              coefficient(matrices.damping, h, true), false);
    sys.A.harmonics.push_back(std::move(mh));
  }
  floquet::FourierMatrix e;
  e.mean = first_order_e(matrices.mass.mean(), true);
  for (int h = 1; h <= matrices.mass.num_harmonics(); ++h) {
    floquet::MatrixHarmonic mh;
    mh.order = h;
    mh.sine = first_order_e(matrices.mass.sin(h), false);
    mh.cosine = first_order_e(matrices.mass.cos(h), false);
    e.harmonics.push_back(std::move(mh));
  }
  sys.E = std::move(e);
  return sys;
}

Eigen::MatrixXd NominalStateMatrix(const TwoSegmentModalModel& model, double speed) {
  Eigen::MatrixXd m, c, k;
  NominalBlock(model, speed, AllIndices(model.num_modes), &m, &c, &k);
  return StateMatrix(m, c, k);
}

std::vector<NominalFrequency> NominalFrequencies(const TwoSegmentModalModel& model, double speed) {
  std::vector<NominalFrequency> out;
  Eigen::MatrixXd m, c, k;
  NominalBlock(model, speed, {model.TorsionIndex()}, &m, &c, &k);
  const std::vector<double> ft = PositiveFrequencies(StateMatrix(m, c, k));
  out.push_back({"f_phi", ft.empty() ? 0.0 : ft.front()});
  NominalBlock(model, speed, ShaftOneIndices(model), &m, &c, &k);
  const std::vector<double> fb = PositiveFrequencies(StateMatrix(m, c, k));
  // Two whirls per mode, ascending: backward below forward for f0 > 0.
  for (std::size_t i = 0; i < fb.size(); ++i) {
    out.push_back({"f" + std::to_string(i / 2 + 1) + (i % 2 == 0 ? "_bw" : "_fw"), fb[i]});
  }
  std::sort(out.begin(), out.end(),
            [](const NominalFrequency& a, const NominalFrequency& b) { return a.value < b.value; });
  return out;
}

double NominalWhirlSpeed(const TwoSegmentModalModel& model, int mode, double max_speed,
                         int scan_points, double tolerance) {
  DESIGN_THROW_UNLESS(mode >= 0 && mode <= model.bending_modes,
                      "NominalWhirlSpeed: mode must be 0 (whole system) or 1 ... N_b");
  DESIGN_THROW_UNLESS(max_speed > 0 && scan_points >= 2 && tolerance > 0,
                      "NominalWhirlSpeed: max_speed > 0, scan_points >= 2, tolerance > 0");
  std::vector<int> idx;
  if (mode == 0) {
    idx = AllIndices(model.num_modes);
  } else {
    idx = {model.BendingIndex(0, 1, mode), model.BendingIndex(1, 1, mode)};
  }
  auto margin = [&](double f) {
    Eigen::MatrixXd m, c, k;
    NominalBlock(model, f, idx, &m, &c, &k);
    return MaxRealEigenvalue(StateMatrix(m, c, k));
  };
  double lo = 0.0;
  for (int i = 1; i <= scan_points; ++i) {
    const double f = max_speed * i / scan_points;
    if (margin(f) > 0) {
      double hi = f;
      while (hi - lo > tolerance) {
        const double mid = 0.5 * (lo + hi);
        (margin(mid) > 0 ? hi : lo) = mid;
      }
      return 0.5 * (lo + hi);
    }
    lo = f;
  }
  return std::numeric_limits<double>::infinity();
}

double ClosedFormWhirlSpeed(const TwoSegmentModalModel& model, int mode) {
  DESIGN_THROW_UNLESS(mode >= 1 && mode <= model.bending_modes,
                      "ClosedFormWhirlSpeed: mode must be in 1 ... N_b");
  const BendingModeScalars s = ModeScalars(model, mode);
  if (s.internal <= 0) return std::numeric_limits<double>::infinity();
  const double r = s.internal / (s.internal + s.external);
  const double denominator = r * (s.mass * r - s.gyroscopic);
  if (denominator <= 0) return std::numeric_limits<double>::infinity();
  return std::sqrt(s.stiffness / denominator);
}

std::vector<CombinationSpeed> NominalCombinationSpeeds(const TwoSegmentModalModel& model,
                                                       double min_speed, double max_speed,
                                                       int max_harmonic, bool include_difference) {
  DESIGN_THROW_UNLESS(
      min_speed >= 0 && max_speed > min_speed && max_harmonic >= 1,
      "NominalCombinationSpeeds: need 0 <= min_speed < max_speed, max_harmonic >= 1");
  const std::vector<NominalFrequency> at_rest = NominalFrequencies(model, 0.0);
  const std::size_t nf = at_rest.size();
  std::vector<CombinationSpeed> out;
  for (int k = 1; k <= max_harmonic; ++k) {
    for (std::size_t i = 0; i < nf; ++i) {
      for (std::size_t j = i; j < nf; ++j) {
        for (int type = 0; type < (include_difference ? 2 : 1); ++type) {
          const bool sum = type == 0;
          if (!sum && i == j) continue;  // ω_i − ω_i = 0
          // Fixed point f = (ω_i(f) ± ω_j(f))/(2k): the frequencies move only through the
          // gyroscopic and circulatory terms (O(ε²), O(ζ)), so this contracts quickly.
          auto rhs = [&](double f) {
            const std::vector<NominalFrequency> w = NominalFrequencies(model, f);
            const double a = w[i].value, b = w[j].value;
            return (sum ? a + b : std::abs(b - a)) / (2.0 * k);
          };
          double f = rhs(0.0);
          for (int it = 0; it < 60; ++it) {
            const double next = rhs(f);
            const double change = std::abs(next - f);
            f = next;
            if (change <= 1e-13 * (1.0 + f)) break;
          }
          if (f < min_speed || f > max_speed) continue;
          CombinationSpeed c;
          c.speed = f;
          c.harmonic = k;
          c.sum = sum;
          std::ostringstream label;
          label << "(" << at_rest[j].label << (sum ? " + " : " - ") << at_rest[i].label << ")";
          label << "/" << 2 * k;
          c.label = label.str();
          out.push_back(c);
        }
      }
    }
  }
  std::sort(out.begin(), out.end(),
            [](const CombinationSpeed& a, const CombinationSpeed& b) { return a.speed < b.speed; });
  return out;
}

bool SpeedAxisOptions::IsValid(std::string* error) const {
  if (!(min_speed > 0 && std::isfinite(min_speed))) return Fail(error, "min_speed must be > 0");
  if (!(max_speed > min_speed && std::isfinite(max_speed)))
    return Fail(error, "max_speed must be > min_speed and finite");
  if (uniform_points < 2) return Fail(error, "uniform_points must be >= 2");
  if (max_harmonic < 1 || max_harmonic > 10) return Fail(error, "max_harmonic must be in 1 ... 10");
  if (!(cluster_half_width > 0 && cluster_half_width < 0.5))
    return Fail(error, "cluster_half_width must be in (0, 0.5)");
  if (cluster_points_per_side < 1 || cluster_points_per_side > 1000)
    return Fail(error, "cluster_points_per_side must be in 1 ... 1000");
  return true;
}

std::vector<double> BuildSpeedAxis(const std::vector<TwoSegmentModalModel>& models,
                                   const SpeedAxisOptions& options,
                                   std::vector<CombinationSpeed>* centres) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "SpeedAxisOptions: " + error);
  std::vector<double> axis;
  const int nu = options.uniform_points;
  for (int i = 0; i < nu; ++i) {
    axis.push_back(options.min_speed + (options.max_speed - options.min_speed) * i / (nu - 1));
  }
  std::vector<CombinationSpeed> used;
  if (options.refine) {
    for (const TwoSegmentModalModel& model : models) {
      // A zone centred just outside the range still reaches into it by its half-width.
      const double lo = options.min_speed / (1.0 + options.cluster_half_width);
      const double hi = options.max_speed / (1.0 - options.cluster_half_width);
      for (const CombinationSpeed& c : NominalCombinationSpeeds(model, lo, hi, options.max_harmonic,
                                                                options.include_difference)) {
        used.push_back(c);
      }
    }
    std::sort(used.begin(), used.end(), [](const CombinationSpeed& a, const CombinationSpeed& b) {
      return a.speed < b.speed;
    });
    const int jn = options.cluster_points_per_side;
    const double finest = options.cluster_half_width / (double(jn) * jn);  // relative
    std::size_t g = 0;
    while (g < used.size()) {
      std::size_t e = g;
      double sum = used[g].speed;
      axis.push_back(used[g].speed);
      while (e + 1 < used.size() && used[e + 1].speed - used[e].speed < finest * used[e].speed) {
        ++e;
        sum += used[e].speed;
        axis.push_back(used[e].speed);
      }
      const double centre = sum / static_cast<double>(e - g + 1);
      for (int j = 1; j <= jn; ++j) {
        const double offset = options.cluster_half_width * centre * (double(j) * j) / (jn * jn);
        axis.push_back(centre - offset);
        axis.push_back(centre + offset);
      }
      g = e + 1;
    }
  }
  std::vector<double> clipped;
  for (double f : axis) {
    if (f >= options.min_speed - 1e-12 && f <= options.max_speed + 1e-12) {
      clipped.push_back(std::clamp(f, options.min_speed, options.max_speed));
    }
  }
  std::sort(clipped.begin(), clipped.end());
  std::vector<double> merged;
  for (double f : clipped) {
    if (merged.empty() || f - merged.back() > 1e-9) merged.push_back(f);
  }
  if (centres) *centres = used;
  return merged;
}

floquet::FloquetResult AnalyzeTwoSegmentStability(const TwoSegmentModalModel& model,
                                                  const TwoSegmentKinematics& kinematics,
                                                  double speed,
                                                  const floquet::FloquetOptions& options,
                                                  TwoSegmentStabilityWorkspace* workspace,
                                                  double harmonic_tolerance) {
  DESIGN_THROW_UNLESS(workspace != nullptr, "AnalyzeTwoSegmentStability: workspace is null");
  DESIGN_THROW_UNLESS(speed > 0, "AnalyzeTwoSegmentStability: speed must be > 0");
  const TwoSegmentPeriodicMatrices matrices =
      AssembleTwoSegmentMatrices(model, kinematics, speed, harmonic_tolerance);
  const bool descriptor = matrices.mass.num_harmonics() > 0;
  const floquet::PreparedSystem prepared(ToFloquetSystem(matrices));
  if (!workspace->floquet || !workspace->floquet->Fits(prepared) ||
      workspace->descriptor != descriptor) {
    workspace->floquet.emplace(prepared);
    workspace->descriptor = descriptor;
  }
  return floquet::AnalyzeFloquet(prepared, options, &*workspace->floquet);
}

}  // namespace design::robust
