#include "design/analysis/modes.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "design/core/error.h"
#include "design/core/units.h"

namespace design::analysis {

bool UndampedModesOptions::IsValid(std::string* error) const {
  if (max_modes < 0) {
    if (error) *error = "max_modes must be >= 0";
    return false;
  }
  if (!(max_frequency_rad_s >= 0)) {
    if (error) *error = "max_frequency_rad_s must be >= 0";
    return false;
  }
  return true;
}

bool DampedModesOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (max_modes < 0) return fail("max_modes must be >= 0");
  if (!(max_frequency_rad_s >= 0)) return fail("max_frequency_rad_s must be >= 0");
  if (!(whirl_tolerance >= 0 && whirl_tolerance < 1))
    return fail("whirl_tolerance must be in [0, 1)");
  if (!(lateral_threshold >= 0 && lateral_threshold < 1)) {
    return fail("lateral_threshold must be in [0, 1)");
  }
  return true;
}

const char* ToString(Whirl whirl) {
  switch (whirl) {
    case Whirl::kForward:
      return "forward";
    case Whirl::kBackward:
      return "backward";
    case Whirl::kMixed:
      return "mixed";
    case Whirl::kNotLateral:
      return "not-lateral";
  }
  return "?";
}

namespace {

// Eigenpairs of (K, M) with M positive definite.
bool SymmetricDefinite(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M, Eigen::VectorXd* lambda,
                       Eigen::MatrixXd* shapes) {
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) return false;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(
      K, M, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (es.info() != Eigen::Success) return false;
  *lambda = es.eigenvalues();   // ascending
  *shapes = es.eigenvectors();  // M-normalised by the solver
  return true;
}

// Indices of DOFs whose mass row and column are zero (massless DOFs).
std::vector<int> MasslessDofs(const Eigen::MatrixXd& M) {
  std::vector<int> z;
  const double scale = M.cwiseAbs().maxCoeff();
  for (int i = 0; i < M.rows(); ++i) {
    if (M.row(i).cwiseAbs().maxCoeff() <= 1e-14 * scale) z.push_back(i);
  }
  return z;
}

}  // namespace

UndampedModesResult UndampedModes(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M,
                                  const UndampedModesOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "UndampedModesOptions." + error);
  DESIGN_THROW_UNLESS(K.rows() == K.cols() && M.rows() == M.cols() && K.rows() == M.rows(),
                      "UndampedModes: K and M must be square and of the same size");
  UndampedModesResult r;
  Eigen::VectorXd lambda;
  Eigen::MatrixXd shapes;
  if (!SymmetricDefinite(K, M, &lambda, &shapes)) {
    // Massless DOFs (a massless shaft, a coupling node): condense them statically, which is
    // exact for undamped modes, q_z = -K_zz^-1 K_zm q_m.
    const std::vector<int> z = MasslessDofs(M);
    std::vector<int> m;
    for (int i = 0, k = 0; i < M.rows(); ++i) {
      if (k < static_cast<int>(z.size()) && z[k] == i) {
        ++k;
      } else {
        m.push_back(i);
      }
    }
    if (z.empty() || m.empty()) {
      r.message = "mass matrix is not positive definite";
      return r;
    }
    auto sub = [](const Eigen::MatrixXd& A, const std::vector<int>& rows,
                  const std::vector<int>& cols) {
      Eigen::MatrixXd out(rows.size(), cols.size());
      for (std::size_t i = 0; i < rows.size(); ++i) {
        for (std::size_t j = 0; j < cols.size(); ++j) out(i, j) = A(rows[i], cols[j]);
      }
      return out;
    };
    const Eigen::LDLT<Eigen::MatrixXd> kzz(sub(K, z, z));
    if (kzz.info() != Eigen::Success || kzz.rcond() < 1e-14) {
      r.message = "massless DOFs without stiffness: mass matrix singular and not condensable";
      return r;
    }
    const Eigen::MatrixXd x = kzz.solve(sub(K, z, m));  // K_zz^-1 K_zm
    const Eigen::MatrixXd kc = sub(K, m, m) - sub(K, m, z) * x;
    Eigen::MatrixXd sc;
    if (!SymmetricDefinite(0.5 * (kc + kc.transpose()), sub(M, m, m), &lambda, &sc)) {
      r.message = "mass matrix of the massive DOFs is not positive definite";
      return r;
    }
    shapes.resize(M.rows(), sc.cols());
    const Eigen::MatrixXd qz = -x * sc;
    for (std::size_t i = 0; i < m.size(); ++i) shapes.row(m[i]) = sc.row(i);
    for (std::size_t i = 0; i < z.size(); ++i) shapes.row(z[i]) = qz.row(i);
  }
  int n = static_cast<int>(lambda.size());
  if (options.max_modes > 0) n = std::min(n, options.max_modes);
  if (options.max_frequency_rad_s > 0) {
    const double l_max = options.max_frequency_rad_s * options.max_frequency_rad_s;
    int k = 0;
    while (k < n && lambda(k) <= l_max) ++k;
    n = k;
  }
  r.frequencies_rad_s = lambda.head(n).cwiseMax(0.0).cwiseSqrt();
  r.shapes = shapes.leftCols(n);
  r.status = Status::kSuccess;
  std::ostringstream os;
  os << n << " undamped modes";
  r.message = os.str();
  return r;
}

