#include "design/analysis/modal_reduction.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <sstream>

#include "design/core/error.h"

namespace design::analysis {

bool ModalReductionOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (num_modes < 1) return fail("num_modes must be >= 1");
  for (std::size_t k = 0; k < reference.size(); ++k) {
    if (!(reference[k].stiffness > 0)) {
      return fail("reference[" + std::to_string(k) + "].stiffness must be > 0");
    }
  }
  if (static_correction && reference.empty()) {
    return fail("static_correction needs at least one reference spring");
  }
  return true;
}

ModalReductionResult ModalReduction(const model::RotorModel& model,
                                    const ModalReductionOptions& options) {
  std::string error;
  DESIGN_THROW_UNLESS(options.IsValid(&error), "ModalReductionOptions." + error);
  ModalReductionResult r;
  const int n = model.num_dofs();
  DESIGN_THROW_UNLESS(options.num_modes <= n, "ModalReductionOptions.num_modes exceeds the DOFs");
  const Eigen::MatrixXd& M = model.mass();
  Eigen::MatrixXd Kb = model.stiffness() + model.load_stiffness();
  Eigen::MatrixXd loads(n, static_cast<Eigen::Index>(options.reference.size()));
  for (std::size_t k = 0; k < options.reference.size(); ++k) {
    const Eigen::RowVectorXd b = model.DofRow(options.reference[k].at, options.reference[k].dof);
    DESIGN_THROW_UNLESS(b.squaredNorm() > 0, "ModalReductionOptions.reference[" +
                                                 std::to_string(k) + "] names a fixed DOF");
    Kb += options.reference[k].stiffness * b.transpose() * b;
    loads.col(static_cast<Eigen::Index>(k)) = b.transpose();
  }
  UndampedModesOptions uo;
  const UndampedModesResult modes = UndampedModes(Kb, M, uo);
  if (modes.status != Status::kSuccess) {
    r.message = modes.message;
    return r;
  }
  int N = options.num_modes;
  if (N < n) {
    // A repeated natural frequency (the two bending planes of an axisymmetric shaft) has no
    // preferred basis: cutting through it keeps an arbitrary part of the eigenspace, chosen by
    // rounding, and a model that differs between builds (a 1% different modal mass at the NCV
    // joints and opposite stability verdicts were seen between SSE2 and AVX-512 builds).
    const double last = modes.frequencies_rad_s(N - 1), next = modes.frequencies_rad_s(N);
    if (next - last <= kRepeatedFrequencyTolerance * next) {
      int first = N - 1, end = N + 1;
      while (first > 0 &&
             last - modes.frequencies_rad_s(first - 1) <= kRepeatedFrequencyTolerance * last)
        --first;
      while (end < n && modes.frequencies_rad_s(end) - next <= kRepeatedFrequencyTolerance * next)
        ++end;
      if (options.complete_repeated_groups) {
        N = end;
      } else {
        std::ostringstream m;
        m.precision(6);
        m << "ModalReductionOptions.num_modes = " << N << " splits the repeated natural frequency "
          << last << " rad/s (modes " << first + 1 << "-" << end
          << "; the two planes of an axisymmetric shaft): the retained part of its eigenspace "
          << "would be arbitrary. Use " << first << " or " << end << " modes";
        throw InputError(m.str());
      }
    }
  }
  Eigen::MatrixXd basis = modes.shapes.leftCols(N);
  r.highest_retained_frequency_rad_s = modes.frequencies_rad_s(N - 1);
  r.first_truncated_frequency_rad_s = N < n ? modes.frequencies_rad_s(N) : 0.0;

  if (options.static_correction) {
    // Static responses to unit loads at the reference DOFs, M-orthogonalised against the
    // retained modes: they carry the truncated modes' static flexibility at the actuators.
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Kb);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
      r.message = "basis stiffness K + K_ref is singular: static correction modes undefined";
      return r;
    }
    Eigen::MatrixXd psi = ldlt.solve(loads);
    psi -= basis * (basis.transpose() * M * psi);
    Eigen::MatrixXd aug(n, basis.cols() + psi.cols());
    aug << basis, psi;
    // Re-diagonalise on the subspace: (A^T K A) y = w^2 (A^T M A) y.
    const Eigen::MatrixXd mr = aug.transpose() * M * aug, kr = aug.transpose() * Kb * aug;
    const UndampedModesResult sub = UndampedModes(kr, mr, uo);
    if (sub.status != Status::kSuccess) {
      r.message = "static correction modes are linearly dependent on the retained modes";
      return r;
    }
    basis = aug * sub.shapes;
    r.basis_frequencies_rad_s = sub.frequencies_rad_s;
  } else {
    r.basis_frequencies_rad_s = modes.frequencies_rad_s.head(N);
  }
  r.basis = basis;
  auto project = [&](const Eigen::MatrixXd& A) -> Eigen::MatrixXd {
    return basis.transpose() * A * basis;
  };
  r.mass = project(M);
  r.stiffness = project(model.stiffness());
  r.damping = project(model.damping());
  r.gyroscopic = project(model.gyroscopic());
  r.rotating_damping = project(model.rotating_damping());
  r.load_stiffness = project(model.load_stiffness());
  r.status = Status::kSuccess;
  std::ostringstream os;
  os << basis.cols() << " basis vectors (" << N << " modes"
     << (options.static_correction ? " + static correction" : "") << "), highest retained "
     << r.highest_retained_frequency_rad_s << " rad/s";
  r.message = os.str();
  return r;
}

}  // namespace design::analysis
