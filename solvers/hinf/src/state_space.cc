#include "design/hinf/state_space.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "design/core/error.h"

namespace design::hinf {
namespace {

std::string Shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

}  // namespace

bool StateSpace::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  const Eigen::Index n = A.rows();
  if (A.cols() != n) return fail("A must be square (is " + Shape(A) + ")");
  if (B.rows() != n)
    return fail("B must have " + std::to_string(n) + " rows (is " + Shape(B) + ")");
  if (C.cols() != n) {
    return fail("C must have " + std::to_string(n) + " columns (is " + Shape(C) + ")");
  }
  if (D.rows() != C.rows() || D.cols() != B.cols()) {
    return fail("D must be " + std::to_string(C.rows()) + "x" + std::to_string(B.cols()) +
                " (rows of C x columns of B; is " + Shape(D) + ")");
  }
  const char* names[] = {"A", "B", "C", "D"};
  const Eigen::MatrixXd* mats[] = {&A, &B, &C, &D};
  for (int i = 0; i < 4; ++i) {
    if (!mats[i]->allFinite()) return fail(std::string(names[i]) + " has a non-finite entry");
  }
  return true;
}

bool GeneralizedPlant::IsValid(std::string* error) const {
  if (!system.IsValid(error)) return false;
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (num_controls < 1 || num_controls >= system.num_inputs()) {
    return fail("num_controls must be in [1, " + std::to_string(system.num_inputs() - 1) +
                "] (the inputs are [w; u] with w not empty; is " + std::to_string(num_controls) +
                ")");
  }
  if (num_measurements < 1 || num_measurements >= system.num_outputs()) {
    return fail("num_measurements must be in [1, " + std::to_string(system.num_outputs() - 1) +
                "] (the outputs are [z; y] with z not empty; is " +
                std::to_string(num_measurements) + ")");
  }
  if (system.num_states() < 1) return fail("the plant needs at least one state");
  return true;
}

GeneralizedPlant MakeGeneralizedPlant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B1,
                                      const Eigen::MatrixXd& B2, const Eigen::MatrixXd& C1,
                                      const Eigen::MatrixXd& C2, const Eigen::MatrixXd& D11,
                                      const Eigen::MatrixXd& D12, const Eigen::MatrixXd& D21,
                                      const Eigen::MatrixXd& D22) {
  auto shape_is = [](const Eigen::MatrixXd& m, Eigen::Index r, Eigen::Index c, const char* name) {
    DESIGN_THROW_UNLESS(m.rows() == r && m.cols() == c,
                        std::string(name) + " must be " + std::to_string(r) + "x" +
                            std::to_string(c) + " (is " + Shape(m) + ")");
  };
  const Eigen::Index n = A.rows(), m1 = B1.cols(), m2 = B2.cols(), p1 = C1.rows(), p2 = C2.rows();
  shape_is(A, n, n, "A");
  shape_is(B1, n, m1, "B1");
  shape_is(B2, n, m2, "B2");
  shape_is(C1, p1, n, "C1");
  shape_is(C2, p2, n, "C2");
  shape_is(D11, p1, m1, "D11");
  shape_is(D12, p1, m2, "D12");
  shape_is(D21, p2, m1, "D21");
  shape_is(D22, p2, m2, "D22");
  GeneralizedPlant p;
  p.system.A = A;
  p.system.B.resize(n, m1 + m2);
  p.system.B << B1, B2;
  p.system.C.resize(p1 + p2, n);
  p.system.C << C1, C2;
  p.system.D.resize(p1 + p2, m1 + m2);
  p.system.D << D11, D12, D21, D22;
  p.num_controls = static_cast<int>(m2);
  p.num_measurements = static_cast<int>(p2);
  return p;
}

StateSpace LowerLft(const GeneralizedPlant& plant, const StateSpace& k) {
  std::string error;
  DESIGN_THROW_UNLESS(plant.IsValid(&error), "LowerLft: plant: " + error);
  DESIGN_THROW_UNLESS(k.IsValid(&error), "LowerLft: controller: " + error);
  const int m2 = plant.num_controls, p2 = plant.num_measurements;
  DESIGN_THROW_UNLESS(k.num_inputs() == p2 && k.num_outputs() == m2,
                      "LowerLft: the controller must have " + std::to_string(p2) +
                          " inputs (measurements) and " + std::to_string(m2) +
                          " outputs (controls)");
  const Eigen::MatrixXd B1 = plant.B1(), B2 = plant.B2(), C1 = plant.C1(), C2 = plant.C2(),
                        D11 = plant.D11(), D12 = plant.D12(), D21 = plant.D21(), D22 = plant.D22();
  // u = Ck xk + Dk y, y = C2 x + D21 w + D22 u  =>  y = Z (C2 x + D22 Ck xk + D21 w),
  // Z = (I − D22 Dk)⁻¹; u = Ck xk + Dk y.
  const Eigen::MatrixXd I_p2 = Eigen::MatrixXd::Identity(p2, p2);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(I_p2 - D22 * k.D);
  const double rc = lu.rcond();
  DESIGN_THROW_UNLESS(rc > 1e-13, "LowerLft: I - D22 Dk is singular: the loop is ill-posed");
  const Eigen::MatrixXd Z = lu.inverse();
  const int n = plant.system.num_states(), nk = k.num_states();
  // y = Yx x + Yk xk + Yw w ;  u = Ux x + Uk xk + Uw w
  const Eigen::MatrixXd Yx = Z * C2, Yk = Z * D22 * k.C, Yw = Z * D21;
  const Eigen::MatrixXd Ux = k.D * Yx, Uk = k.C + k.D * Yk, Uw = k.D * Yw;
  StateSpace cl;
  cl.A.resize(n + nk, n + nk);
  cl.A << plant.system.A + B2 * Ux, B2 * Uk, k.B * Yx, k.A + k.B * Yk;
  cl.B.resize(n + nk, B1.cols());
  cl.B << B1 + B2 * Uw, k.B * Yw;
  cl.C.resize(C1.rows(), n + nk);
  cl.C << C1 + D12 * Ux, D12 * Uk;
  cl.D = D11 + D12 * Uw;
  return cl;
}

double SpectralAbscissa(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return -std::numeric_limits<double>::infinity();
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  return es.eigenvalues().real().maxCoeff();
}

Eigen::MatrixXcd FrequencyResponse(const StateSpace& s, double omega) {
  const Eigen::Index n = s.A.rows();
  Eigen::MatrixXcd M = -s.A.cast<std::complex<double>>();
  M.diagonal().array() += std::complex<double>(0.0, omega);
  Eigen::MatrixXcd g = s.D.cast<std::complex<double>>();
  if (n > 0)
    g +=
        s.C.cast<std::complex<double>>() * M.partialPivLu().solve(s.B.cast<std::complex<double>>());
  return g;
}

Eigen::MatrixXd SingularValuesOverFrequency(const StateSpace& s, const std::vector<double>& w) {
  const Eigen::Index k = std::min(s.D.rows(), s.D.cols());
  Eigen::MatrixXd out(static_cast<Eigen::Index>(w.size()), k);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(FrequencyResponse(s, w[i]));
    out.row(static_cast<Eigen::Index>(i)) = svd.singularValues().transpose();
  }
  return out;
}

}  // namespace design::hinf
