#include "design/control/siso_block.h"

#include <Eigen/LU>
#include <cmath>

#include "design/core/error.h"
#include "design/core/validation.h"

namespace design::control {
namespace {
void ThrowUnlessValid(const SisoBlock& block, const char* where) {
  std::string error;
  DESIGN_THROW_UNLESS(block.IsValid(&error), std::string(where) + ": SisoBlock: " + error);
}
}  // namespace

bool SisoBlock::IsValid(std::string* error) const {
  const Eigen::Index n = A.rows();
  if (A.cols() != n) return Fail(error, "A must be square");
  if (B.size() != n) return Fail(error, "B must have as many entries as A has rows");
  if (C.size() != n) return Fail(error, "C must have as many entries as A has rows");
  if (!A.allFinite()) return Fail(error, "A must be finite");
  if (!B.allFinite()) return Fail(error, "B must be finite");
  if (!C.allFinite()) return Fail(error, "C must be finite");
  if (!std::isfinite(D)) return Fail(error, "D must be finite");
  if (!std::isfinite(E)) return Fail(error, "E must be finite");
  return true;
}

SisoBlock StaticGain(double gain) {
  SisoBlock b;
  b.A.resize(0, 0);
  b.B.resize(0);
  b.C.resize(0);
  b.D = gain;
  return b;
}

SisoBlock Series(const SisoBlock& g1, const SisoBlock& g2) {
  ThrowUnlessValid(g1, "Series");
  ThrowUnlessValid(g2, "Series");
  DESIGN_THROW_UNLESS(g1.E == 0.0 || g2.E == 0.0,
                      "Series: at most one block of a chain may carry a derivative term E s");
  // w = C1 x1 + D1 u + E1 u̇ feeds block 2. Its state equation would see E1 u̇; the change of
  // variable x2' = x2 − B2 E1 u removes it. Its output needs ẇ = C1 (A1 x1 + B1 u) + D1 u̇ (the
  // E1 ü term vanishes because E1 E2 = 0).
  const Eigen::Index n1 = g1.A.rows();
  const Eigen::Index n2 = g2.A.rows();
  SisoBlock g;
  g.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  g.B.resize(n1 + n2);
  g.C.resize(n1 + n2);
  g.A.topLeftCorner(n1, n1) = g1.A;
  g.A.bottomLeftCorner(n2, n1) = g2.B * g1.C;
  g.A.bottomRightCorner(n2, n2) = g2.A;
  g.B.head(n1) = g1.B;
  g.B.tail(n2) = g2.A * g2.B * g1.E + g2.B * g1.D;
  g.C.head(n1) = g2.D * g1.C + g2.E * (g1.C * g1.A);
  g.C.tail(n2) = g2.C;
  const double c1b1 = n1 > 0 ? g1.C.dot(g1.B) : 0.0;
  const double c2b2 = n2 > 0 ? g2.C.dot(g2.B) : 0.0;
  g.D = c2b2 * g1.E + g2.D * g1.D + g2.E * c1b1;
  g.E = g2.D * g1.E + g2.E * g1.D;
  return g;
}

SisoBlock SeriesChain(const std::vector<SisoBlock>& blocks) {
  SisoBlock g = StaticGain(1.0);
  for (const SisoBlock& b : blocks) g = Series(g, b);
  return g;
}

std::complex<double> Evaluate(const SisoBlock& block, std::complex<double> s) {
  ThrowUnlessValid(block, "Evaluate");
  std::complex<double> value = block.D + block.E * s;
  const Eigen::Index n = block.A.rows();
  if (n == 0) return value;
  const Eigen::MatrixXcd m =
      s * Eigen::MatrixXcd::Identity(n, n) - block.A.cast<std::complex<double>>();
  const Eigen::VectorXcd z = m.partialPivLu().solve(block.B.cast<std::complex<double>>());
  value += (block.C.cast<std::complex<double>>() * z)(0);
  return value;
}

std::vector<std::complex<double>> FrequencyResponse(const SisoBlock& block,
                                                    const std::vector<double>& omega_rad_s) {
  std::vector<std::complex<double>> out;
  out.reserve(omega_rad_s.size());
  for (double w : omega_rad_s) out.push_back(Evaluate(block, std::complex<double>(0.0, w)));
  return out;
}

}  // namespace design::control
