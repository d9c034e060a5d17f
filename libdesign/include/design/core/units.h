#pragma once
// Unit conversions. The library is SI throughout; these are used only at the edge
// (study files, reports). Every key of a study file names its unit, e.g. `speed_rpm`.

#include <string>

namespace design::units {

inline constexpr double kPi = 3.14159265358979323846;

inline constexpr double kRpmToRadPerS = 2.0 * kPi / 60.0;  ///< 1 rev/min in rad/s
inline constexpr double kHzToRadPerS = 2.0 * kPi;          ///< 1 Hz in rad/s
inline constexpr double kDegToRad = kPi / 180.0;           ///< 1 degree in rad
inline constexpr double kMicrometre = 1e-6;                ///< 1 µm in m
inline constexpr double kMillimetre = 1e-3;                ///< 1 mm in m
inline constexpr double kGigapascal = 1e9;                 ///< 1 GPa in Pa
/// A temperature *deviation* of 1 °F in kelvin (no offset: deviations are differences).
inline constexpr double kDegFDeviationToKelvin = 5.0 / 9.0;

/// Absolute °F to K (for absolute temperatures only, e.g. a nominal temperature).
constexpr double FahrenheitToKelvin(double degF) { return (degF - 32.0) * 5.0 / 9.0 + 273.15; }
/// Absolute K to °F.
constexpr double KelvinToFahrenheit(double K) { return (K - 273.15) * 9.0 / 5.0 + 32.0; }

/// A sensitivity given "per °F" expressed "per K" (a relative change per degree of deviation).
constexpr double PerDegFToPerKelvin(double per_degF) { return per_degF / kDegFDeviationToKelvin; }

}  // namespace design::units
