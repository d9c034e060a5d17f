// Modal reduction (Eq. 2.65-2.67) of a free-free shaft (a mechanism without its bearings) with
// a reference stiffness at two bearing planes, with and without static correction modes.

#include "design/analysis/modal_reduction.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "model/beam_fixtures.h"

namespace design::analysis {
namespace {

using model::Dof;
using testing::End;
using testing::SolidSteel;
using testing::UniformBeam;

struct Case {
  model::RotorModel model;
  std::vector<ReferenceSpring> springs;
  Eigen::MatrixXd k_ref;
};

Case MakeCase() {
  model::RotorSpec spec = UniformBeam(SolidSteel(0.05), 1.2, 24, End::kFree, End::kFree, false);
  spec.constraints.push_back({{0, 0.0}, {Dof::kAxial, Dof::kTorsion}});
  Case c{model::BuildRotorModel(spec), {}, {}};
  c.k_ref = Eigen::MatrixXd::Zero(c.model.num_dofs(), c.model.num_dofs());
  for (double x : {0.2, 1.0}) {
    for (Dof d : {Dof::kLateralY, Dof::kLateralZ}) {
      ReferenceSpring s;
      s.at = {0, x};
      s.dof = d;
      s.stiffness = 1e6;
      c.springs.push_back(s);
      const Eigen::RowVectorXd b = c.model.DofRow(s.at, d);
      c.k_ref += s.stiffness * b.transpose() * b;
    }
  }
  return c;
}

constexpr double kReductionTol = 1e-8;  // projections and eigen-solves: round-off only

TEST(ModalReduction, MassNormalisedAndReproducesRetainedModes) {
  const Case c = MakeCase();
  ModalReductionOptions o;
  o.num_modes = 6;
  o.reference = c.springs;
  const ModalReductionResult r = ModalReduction(c.model, o);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  const int n = static_cast<int>(r.basis.cols());
  EXPECT_EQ(n, 6);
  EXPECT_LT((r.mass - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), kReductionTol);
  // Independent reference: the full basis problem solved directly.
  const UndampedModesResult full = UndampedModes(c.model.stiffness() + c.k_ref, c.model.mass());
  const Eigen::MatrixXd kb = r.stiffness + r.basis.transpose() * c.k_ref * r.basis;
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(kb(i, i) / std::pow(full.frequencies_rad_s(i), 2), 1.0, kReductionTol);
  }
  EXPECT_NEAR(r.highest_retained_frequency_rad_s / full.frequencies_rad_s(5), 1.0, 1e-12);
  EXPECT_NEAR(r.first_truncated_frequency_rad_s / full.frequencies_rad_s(6), 1.0, 1e-12);
  EXPECT_LT((kb - Eigen::MatrixXd(kb.diagonal().asDiagonal())).cwiseAbs().maxCoeff(),
            kReductionTol * kb.cwiseAbs().maxCoeff());
}

TEST(ModalReduction, StaticCorrectionMakesActuatorFlexibilityExact) {
  const Case c = MakeCase();
  const Eigen::MatrixXd kb_full = c.model.stiffness() + c.k_ref;
  ModalReductionOptions o;
  o.num_modes = 4;
  o.reference = c.springs;
  double err_plain = 0, err_corrected = 0;
  for (bool correct : {false, true}) {
    o.static_correction = correct;
    const ModalReductionResult r = ModalReduction(c.model, o);
    ASSERT_EQ(r.status, Status::kSuccess) << r.message;
    EXPECT_EQ(r.basis.cols(), correct ? 8 : 4);
    const int n = static_cast<int>(r.basis.cols());
    EXPECT_LT((r.mass - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), kReductionTol);
    const Eigen::MatrixXd kb = r.stiffness + r.basis.transpose() * c.k_ref * r.basis;
    for (const ReferenceSpring& s : c.springs) {
      const Eigen::VectorXd f = c.model.DofRow(s.at, s.dof).transpose();
      const Eigen::VectorXd exact = kb_full.ldlt().solve(f);
      const Eigen::VectorXd reduced = r.basis * kb.ldlt().solve(r.basis.transpose() * f);
      const double e = (reduced - exact).norm() / exact.norm();
      (correct ? err_corrected : err_plain) = std::max(correct ? err_corrected : err_plain, e);
    }
    // Ritz: the reduced frequencies bound the full ones from above; retained modes are exact.
    const UndampedModesResult full = UndampedModes(kb_full, c.model.mass());
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(r.basis_frequencies_rad_s(i) / full.frequencies_rad_s(i), 1.0, kReductionTol);
    }
    for (int i = 4; i < n; ++i) {
      EXPECT_GE(r.basis_frequencies_rad_s(i), full.frequencies_rad_s(i) * (1 - kReductionTol));
    }
  }
  EXPECT_LT(err_corrected, kReductionTol);
  EXPECT_GT(err_plain, 1e-3);  // truncation alone misses part of the static flexibility
}

TEST(ModalReduction, OptionsValidation) {
  const Case c = MakeCase();
  ModalReductionOptions o;
  o.static_correction = true;  // without reference springs
  EXPECT_THROW(ModalReduction(c.model, o), InputError);
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("static_correction"), std::string::npos);
}

// The shaft is axisymmetric with the same springs in y and z: every bending frequency is a
// y/z pair. A truncation through a pair keeps an arbitrary, rounding-chosen part of the pair's
// eigenspace, so it is refused with the two whole counts on either side; whole pairs are kept.
TEST(ModalReduction, TruncationThroughARepeatedFrequencyIsRefused) {
  const Case c = MakeCase();
  ModalReductionOptions o;
  o.reference = c.springs;
  o.num_modes = 6;
  const ModalReductionResult whole = ModalReduction(c.model, o);
  ASSERT_EQ(whole.status, Status::kSuccess) << whole.message;
  for (int k = 0; k < 6; k += 2) {  // the independent fact the check relies on: y/z pairs
    EXPECT_NEAR(whole.basis_frequencies_rad_s(k + 1), whole.basis_frequencies_rad_s(k),
                1e-9 * whole.basis_frequencies_rad_s(k));
  }
  EXPECT_GT(whole.first_truncated_frequency_rad_s,
            (1 + 1e-3) * whole.highest_retained_frequency_rad_s);
  o.num_modes = 5;
  try {
    ModalReduction(c.model, o);
    ADD_FAILURE() << "a truncation through the third pair must be refused";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("num_modes = 5"), std::string::npos) << m;
    EXPECT_NE(m.find("modes 5-6"), std::string::npos) << m;
    EXPECT_NE(m.find("Use 4 or 6 modes"), std::string::npos) << m;
  }
  // Asked to complete the group instead, 5 modes become the 6 of the whole pairs.
  o.complete_repeated_groups = true;
  const ModalReductionResult completed = ModalReduction(c.model, o);
  ASSERT_EQ(completed.status, Status::kSuccess) << completed.message;
  EXPECT_EQ(completed.basis.cols(), 6);
  EXPECT_EQ(completed.basis_frequencies_rad_s, whole.basis_frequencies_rad_s);
  o.num_modes = 4;  // no pair cut: the option changes nothing
  EXPECT_EQ(ModalReduction(c.model, o).basis.cols(), 4);
}

}  // namespace
}  // namespace design::analysis
