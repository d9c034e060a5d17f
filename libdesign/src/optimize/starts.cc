#include "design/optimize/starts.h"

#include <numeric>
#include <vector>

#include "design/core/error.h"

namespace design::optimize {
namespace {

// A uniform double in [0, 1) from the top 53 bits.
double Uniform(std::uint64_t* state) {
  return static_cast<double>(SplitMix64(state) >> 11) * 0x1.0p-53;
}

// A uniform integer in [0, n) (modulo bias < n/2^64, irrelevant for start points).
std::size_t Below(std::uint64_t* state, std::size_t n) {
  return static_cast<std::size_t>(SplitMix64(state) % static_cast<std::uint64_t>(n));
}

double RadicalInverse(std::uint64_t index, int base) {
  double result = 0.0;
  double f = 1.0 / base;
  while (index > 0) {
    result += f * static_cast<double>(index % static_cast<std::uint64_t>(base));
    index /= static_cast<std::uint64_t>(base);
    f /= base;
  }
  return result;
}

constexpr int kPrimes[32] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29,  31,  37,  41,  43,  47,  53,
                             59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};

}  // namespace

std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Eigen::MatrixXd LatinHypercube(int num_points, int dim, std::uint64_t seed) {
  DESIGN_THROW_UNLESS(num_points >= 0 && dim >= 1, "LatinHypercube: num_points >= 0, dim >= 1");
  Eigen::MatrixXd points(dim, num_points);
  std::uint64_t state = seed;
  std::vector<std::size_t> perm(static_cast<std::size_t>(num_points));
  for (int k = 0; k < dim; ++k) {
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    for (std::size_t i = perm.size(); i > 1; --i) std::swap(perm[i - 1], perm[Below(&state, i)]);
    for (int j = 0; j < num_points; ++j) {
      points(k, j) =
          (static_cast<double>(perm[static_cast<std::size_t>(j)]) + Uniform(&state)) / num_points;
    }
  }
  return points;
}

Eigen::MatrixXd ShiftedHalton(int num_points, int dim, std::uint64_t seed) {
  DESIGN_THROW_UNLESS(num_points >= 0 && dim >= 1 && dim <= 32,
                      "ShiftedHalton: num_points >= 0 and 1 <= dim <= 32");
  std::uint64_t state = seed;
  Eigen::VectorXd shift(dim);
  for (int k = 0; k < dim; ++k) shift[k] = Uniform(&state);
  Eigen::MatrixXd points(dim, num_points);
  for (int j = 0; j < num_points; ++j) {
    for (int k = 0; k < dim; ++k) {
      double u = RadicalInverse(static_cast<std::uint64_t>(j) + 1, kPrimes[k]) + shift[k];
      points(k, j) = u >= 1.0 ? u - 1.0 : u;
    }
  }
  return points;
}

Eigen::MatrixXd SampleUnitBox(StartSampling sampling, int num_points, int dim, std::uint64_t seed) {
  return sampling == StartSampling::kHalton ? ShiftedHalton(num_points, dim, seed)
                                            : LatinHypercube(num_points, dim, seed);
}

}  // namespace design::optimize
