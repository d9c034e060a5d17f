// The FMC wall of thesis Table 5.1 through the C++ API, in a few lines: equivalent moduli,
// damping and the torsional buckling torque of the 6.667 m tube.
//
//   ./build/examples/example_laminate_api

#include <cstdio>

#include "design/material/equivalent_wall.h"
#include "design/material/reference_data.h"
#include "design/section/torsional_buckling.h"

int main() {
  using namespace design;
  const material::Layup layup = material::reference::FmcLayup();  // [+45/-45/-90/+90]
  const material::EquivalentWall wall = material::ComputeEquivalentWall(layup);

  section::TubeSection tube{0.1143, layup.Thickness()};
  section::TorsionalBucklingOptions buckling;
  buckling.length_m = 6.667;
  buckling.long_tube = section::LongTubeFormula::kLowerOfBoth;
  const auto b =
      section::TorsionalBuckling(tube, section::LaminatedWall(wall.laminate.stiffness), buckling);

  std::printf("E* = %.3f GPa, G* = %.3f GPa, xi_n = %.3e s (bending loss factor %.3e)\n",
              wall.youngs_modulus_Pa * 1e-9, wall.shear_modulus_Pa * 1e-9, wall.stiffness_damping_s,
              wall.bending.loss_factor);
  std::printf("%s\n", b.message.c_str());
  return 0;
}
