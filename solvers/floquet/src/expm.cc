#include "design/floquet/expm.h"

#include <algorithm>
#include <cmath>

#include "design/core/error.h"

namespace design::floquet {

namespace {

// Largest absolute column sum, written as a loop so that it never builds a temporary.
double OneNorm(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  double norm = 0.0;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    double s = 0.0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) s += std::abs(a(i, j));
    norm = std::max(norm, s);
  }
  return norm;
}

// Parlett-Reinsch balancing with radix 2 (LAPACK dgebal, job 'S'): scales in place to
// D^-1 A D and returns D in `d`. Powers of two make the similarity exact in floating point.
void Balance(Eigen::MatrixXd& a, Eigen::VectorXd& d) {
  const Eigen::Index n = a.rows();
  d.setOnes();
  constexpr double kRadix = 2.0;
  bool converged = false;
  for (int sweep = 0; sweep < 50 && !converged; ++sweep) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(a(j, i));
        r += std::abs(a(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      const double total = c + r;
      double f = 1.0;
      while (c < r / kRadix) {
        c *= kRadix;
        r /= kRadix;
        f *= kRadix;
      }
      while (c >= r * kRadix) {
        c /= kRadix;
        r *= kRadix;
        f /= kRadix;
      }
      if (c + r < 0.95 * total) {
        converged = false;
        d(i) *= f;
        a.row(i) /= f;
        a.col(i) *= f;
      }
    }
  }
}

constexpr double kTheta[5] = {1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1,
                              2.097847961257068e0, 5.371920351148152e0};
constexpr int kDegree[5] = {3, 5, 7, 9, 13};
constexpr double kB3[] = {120.0, 60.0, 12.0, 1.0};
constexpr double kB5[] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
constexpr double kB7[] = {17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0};
constexpr double kB9[] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                          2162160.0,     110880.0,     3960.0,       90.0,        1.0};
constexpr double kB13[] = {64764752532480000.0,
                           32382376266240000.0,
                           7771770303897600.0,
                           1187353796428800.0,
                           129060195264000.0,
                           10559470521600.0,
                           670442572800.0,
                           33522128640.0,
                           1323241920.0,
                           40840800.0,
                           960960.0,
                           16380.0,
                           182.0,
                           1.0};

}  // namespace

Eigen::VectorXd BalancingScale(const Eigen::MatrixXd& a) {
  Eigen::MatrixXd b = a;
  Eigen::VectorXd d(a.rows());
  Balance(b, d);
  return d;
}

ExpmWorkspace::ExpmWorkspace(int n) { Resize(n); }

void ExpmWorkspace::Resize(int n) {
  DESIGN_THROW_UNLESS(n >= 0, "ExpmWorkspace: size must be >= 0");
  if (n == size() && lu_.rows() == n) return;
  for (Eigen::MatrixXd* m : {&a_, &a2_, &a4_, &a6_, &u_, &v_, &tmp_}) m->resize(n, n);
  scale_.resize(n);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
}

