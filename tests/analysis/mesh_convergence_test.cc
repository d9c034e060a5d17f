// Mesh convergence helper: on a pinned-pinned Euler-Bernoulli beam the observed order is the
// element's O(h^4), the extrapolated frequencies are closer to the closed form than the finest
// mesh, and the recommended level is within the tolerance of the closed form too.

#include "design/analysis/mesh_convergence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "model/beam_fixtures.h"

namespace design::analysis {
namespace {

using testing::End;
using testing::kPi;

TEST(MeshConvergence, PinnedPinnedBeamOrderExtrapolationAndRecommendation) {
  const model::BeamSection s = testing::SolidSteel(0.05);
  const double L = 1.5;
  // Pinned-pinned ends, axial and spin fixed; both bending planes, so the modes come in
  // degenerate v / w pairs (modes 2k-1, 2k have the k-th closed-form frequency).
  model::RotorSpec plain = testing::UniformBeam(s, L, 1, End::kPinned, End::kPinned, false);
  plain.constraints.push_back({{0, 0.0}, {model::Dof::kAxial, model::Dof::kTorsion}});
  model::BuildOptions build;
  build.element.theory = model::BeamTheory::kEulerBernoulli;
  MeshConvergenceOptions o;
  o.elements_per_segment = {3, 6, 12, 24};
  o.num_modes = 6;
  o.tolerance = 1e-4;
  const MeshConvergenceResult r = MeshConvergence(plain, build, o);
  ASSERT_EQ(r.status, Status::kSuccess) << r.message;
  const double c =
      std::sqrt(s.youngs_modulus_Pa * s.area_moment_m4 / (s.density_kg_m3 * s.area_m2));
  double worst_ref = 0, worst_finest = 0;
  for (int m = 0; m < 6; ++m) {
    const int k = m / 2 + 1;  // degenerate pairs (v and w planes)
    const double exact = std::pow(k * kPi / L, 2) * c;
    EXPECT_NEAR(r.observed_order(m), 4.0, 0.15) << "mode " << m;
    worst_ref = std::max(worst_ref, std::abs(r.reference_rad_s(m) - exact) / exact);
    worst_finest = std::max(worst_finest, std::abs(r.frequencies_rad_s(3, m) - exact) / exact);
    if (r.recommended_level >= 0) {
      EXPECT_LT(std::abs(r.frequencies_rad_s(r.recommended_level, m) - exact) / exact,
                2 * o.tolerance);
    }
  }
  EXPECT_LT(worst_ref, 0.1 * worst_finest);  // extrapolation beats the finest mesh
  EXPECT_GE(r.recommended_level, 1);
  EXPECT_NE(r.BriefReport().find("recommended"), std::string::npos);
  std::printf("%s[ achieved ] extrapolated worst rel error %.3g, finest %.3g\n",
              r.BriefReport().c_str(), worst_ref, worst_finest);

  // Too few flexible modes at the coarsest level fails with a message; bad options throw.
  MeshConvergenceOptions many = o;
  many.elements_per_segment = {1, 2};
  many.num_modes = 40;
  EXPECT_EQ(MeshConvergence(plain, build, many).status, Status::kFailure);
  MeshConvergenceOptions bad = o;
  bad.elements_per_segment = {4, 2};
  EXPECT_THROW(MeshConvergence(plain, build, bad), InputError);
}

}  // namespace
}  // namespace design::analysis