UndampedModesResult UndampedModes(const model::RotorModel& model,
                                  const UndampedModesOptions& options) {
  return UndampedModes(model.stiffness() + model.load_stiffness(), model.mass(), options);
}

Whirl ClassifyWhirl(const model::RotorModel& model, const Eigen::VectorXcd& shape,
                    const DampedModesOptions& options, double* forward_index) {
  using model::Dof;
  const auto& T = model.constraint_map();
  const Eigen::VectorXcd full = T * shape;
  std::vector<double> rf, rb;
  double rmax = 0, full_max = full.cwiseAbs().maxCoeff();
  for (std::size_t n = 0; n < model.nodes().size(); ++n) {
    if (!model.nodes()[n].rotating) continue;
    const std::complex<double> V = full(model.FullDofIndex(static_cast<int>(n), Dof::kLateralY));
    const std::complex<double> W = full(model.FullDofIndex(static_cast<int>(n), Dof::kLateralZ));
    const std::complex<double> i(0.0, 1.0);
    rf.push_back(std::abs(V + i * W) / 2);
    rb.push_back(std::abs(V - i * W) / 2);
    rmax = std::max(rmax, std::max(rf.back(), rb.back()));
  }
  double num = 0, den = 0;
  for (std::size_t k = 0; k < rf.size(); ++k) {
    num += rf[k] * rf[k] - rb[k] * rb[k];
    den += rf[k] * rf[k] + rb[k] * rb[k];
  }
  if (forward_index) *forward_index = den > 0 ? num / den : 0.0;
  // Lateral motion negligible against the largest entry of the mode (radians and metres mixed:
  // a torsional or axial mode has translations at round-off level).
  if (rf.empty() || rmax <= options.lateral_threshold * full_max) return Whirl::kNotLateral;
  int fwd = 0, bwd = 0;
  for (std::size_t k = 0; k < rf.size(); ++k) {
    const double big = std::max(rf[k], rb[k]);
    if (big < options.lateral_threshold * rmax) continue;
    if (rf[k] - rb[k] > options.whirl_tolerance * big) {
      ++fwd;
    } else if (rb[k] - rf[k] > options.whirl_tolerance * big) {
      ++bwd;
    }
  }
  if (fwd > 0 && bwd == 0) return Whirl::kForward;
  if (bwd > 0 && fwd == 0) return Whirl::kBackward;
  return Whirl::kMixed;
}