ExpmInfo Expm(const Eigen::Ref<const Eigen::MatrixXd>& a, ExpmWorkspace* ws_ptr,
              Eigen::Ref<Eigen::MatrixXd> out) {
  DESIGN_DEMAND(ws_ptr != nullptr);
  ExpmWorkspace& ws = *ws_ptr;
  const int n = ws_ptr->size();
  DESIGN_THROW_UNLESS(a.rows() == n && a.cols() == n && out.rows() == n && out.cols() == n,
                      "Expm: matrix size differs from the workspace size");
  ExpmInfo info;
  if (n == 0) return info;
  Eigen::MatrixXd& b = ws.a_;
  b = a;
  Balance(b, ws.scale_);
  const double norm = OneNorm(b);

  auto& a2 = ws.a2_;
  auto& u = ws.u_;
  auto& v = ws.v_;
  auto& tmp = ws.tmp_;
  a2.noalias() = b * b;
  int which = -1;
  for (int k = 0; k < 4; ++k) {
    if (norm <= kTheta[k]) {
      which = k;
      break;
    }
  }
  if (which >= 0) {
    // Low-degree approximant: U = A sum_{odd} b_j A^{j-1}, V = sum_{even} b_j A^j.
    const double* c = which == 0 ? kB3 : which == 1 ? kB5 : which == 2 ? kB7 : kB9;
    const int m = kDegree[which];
    // Horner in A^2 for the odd and even parts.
    tmp.setZero();
    tmp.diagonal().setConstant(c[m]);
    v.setZero();
    v.diagonal().setConstant(c[m - 1]);
    for (int j = m - 2; j >= 1; j -= 2) {
      // tmp <- tmp*A2 + c[j] I ; v <- v*A2 + c[j-1] I
      ws.a4_.noalias() = tmp * a2;
      tmp = ws.a4_;
      tmp.diagonal().array() += c[j];
      ws.a4_.noalias() = v * a2;
      v = ws.a4_;
      v.diagonal().array() += c[j - 1];
    }
    u.noalias() = b * tmp;
    info.pade_degree = m;
  } else {
    // Degree 13 with scaling: s = ceil(log2(||A||_1 / theta_13)).
    int s = static_cast<int>(std::ceil(std::log2(norm / kTheta[4])));
    s = std::max(s, 0);
    if (s > 0) {
      const double f = std::ldexp(1.0, -s);
      b *= f;
      a2 *= f * f;
    }
    info.squarings = s;
    info.pade_degree = 13;
    auto& a4 = ws.a4_;
    auto& a6 = ws.a6_;
    a4.noalias() = a2 * a2;
    a6.noalias() = a4 * a2;
    const double* c = kB13;
    tmp = c[13] * a6 + c[11] * a4 + c[9] * a2;
    u.noalias() = a6 * tmp;
    u += c[7] * a6 + c[5] * a4 + c[3] * a2;
    u.diagonal().array() += c[1];
    tmp.noalias() = b * u;
    u = tmp;
    tmp = c[12] * a6 + c[10] * a4 + c[8] * a2;
    v.noalias() = a6 * tmp;
    v += c[6] * a6 + c[4] * a4 + c[2] * a2;
    v.diagonal().array() += c[0];
  }
  // r = (V - U)^-1 (V + U)
  tmp = v - u;
  ws.lu_.compute(tmp);
  tmp = v + u;
  out.noalias() = ws.lu_.solve(tmp);
  for (int k = 0; k < info.squarings; ++k) {
    tmp.noalias() = out * out;
    out = tmp;
  }
  // Undo the balancing: exp(A) = D exp(D^-1 A D) D^-1.
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) out(i, j) *= ws.scale_(i) / ws.scale_(j);
  }
  return info;
}

PhiFunctions ComputePhiFunctions(const Eigen::MatrixXd& z) {
  DESIGN_THROW_UNLESS(z.rows() == z.cols(), "ComputePhiFunctions: matrix must be square");
  const Eigen::Index n = z.rows();
  Eigen::MatrixXd y = z;
  Eigen::VectorXd d(n);
  Balance(y, d);
  const double norm = OneNorm(y);
  int s = norm > 0.5 ? static_cast<int>(std::ceil(std::log2(norm / 0.5))) : 0;
  y *= std::ldexp(1.0, -s);

  // phi_3(Y) = sum_{j=0}^{16} Y^j / (j+3)!, Horner from the top.
  constexpr int kTerms = 16;
  double inv_fact[kTerms + 4];
  inv_fact[0] = 1.0;
  for (int k = 1; k < kTerms + 4; ++k) inv_fact[k] = inv_fact[k - 1] / k;
  PhiFunctions phi;
  Eigen::MatrixXd t = Eigen::MatrixXd::Identity(n, n) * inv_fact[kTerms + 3];
  Eigen::MatrixXd w(n, n);
  for (int j = kTerms - 1; j >= 0; --j) {
    w.noalias() = y * t;
    t = w;
    t.diagonal().array() += inv_fact[j + 3];
  }
  phi.phi[3] = t;
  for (int k = 2; k >= 0; --k) {
    phi.phi[k].noalias() = y * phi.phi[k + 1];
    phi.phi[k].diagonal().array() += inv_fact[k];
  }
  for (int i = 0; i < s; ++i) phi = DoublePhiFunctions(phi);
  for (auto& m : phi.phi) {
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < n; ++i) m(i, j) *= d(i) / d(j);
    }
  }
  return phi;
}

PhiFunctions DoublePhiFunctions(const PhiFunctions& h) {
  PhiFunctions out;
  const Eigen::MatrixXd& e = h.phi[0];
  out.phi[0].noalias() = e * e;
  out.phi[1].noalias() = e * h.phi[1];
  out.phi[1] = 0.5 * (out.phi[1] + h.phi[1]);
  out.phi[2].noalias() = e * h.phi[2];
  out.phi[2] = 0.25 * (out.phi[2] + h.phi[2] + h.phi[1]);
  out.phi[3].noalias() = e * h.phi[3];
  out.phi[3] = 0.125 * (out.phi[3] + h.phi[3] + h.phi[2] + 0.5 * h.phi[1]);
  return out;
}

}  // namespace design::floquet
