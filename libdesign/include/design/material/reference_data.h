#pragma once
// The thesis's reference material parameter sets (PARAMETERS.md), in SI, for tests, examples
// and study defaults. Values are the thesis's inputs; nothing here is a computed result.

#include "design/material/isotropic.h"
#include "design/material/layup.h"
#include "design/material/temperature.h"

namespace design::material::reference {

/// Table 5.1 FMC ply (Shan & Bakis 2003): ρ 1650 kg/m³, El 115 GPa, Et 0.275 GPa, Glt 0.250 GPa,
/// major ν12 = 0.38, ηl 0.0011, ηt 0.080, ηlt 0.085 (all at Tn = 85 °F).
OrthotropicPly FmcPly();

/// Table 5.1 ply angles [+45°/−45°/−90°/+90°], inner → outer (the thesis does not say which
/// ply is innermost; the listed order is taken inner → outer), in radians.
std::vector<double> FmcPlyAnglesRad();

/// Table 5.1 ply thickness 0.772 mm, in metres.
double FmcPlyThickness_m();

/// Table 5.1 layup: MakeLayup(FmcPly(), FmcPlyAnglesRad(), FmcPlyThickness_m()); t = 3.088 mm.
Layup FmcLayup();

/// Table 5.2 sensitivities δk = −0.0625 %/°F, δτ = −2.0e-3 %/°F, δc = +0.125 %/°F, per kelvin.
TemperatureSensitivity FmcTemperatureSensitivity();

/// Tn = 85 °F in kelvin.
double FmcNominalTemperature_K();

/// Table 4.1 AH-64 shaft aluminium: ρ 2800 kg/m³, E 75 GPa, G 27 GPa (ν = 0.389 implied),
/// loss factor not given (0).
IsotropicMaterial Ah64Aluminium();

}  // namespace design::material::reference