DampedModesResult DampedModes(const model::RotorModel& model, double speed_rad_s,
                              const DampedModesOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "DampedModesOptions." + error);
  DampedModesResult r;
  r.speed_rad_s = speed_rad_s;
  const model::SystemMatrices sys = model.MatricesAt(speed_rad_s);
  const int n = model.num_dofs();
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd vectors;
  const Eigen::LLT<Eigen::MatrixXd> llt(sys.mass);
  if (llt.info() == Eigen::Success) {
    // State matrix [[0, I], [-M^-1 K, -M^-1 C]], x = [q; q'].
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    A.topRightCorner(n, n).setIdentity();
    A.bottomLeftCorner(n, n) = -llt.solve(sys.stiffness);
    A.bottomRightCorner(n, n) = -llt.solve(sys.damping);
    Eigen::EigenSolver<Eigen::MatrixXd> es(A, true);
    if (es.info() != Eigen::Success) {
      r.message = "eigen-solver failed on the state matrix";
      return r;
    }
    lambda = es.eigenvalues();
    vectors = es.eigenvectors();
  } else {
    // Singular mass (massless DOFs): QZ on the pencil of y = [q; q' / sigma],
    //   [[0, sigma mbar I], [-K / sigma, -C]] - s [[mbar I, 0], [0, M]],
    // scaled by sigma = sqrt(|K| / |M|) and mbar = |M| so that all blocks are comparable.
    // Massless undamped DOFs give infinite eigenvalues (beta = 0), dropped below.
    const double mbar = std::max(sys.mass.cwiseAbs().maxCoeff(), 1e-300);
    const double sigma = std::sqrt(std::max(sys.stiffness.cwiseAbs().maxCoeff(), 1e-300) / mbar);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n), B = A;
    A.topRightCorner(n, n) = sigma * mbar * Eigen::MatrixXd::Identity(n, n);
    A.bottomLeftCorner(n, n) = -sys.stiffness / sigma;
    A.bottomRightCorner(n, n) = -sys.damping;
    B.topLeftCorner(n, n) = mbar * Eigen::MatrixXd::Identity(n, n);
    B.bottomRightCorner(n, n) = sys.mass;
    Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> qz(A, B, true);
    if (qz.info() != Eigen::Success) {
      r.message = "QZ eigen-solver failed on the state pencil";
      return r;
    }
    const Eigen::VectorXd betas = qz.betas();
    const Eigen::VectorXcd alphas = qz.alphas();
    std::vector<int> finite;
    for (int k = 0; k < 2 * n; ++k) {
      if (std::abs(betas(k)) > 1e-12 * mbar) finite.push_back(k);
    }
    lambda.resize(finite.size());
    vectors.resize(2 * n, finite.size());
    const Eigen::MatrixXcd all = qz.eigenvectors();
    for (std::size_t k = 0; k < finite.size(); ++k) {
      lambda(k) = alphas(finite[k]) / betas(finite[k]);
      vectors.col(k) = all.col(finite[k]);
    }
  }
  const double scale = std::max(1.0, lambda.cwiseAbs().maxCoeff());
  const double real_tol = 1e-10 * scale;
  for (int k = 0; k < lambda.size(); ++k) {
    const std::complex<double> l = lambda(k);
    const bool is_real = std::abs(l.imag()) <= real_tol;
    if (l.imag() < -real_tol) continue;  // keep one of each conjugate pair
    if (is_real && !options.keep_real_eigenvalues) continue;
    if (options.max_frequency_rad_s > 0 && std::abs(l) > options.max_frequency_rad_s) continue;
    DampedMode m;
    m.eigenvalue = is_real ? std::complex<double>(l.real(), 0.0) : l;
    m.frequency_rad_s = std::max(0.0, m.eigenvalue.imag());
    m.natural_frequency_rad_s = std::abs(l);
    m.damping_ratio = m.natural_frequency_rad_s > 0 ? -l.real() / m.natural_frequency_rad_s : 0.0;
    m.log_decrement = is_real ? std::numeric_limits<double>::infinity()
                              : -2.0 * design::units::kPi * l.real() / l.imag();
    m.shape = vectors.col(k).head(n);
    const double norm = m.shape.norm();
    if (norm > 0) m.shape /= norm;
    m.whirl = ClassifyWhirl(model, m.shape, options, &m.forward_index);
    r.modes.push_back(std::move(m));
  }
  std::sort(r.modes.begin(), r.modes.end(), [](const DampedMode& a, const DampedMode& b) {
    return a.frequency_rad_s != b.frequency_rad_s
               ? a.frequency_rad_s < b.frequency_rad_s
               : a.natural_frequency_rad_s < b.natural_frequency_rad_s;
  });
  if (options.max_modes > 0 && static_cast<int>(r.modes.size()) > options.max_modes) {
    r.modes.resize(options.max_modes);
  }
  r.status = Status::kSuccess;
  std::ostringstream os;
  os << r.modes.size() << " damped modes at " << speed_rad_s << " rad/s";
  r.message = os.str();
  return r;
}

}  // namespace design::analysis
