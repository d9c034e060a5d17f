// A textbook CLT example with published numbers: A. K. Kaw, Mechanics of Composite Materials,
// 2nd ed. (CRC, 2006), Examples 2.6 and 2.7: a T300/5208 graphite/epoxy ply (E1 = 181 GPa,
// E2 = 10.3 GPa, G12 = 7.17 GPa, nu12 = 0.28). The book prints the reduced stiffness
// Q11 = 181.8, Q12 = 2.897, Q22 = 10.35, Q66 = 7.17 GPa and, for the ply at 60 degrees,
// Qbar = [23.65 32.46 20.05; 32.46 109.4 54.19; 20.05 54.19 36.74] GPa (printed to 4 digits).

#include <gtest/gtest.h>

#include <cmath>

#include "design/material/lamination.h"

namespace design::material {
namespace {

OrthotropicPly KawT300_5208() {
  OrthotropicPly p;
  p.density_kg_m3 = 1600;  // not used by the example
  p.longitudinal_modulus_Pa = 181e9;
  p.transverse_modulus_Pa = 10.3e9;
  p.in_plane_shear_modulus_Pa = 7.17e9;
  p.major_poisson_ratio = 0.28;
  return p;
}

// Half a unit of the last printed digit: the book rounds to 4 significant figures.
double PrintedTolerance(double printed, double last_digit) {
  return 0.5 * last_digit + 1e-9 * std::abs(printed);
}

TEST(PublishedClt, KawExample26ReducedStiffness) {
  const Eigen::Matrix3d Q = ReducedStiffness(KawT300_5208()) / 1e9;
  EXPECT_NEAR(Q(0, 0), 181.8, PrintedTolerance(181.8, 0.1));
  EXPECT_NEAR(Q(0, 1), 2.897, PrintedTolerance(2.897, 0.001));
  EXPECT_NEAR(Q(1, 1), 10.35, PrintedTolerance(10.35, 0.01));
  EXPECT_NEAR(Q(2, 2), 7.17, PrintedTolerance(7.17, 0.01));
  EXPECT_EQ(Q(0, 2), 0.0);
  EXPECT_EQ(Q(1, 2), 0.0);
}

TEST(PublishedClt, KawExample27TransformedStiffnessAt60Degrees) {
  const Eigen::Matrix3d Qb = TransformedReducedStiffness(KawT300_5208(), 60.0 * M_PI / 180.0) / 1e9;
  // The book's sign convention for the angle (from the fibre-free x axis towards y) is the one
  // of design/material/layup.h, so Qbar16 and Qbar26 are positive at +60 degrees.
  struct Entry {
    int r, c;
    double printed, last_digit;
  };
  const Entry entries[] = {{0, 0, 23.65, 0.01}, {0, 1, 32.46, 0.01}, {1, 1, 109.4, 0.1},
                           {0, 2, 20.05, 0.01}, {1, 2, 54.19, 0.01}, {2, 2, 36.74, 0.01}};
  for (const auto& e : entries) {
    EXPECT_NEAR(Qb(e.r, e.c), e.printed, PrintedTolerance(e.printed, e.last_digit))
        << "Qbar(" << e.r + 1 << "," << e.c + 1 << ")";
    EXPECT_DOUBLE_EQ(Qb(e.r, e.c), Qb(e.c, e.r));
  }
}

}  // namespace
}  // namespace design::material
