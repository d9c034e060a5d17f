#include "design/analysis/static_equilibrium.h"

#include <Eigen/LU>
#include <Eigen/QR>
#include <array>
#include <cmath>
#include <sstream>

#include "design/core/error.h"

namespace design::analysis {
namespace {

// The DOF kinds that carry more than 10% of the squared amplitude of the null vectors (given
// in Jacobi-scaled reduced coordinates).
std::string DescribeMechanisms(const model::RotorModel& model, const Eigen::MatrixXd& null_q) {
  std::array<double, model::kDofsPerNode> share{};
  double total = 0;
  for (int c = 0; c < null_q.cols(); ++c) {
    const Eigen::VectorXd full = model.constraint_map() * null_q.col(c);
    const double n2 = full.squaredNorm();
    if (n2 == 0) continue;
    for (int i = 0; i < full.size(); ++i) {
      share[i % model::kDofsPerNode] += full(i) * full(i) / n2;
    }
    total += 1.0;
  }
  std::string out;
  for (int k = 0; k < model::kDofsPerNode; ++k) {
    if (total > 0 && share[k] > 0.1 * total) {
      if (!out.empty()) out += ", ";
      out += DofName(model::kAllDofs[k]);
    }
  }
  return out;
}

}  // namespace

const char* DofName(model::Dof dof) {
  switch (dof) {
    case model::Dof::kAxial:
      return "axial";
    case model::Dof::kLateralY:
      return "lateral_y";
    case model::Dof::kLateralZ:
      return "lateral_z";
    case model::Dof::kTorsion:
      return "torsion";
    case model::Dof::kRotationY:
      return "rotation_y";
    case model::Dof::kRotationZ:
      return "rotation_z";
  }
  return "?";
}

bool StaticOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!std::isfinite(speed_rad_s)) return fail("speed_rad_s must be finite");
  if (!(singular_tolerance > 0 && singular_tolerance < 1e-3)) {
    return fail("singular_tolerance must be in (0, 1e-3)");
  }
  if (!(load_tolerance > 0 && load_tolerance < 1)) return fail("load_tolerance must be in (0, 1)");
  return true;
}

StaticResult SolveStatic(const model::RotorModel& model, const Eigen::VectorXd& load,
                         const StaticOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "StaticOptions." + error);
  DESIGN_THROW_UNLESS(load.size() == model.num_dofs(),
                      "SolveStatic: load has " + std::to_string(load.size()) +
                          " entries, the model " + std::to_string(model.num_dofs()) + " DOFs");
  const int n = model.num_dofs();
  const Eigen::MatrixXd K =
      model.stiffness() + model.load_stiffness() + options.speed_rad_s * model.rotating_damping();
  // Jacobi scaling puts translations and rotations (and stiff supports) on one footing, so the
  // rank decision is about the structure, not the units.
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) {
    const double kii = std::abs(K(i, i));
    d(i) = kii > 0 ? 1.0 / std::sqrt(kii) : 1.0;
  }
  const Eigen::MatrixXd Ks = d.asDiagonal() * K * d.asDiagonal();
  const Eigen::VectorXd fs = d.asDiagonal() * load;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Ks);
  lu.setThreshold(options.singular_tolerance);

  StaticResult r;
  r.displacement = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd ys;
  if (lu.rank() == n) {
    ys = lu.solve(fs);
  } else {
    const Eigen::MatrixXd null_right = lu.kernel();
    r.num_mechanisms = static_cast<int>(null_right.cols());
    // Described in the scaled coordinates (unit diagonal stiffness), where translations and
    // rotations are comparable.
    r.mechanism_dofs = DescribeMechanisms(model, null_right);
    std::ostringstream os;
    os << "stiffness is singular: " << r.num_mechanisms << " mechanism"
       << (r.num_mechanisms > 1 ? "s" : "") << " (" << r.mechanism_dofs << ")";
    if (options.mechanisms == MechanismPolicy::kFail) {
      os << "; add supports or constraints, or use MechanismPolicy::kFixUnloaded";
      r.message = os.str();
      return r;
    }
    // A load doing work on a left null vector has no equilibrium.
    Eigen::FullPivLU<Eigen::MatrixXd> lut(Ks.transpose());
    lut.setThreshold(options.singular_tolerance);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(lut.kernel());
    const Eigen::MatrixXd Z = qr.householderQ() * Eigen::MatrixXd::Identity(n, lut.kernel().cols());
    const double work = (Z.transpose() * fs).cwiseAbs().maxCoeff();
    if (work > options.load_tolerance * std::max(fs.norm(), 1e-300)) {
      os << "; the load drives it (relative work " << work / fs.norm()
         << "), so there is no static equilibrium: the structure needs a support against it";
      r.message = os.str();
      return r;
    }
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Ks);
    cod.setThreshold(options.singular_tolerance);
    ys = cod.solve(fs);  // minimum norm: no component along the unloaded mechanisms
    r.message = os.str() + ", not loaded: held at zero; ";
  }
  r.displacement = d.asDiagonal() * ys;
  const double fnorm = fs.norm();
  r.relative_residual = fnorm > 0 ? (Ks * ys - fs).norm() / fnorm : (Ks * ys).norm();
  if (!r.displacement.allFinite() || r.relative_residual > 1e-8) {
    std::ostringstream os;
    os << r.message << "static solve inaccurate (relative residual " << r.relative_residual << ")";
    r.message = os.str();
    return r;
  }
  r.status = Status::kSuccess;
  std::ostringstream os;
  os << r.message << "static solution of " << n << " DOFs, relative residual "
     << r.relative_residual;
  r.message = os.str();
  return r;
}

StaticResult StaticEquilibrium(const model::RotorModel& model, const model::StaticLoadCase& c,
                               const StaticOptions& options) {
  return SolveStatic(model, model::StaticLoadVector(model, c), options);
}

}  // namespace design::analysis
