// A user's program built against the installed toolkit.
#include <cstdio>

#include "design/material/equivalent_wall.h"
#include "design/material/reference_data.h"

int main() {
  const auto wall =
      design::material::ComputeEquivalentWall(design::material::reference::FmcLayup());
  std::printf("G* = %.4g GPa\n", wall.shear_modulus_Pa * 1e-9);
  return 0;
}
