#include "design/analysis/synchronous_excitation.h"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "design/core/error.h"
#include "design/core/units.h"
#include "design/model/static_load.h"
#include "synchronous_solve.h"

namespace design::analysis {
namespace {

using cd = std::complex<double>;
using units::kPi;
const cd kI(0.0, 1.0);

// Profile value and derivative of a distribution shape at absolute x on a segment.
void Profile(const model::SegmentSpec& seg, DistributionShape shape, double amplitude, double x,
             double* r, double* dr) {
  if (shape == DistributionShape::kUniform) {
    *r = amplitude;
    *dr = 0.0;
    return;
  }
  const double k = kPi / seg.length_m, s = x - seg.start_m;
  *r = amplitude * std::sin(k * s);
  *dr = amplitude * k * std::cos(k * s);
}

void CheckRotatingSegment(const model::RotorModel& model, int segment, const std::string& who) {
  DESIGN_THROW_UNLESS(segment >= 0 && segment < static_cast<int>(model.segments().size()),
                      who + ".segment = " + std::to_string(segment) + " does not exist");
  DESIGN_THROW_UNLESS(model.segments()[segment].rotating,
                      who + ": segment " + std::to_string(segment) + " is not rotating");
}

void CheckDistribution(const model::RotorModel& model, const EccentricityDistribution& d,
                       std::size_t i) {
  const std::string who = "eccentricity[" + std::to_string(i) + "]";
  CheckRotatingSegment(model, d.segment, who);
  DESIGN_THROW_UNLESS(d.eccentricity_m >= 0 && std::isfinite(d.eccentricity_m),
                      who + ".eccentricity_m must be >= 0");
  DESIGN_THROW_UNLESS(std::isfinite(d.phase_rad), who + ".phase_rad must be finite");
}

// Nodal bow values of one node of `seg` at x: [u v w phi th_y th_z] (complex amplitudes).
Eigen::Matrix<cd, 6, 1> NodalBow(const model::SegmentSpec& seg, const ShaftBow& b, double x) {
  double r = 0, dr = 0;
  Profile(seg, DistributionShape::kFirstOrderSine, b.amplitude_m, x, &r, &dr);
  const cd dir = std::exp(kI * b.phase_rad);
  Eigen::Matrix<cd, 6, 1> q = Eigen::Matrix<cd, 6, 1>::Zero();
  q(1) = r * dir;        // v
  q(2) = -kI * r * dir;  // w
  q(5) = dr * dir;       // th_z = v'
  q(4) = kI * dr * dir;  // th_y = -w'
  return q;
}

void CheckBow(const model::RotorModel& model, const ShaftBow& b, std::size_t i) {
  const std::string who = "bows[" + std::to_string(i) + "]";
  CheckRotatingSegment(model, b.segment, who);
  DESIGN_THROW_UNLESS(b.amplitude_m >= 0 && std::isfinite(b.amplitude_m),
                      who + ".amplitude_m must be >= 0");
  DESIGN_THROW_UNLESS(std::isfinite(b.phase_rad), who + ".phase_rad must be finite");
}

}  // namespace

double PermissibleResidualUnbalanceKgM(double grade_mm_s, double mass_kg, double speed_rad_s) {
  DESIGN_THROW_UNLESS(grade_mm_s >= 0 && mass_kg >= 0 && speed_rad_s > 0,
                      "PermissibleResidualUnbalanceKgM: need G >= 0, m >= 0, Omega > 0");
  return grade_mm_s * 1e-3 * mass_kg / speed_rad_s;
}

double PermissibleEccentricityM(double grade_mm_s, double speed_rad_s) {
  DESIGN_THROW_UNLESS(grade_mm_s >= 0 && speed_rad_s > 0,
                      "PermissibleEccentricityM: need G >= 0, Omega > 0");
  return grade_mm_s * 1e-3 / speed_rad_s;
}

double BalanceGradeMmS(double unbalance_kg_m, double mass_kg, double speed_rad_s) {
  DESIGN_THROW_UNLESS(unbalance_kg_m >= 0 && mass_kg > 0 && speed_rad_s > 0,
                      "BalanceGradeMmS: need U >= 0, m > 0, Omega > 0");
  return unbalance_kg_m * speed_rad_s / mass_kg * 1e3;
}

Eigen::VectorXcd DistributedUnbalanceForce(const model::RotorModel& model,
                                           const std::vector<EccentricityDistribution>& dists,
                                           double speed_rad_s) {
  Eigen::VectorXcd f = Eigen::VectorXcd::Zero(model.num_dofs());
  const double w2 = speed_rad_s * speed_rad_s;
  for (std::size_t i = 0; i < dists.size(); ++i) {
    const EccentricityDistribution& d = dists[i];
    CheckDistribution(model, d, i);
    const model::SegmentSpec& seg = model.segments()[d.segment];
    const double mu = seg.section.density_kg_m3 * seg.section.area_m2;
    const cd dir = std::exp(kI * d.phase_rad);
    f += model::LineLoadVector(model, d.segment, seg.start_m, seg.start_m + seg.length_m,
                               model::ComplexLineLoadFunction([&](double x) -> Eigen::Vector3cd {
                                 double r = 0, dr = 0;
                                 Profile(seg, d.shape, d.eccentricity_m, x, &r, &dr);
                                 const cd fv = mu * r * w2 * dir;
                                 return Eigen::Vector3cd(0.0, fv, -kI * fv);
                               }),
                               6);
  }
  return f;
}

std::vector<PointUnbalance> LumpedPointUnbalances(
    const model::RotorModel& model, const std::vector<EccentricityDistribution>& dists) {
  // 6-point Gauss-Legendre on [0, 1] is plenty for the integral of a sine over an element.
  static constexpr double kX[6] = {0.033765242898423975, 0.16939530676686776, 0.38069040695840156,
                                   0.61930959304159844,  0.83060469323313224, 0.96623475710157603};
  static constexpr double kW[6] = {0.085662246189585172, 0.18038078652406930, 0.23395696728634552,
                                   0.23395696728634552,  0.18038078652406930, 0.085662246189585172};
  std::vector<PointUnbalance> out;
  for (std::size_t i = 0; i < dists.size(); ++i) {
    const EccentricityDistribution& d = dists[i];
    CheckDistribution(model, d, i);
    const model::SegmentSpec& seg = model.segments()[d.segment];
    const double mu = seg.section.density_kg_m3 * seg.section.area_m2;
    for (const model::ElementInfo& e : model.elements()) {
      if (e.segment != d.segment) continue;
      const double xa = model.nodes()[e.node_a].x_m;
      double integral = 0;
      for (int g = 0; g < 6; ++g) {
        double r = 0, dr = 0;
        Profile(seg, d.shape, d.eccentricity_m, xa + kX[g] * e.length_m, &r, &dr);
        integral += kW[g] * e.length_m * mu * r;
      }
      out.push_back({{d.segment, xa}, 0.5 * integral, d.phase_rad});
      out.push_back({{d.segment, model.nodes()[e.node_b].x_m}, 0.5 * integral, d.phase_rad});
    }
  }
  return out;
}

Eigen::VectorXcd BowShapeFull(const model::RotorModel& model, const std::vector<ShaftBow>& bows) {
  Eigen::VectorXcd q = Eigen::VectorXcd::Zero(model.num_full_dofs());
  for (std::size_t i = 0; i < bows.size(); ++i) {
    CheckBow(model, bows[i], i);
    const model::SegmentSpec& seg = model.segments()[bows[i].segment];
    for (int n = model.FirstNode(bows[i].segment); n <= model.LastNode(bows[i].segment); ++n) {
      q.segment(model::kDofsPerNode * n, 6) = NodalBow(seg, bows[i], model.nodes()[n].x_m);
    }
  }
  return q;
}

Eigen::VectorXcd BowForce(const model::RotorModel& model, const std::vector<ShaftBow>& bows) {
  Eigen::VectorXcd full = Eigen::VectorXcd::Zero(model.num_full_dofs());
  for (std::size_t i = 0; i < bows.size(); ++i) {
    CheckBow(model, bows[i], i);
    const ShaftBow& b = bows[i];
    const model::SegmentSpec& seg = model.segments()[b.segment];
    for (int e = 0; e < static_cast<int>(model.elements().size()); ++e) {
      const model::ElementInfo& el = model.elements()[e];
      if (el.segment != b.segment) continue;
      Eigen::Matrix<cd, 12, 1> qe;
      qe.head(6) = NodalBow(seg, b, model.nodes()[el.node_a].x_m);
      qe.tail(6) = NodalBow(seg, b, model.nodes()[el.node_b].x_m);
      const Eigen::Matrix<cd, 12, 1> fe = model.ElementMatrices(e).stiffness.cast<cd>() * qe;
      full.segment(model::kDofsPerNode * el.node_a, 6) += fe.head(6);
      full.segment(model::kDofsPerNode * el.node_b, 6) += fe.tail(6);
    }
  }
  return model.constraint_map().transpose().cast<cd>() * full;
}

Eigen::VectorXcd SynchronousForce(const model::RotorModel& model, const SynchronousExcitation& x,
                                  double speed_rad_s) {
  Eigen::VectorXcd f = UnbalanceForce(model, x.point_unbalances, speed_rad_s);
  if (!x.eccentricity.empty()) {
    if (x.integration == EccentricityIntegration::kConsistent) {
      f += DistributedUnbalanceForce(model, x.eccentricity, speed_rad_s);
    } else {
      f += UnbalanceForce(model, LumpedPointUnbalances(model, x.eccentricity), speed_rad_s);
    }
  }
  if (!x.bows.empty()) f += BowForce(model, x.bows);
  return f;
}

SynchronousResponseResult SynchronousResponse(const model::RotorModel& model,
                                              const SynchronousExcitation& x,
                                              const std::vector<ResponseOutput>& outputs,
                                              const Eigen::VectorXd& speeds) {
  SynchronousResponseResult r;
  r.speeds_rad_s = speeds;
  const int no = static_cast<int>(outputs.size());
  Eigen::MatrixXcd Out(no, model.num_dofs());
  Eigen::VectorXcd runout = Eigen::VectorXcd::Zero(no);
  for (int k = 0; k < no; ++k) {
    const int node = model.FindNode(outputs[k].at);
    Out.row(k) = model.DofRow(node, outputs[k].dof).cast<cd>();
    for (std::size_t j = 0; j < x.runouts.size(); ++j) {
      const SensorRunout& ro = x.runouts[j];
      DESIGN_THROW_UNLESS(ro.amplitude_m >= 0 && std::isfinite(ro.amplitude_m),
                          "runouts[" + std::to_string(j) + "].amplitude_m must be >= 0");
      if (model.FindNode(ro.at) != node) continue;
      const cd a = ro.amplitude_m * std::exp(kI * ro.phase_rad);
      if (outputs[k].dof == model::Dof::kLateralY) runout(k) += a;
      if (outputs[k].dof == model::Dof::kLateralZ) runout(k) += -kI * a;
    }
  }
  // Speed-independent parts of the force, computed once.
  Eigen::VectorXcd f_static = Eigen::VectorXcd::Zero(model.num_dofs());
  if (!x.bows.empty()) f_static = BowForce(model, x.bows);
  std::vector<PointUnbalance> points = x.point_unbalances;
  if (x.integration == EccentricityIntegration::kLumped && !x.eccentricity.empty()) {
    const auto lumped = LumpedPointUnbalances(model, x.eccentricity);
    points.insert(points.end(), lumped.begin(), lumped.end());
  }
  Eigen::VectorXcd f_unit_distributed = Eigen::VectorXcd::Zero(model.num_dofs());
  if (x.integration == EccentricityIntegration::kConsistent && !x.eccentricity.empty()) {
    f_unit_distributed = DistributedUnbalanceForce(model, x.eccentricity, 1.0);
  }
  const Eigen::VectorXcd f_unit_points = UnbalanceForce(model, points, 1.0);

  r.displacement.resize(no, speeds.size());
  r.measured.resize(no, speeds.size());
  for (int s = 0; s < speeds.size(); ++s) {
    const double w = speeds(s);
    const Eigen::VectorXcd F = f_static + (w * w) * (f_unit_points + f_unit_distributed);
    Eigen::VectorXcd Q;
    if (!internal::SolveSynchronous(model, w, F, &Q, &r.message)) return r;
    r.displacement.col(s) = Out * Q;
    r.measured.col(s) = r.displacement.col(s) + runout;
  }
  r.status = Status::kSuccess;
  r.message = std::to_string(no) + " outputs at " + std::to_string(speeds.size()) + " speeds";
  return r;
}

}  // namespace design::analysis
