#pragma once
// Deterministic start points for multistart runs, reproducible from a seed on every platform
// (our own SplitMix64 generator, no std:: distributions whose output varies between standard
// libraries).

#include <Eigen/Dense>
#include <cstdint>

namespace design::optimize {

/// How multistart points are placed in the scaled box.
enum class StartSampling {
  kLatinHypercube,  ///< one point per stratum of every coordinate (McKay et al. 1979), seeded
  kHalton,          ///< Halton low-discrepancy sequence with a seeded Cranley–Patterson shift
};

/// `num_points` points of a Latin hypercube in [0, 1]^dim (columns are points): coordinate k of
/// point j is (π_k(j) + r_jk)/num_points with π_k a seeded random permutation and r_jk ∈ [0, 1).
Eigen::MatrixXd LatinHypercube(int num_points, int dim, std::uint64_t seed);

/// `num_points` points of the Halton sequence (bases 2, 3, 5, 7, ...; indices 1, 2, ...) shifted
/// modulo 1 by a seeded random vector (columns are points); dim ≤ 32.
Eigen::MatrixXd ShiftedHalton(int num_points, int dim, std::uint64_t seed);

/// Points of either kind.
Eigen::MatrixXd SampleUnitBox(StartSampling sampling, int num_points, int dim, std::uint64_t seed);

/// SplitMix64 (Steele, Lea, Flood 2014): the next 64-bit value of the state.
std::uint64_t SplitMix64(std::uint64_t* state);

}  // namespace design::optimize
