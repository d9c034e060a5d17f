#pragma once
// Branches of eigenvalues followed over an ordered sequence of samples (a speed grid) when no
// eigenvectors are at hand (analysis::CampbellDiagram matches FE modes by MAC instead).

#include <complex>
#include <vector>

namespace design::control {

/// At each sample the branches alive at the previous one are matched to that sample's
/// eigenvalues greedily by the relative distance |λ − λ_prev| / max(|λ_prev|, 1), smallest first
/// (ties by branch, then eigenvalue index), pairs at or beyond `max_relative_distance` refused.
/// An unmatched branch ends (NaN from then on: it is not resumed); an unmatched eigenvalue starts
/// a new branch (NaN before). Returns [branch][sample], branches in order of appearance;
/// deterministic.
std::vector<std::vector<std::complex<double>>> TrackEigenvalueBranches(
    const std::vector<std::vector<std::complex<double>>>& samples,
    double max_relative_distance = 0.5);

}  // namespace design::control
