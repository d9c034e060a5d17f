#pragma once
// The laminate keys of a study file, read once for every kind that takes them: the `laminate`
// study's [ply], [layup], [damping] and [temperature] tables, and a driveline's
// `[[driveline.laminates]]` entries (design/study/driveline_input.h), which carry the same keys:
//
//   [[driveline.laminates]]
//   name = "FMC [45/-45/-90/90]"
//   angles_deg = [45, -45, -90, 90]      # inner to outer
//   ply_thickness_mm = 0.772
//   damping_reference_frequency_Hz = 10  # xi_n = eta_bending / (2 pi f); default 10
//   deformation = "membrane"             # or "free_curvature"; default membrane (App. F)
//   ply = { density_kg_m3 = 1650, longitudinal_modulus_GPa = 115, ... }   # keys of ReadPly
//   temperature = { nominal_temperature_degF = 85,
//                   bending_stiffness_sensitivity_percent_per_degF = -0.0625, ... }

#include "design/material/equivalent_wall.h"
#include "design/material/layup.h"
#include "design/material/orthotropic_ply.h"
#include "design/material/shaft_material.h"
#include "design/material/temperature.h"
#include "design/study/input.h"

namespace design::study {

/// Reads a ply table: density_kg_m3, longitudinal_modulus_GPa, transverse_modulus_GPa,
/// shear_modulus_GPa, major_poisson_ratio, and the loss factors longitudinal_loss_factor,
/// transverse_loss_factor, shear_loss_factor (default 0).
material::OrthotropicPly ReadPly(const Table& ply);

/// Reads `angles_deg` (inner to outer, within ±90°) and `ply_thickness_mm` of `table` into a
/// layup of `ply`.
material::Layup ReadLayup(const Table& table, const material::OrthotropicPly& ply);

/// The linear temperature law of Eq. 5.3 as a study file gives it.
struct TemperatureLaw {
  material::TemperatureSensitivity sensitivity{};  ///< δk, δτ, δc [1/K]
  double nominal_temperature_K{302.594444444444};  ///< Tn [K] (default 85 °F)
};

/// Reads nominal_temperature_degF and the three *_sensitivity_percent_per_degF keys (each
/// default 0, within ±10 %/°F).
TemperatureLaw ReadTemperatureLaw(const Table& temperature);

/// Reads one `[[driveline.laminates]]` entry (see the file comment).
material::ShaftMaterial ReadLaminateMaterial(const Table& laminate);

}  // namespace design::study
