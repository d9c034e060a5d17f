#pragma once
// The helpers of the IsValid(std::string* error) convention of Options structs (after Ceres):
// a check names the bad field in `error` and returns false,
//
//   if (!Positive(gap_m)) return Fail(error, "gap_m must be positive");

#include <cmath>
#include <string>

namespace design {

/// Writes `message` to `error` (when not null) and returns false.
inline bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

/// Finite and > 0.
inline bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

/// Finite and ≥ 0.
inline bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace design
