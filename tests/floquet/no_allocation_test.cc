// The monodromy step loop must not touch the heap. This executable interposes malloc/calloc/
// realloc (glibc exports the __libc_* originals) and counts calls while a flag is set; Eigen's
// aligned allocations and operator new both end in malloc. Under AddressSanitizer it counts
// through the sanitizer's allocation hooks instead.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "design/floquet/monodromy.h"
#include "floquet/driveline_like_system.h"
#include "internal.h"  // solvers/floquet/src: the dominant subspace's block stepper

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer (DESIGN_SANITIZE) malloc is the sanitizer's: memory from __libc_malloc
// would reach its free and crash. Its allocation hooks see every malloc, calloc, realloc and
// operator new instead.
// Declared here: GCC's runtime exports it, but only clang ships <sanitizer/allocator_interface.h>.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void CountAllocation(const volatile void*, std::size_t) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
}
void IgnoreFree(const volatile void*) {}
const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(CountAllocation, IgnoreFree);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}

extern "C" {
void* malloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_realloc(p, n);
}
}
#endif

namespace design::floquet {
namespace {

long CountAllocations(const PreparedSystem& sys, Method method, int steps) {
  const ExponentialFactors factors(sys, steps, method);
  MonodromyWorkspace ws(sys);
  Eigen::MatrixXd phi(sys.num_states(), sys.num_states());
  ComputeMonodromy(sys, factors, &ws, phi);  // warm-up
  g_allocations = 0;
  g_counting = true;
  ComputeMonodromy(sys, factors, &ws, phi);
  g_counting = false;
  return g_allocations.load();
}

TEST(NoAllocation, CounterSeesAllocations) {
  // The interposition works: a fresh Eigen matrix is counted.
  g_allocations = 0;
  g_counting = true;
  Eigen::MatrixXd m(50, 50);
  g_counting = false;
  m.setZero();
  EXPECT_GE(g_allocations.load(), 1);
}

TEST(NoAllocation, MonodromyStepLoop) {
  for (int n : {46, 100}) {
    // Descriptor E(t): 1 % inertia modulation (evaluated as a Fourier series of E^-1 A) and
    // 90 % (no series converges: LU per node); constant E (explicit coefficients).
    PeriodicSystem descriptor = testing::DrivelineLikeSystem(n, 1000.0);
    PeriodicSystem strong = descriptor;
    strong.E->harmonics.front().cosine.bottomRightCorner(n / 2, n / 2) =
        0.9 * strong.E->mean.bottomRightCorner(n / 2, n / 2);
    PeriodicSystem explicit_form = descriptor;
    if (explicit_form.E) explicit_form.E->harmonics.clear();
    for (const PeriodicSystem* s : {&descriptor, &strong, &explicit_form}) {
      const PreparedSystem sys(*s);
      EXPECT_EQ(sys.descriptor_as_series(), s == &descriptor);
      for (Method m : {Method::kExponentialRK4, Method::kLawson4}) {
        EXPECT_EQ(CountAllocations(sys, m, 16), 0) << "n = " << n << " " << MethodName(m);
      }
      EXPECT_EQ(CountAllocations(sys, Method::kRungeKutta4, 16), 0) << "rk4 n = " << n;
      EXPECT_EQ(CountAllocations(sys, Method::kMagnus4, 16), 0) << "magnus4 n = " << n;
    }
  }
}

TEST(NoAllocation, LowRankBlockStepLoop) {
  // The dominant subspace's step loop on a block of 24 vectors: the NCV-shaped system (a
  // Fourier series of rank 16) and the strongly modulated descriptor (no series: W Y(t) from the
  // LU per node).
  for (int n : {46, 100}) {
    PeriodicSystem strong = testing::DrivelineLikeSystem(n, 1000.0);
    strong.E->harmonics.front().cosine.bottomRightCorner(n / 2, n / 2) =
        0.9 * strong.E->mean.bottomRightCorner(n / 2, n / 2);
    for (const PeriodicSystem& s :
         {testing::DrivelineLikeLowRankSystem(n, 1000.0, 16, 0.005), strong}) {
      const PreparedSystem sys(s);
      internal::LowRankPeriodicPart p;
      ASSERT_TRUE(internal::FactorPeriodicPart(sys, 1e-9, &p));
      const ExponentialFactors factors(sys, 16, Method::kExponentialRK4);
      internal::LowRankBlockStepper stepper(sys, p, 24);
      stepper.SetFactors(factors);
      const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, 24);
      Eigen::MatrixXd z(n, 24);
      stepper.Apply(q, z);  // warm-up
      g_allocations = 0;
      g_counting = true;
      stepper.Apply(q, z);
      g_counting = false;
      EXPECT_EQ(g_allocations.load(), 0) << "n = " << n << ", rank " << p.rank();
    }
  }
}

}  // namespace
}  // namespace design::floquet
