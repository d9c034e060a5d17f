// A user's program built against the installed toolkit.
#include <Eigen/Core>
#include <cstdio>

#include "design/core/version.h"
#include "design/material/equivalent_wall.h"
#include "design/material/reference_data.h"

int main() {
  // The package passes the library's instruction set on: Eigen objects allocated here and freed
  // in the library (or the reverse) must agree on the alignment.
  if (design::EigenMaxAlignBytes() != EIGEN_MAX_ALIGN_BYTES) {
    std::printf("Eigen alignment differs: library %d, consumer %d\n", design::EigenMaxAlignBytes(),
                int(EIGEN_MAX_ALIGN_BYTES));
    return 1;
  }
  const auto wall =
      design::material::ComputeEquivalentWall(design::material::reference::FmcLayup());
  std::printf("G* = %.4g GPa\n", wall.shear_modulus_Pa * 1e-9);
  return 0;
}
