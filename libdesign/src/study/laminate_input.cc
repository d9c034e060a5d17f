#include "design/study/laminate_input.h"

namespace design::study {

material::OrthotropicPly ReadPly(const Table& ply) {
  material::OrthotropicPly m;
  m.density_kg_m3 = ply.Quantity("density_kg_m3", unit::kDensity, Range::Positive());
  m.longitudinal_modulus_Pa =
      ply.Quantity("longitudinal_modulus_GPa", unit::kGigapascal, Range::Positive());
  m.transverse_modulus_Pa =
      ply.Quantity("transverse_modulus_GPa", unit::kGigapascal, Range::Positive());
  m.in_plane_shear_modulus_Pa =
      ply.Quantity("shear_modulus_GPa", unit::kGigapascal, Range::Positive());
  m.major_poisson_ratio = ply.Number("major_poisson_ratio", Range::Closed(-1, 10));
  m.longitudinal_loss_factor = ply.Number("longitudinal_loss_factor", Range::Closed(0, 2), 0);
  m.transverse_loss_factor = ply.Number("transverse_loss_factor", Range::Closed(0, 2), 0);
  m.shear_loss_factor = ply.Number("shear_loss_factor", Range::Closed(0, 2), 0);
  std::string error;
  if (!m.IsValid(&error)) ply.Fail("major_poisson_ratio", error);
  return m;
}

material::Layup ReadLayup(const Table& table, const material::OrthotropicPly& ply) {
  const std::vector<double> angles =
      table.Quantities("angles_deg", unit::kDegree, Range::Closed(-90, 90), 1, 1000);
  const double t_ply =
      table.Quantity("ply_thickness_mm", unit::kMillimetre, Range::Closed(1e-3, 100));
  material::Layup layup = material::MakeLayup(ply, angles, t_ply);
  std::string error;
  if (!layup.IsValid(&error)) table.Fail("angles_deg", error);
  return layup;
}

TemperatureLaw ReadTemperatureLaw(const Table& t) {
  TemperatureLaw law;
  law.nominal_temperature_K =
      t.AbsoluteTemperature("nominal_temperature_degF", Range::Closed(-400, 1000));
  const Range sens = Range::Closed(-10, 10);
  law.sensitivity.bending_stiffness_per_K =
      t.Quantity("bending_stiffness_sensitivity_percent_per_degF", unit::kPercentPerDegF, sens, 0);
  law.sensitivity.torsion_stiffness_per_K =
      t.Quantity("torsion_stiffness_sensitivity_percent_per_degF", unit::kPercentPerDegF, sens, 0);
  law.sensitivity.damping_per_K =
      t.Quantity("damping_sensitivity_percent_per_degF", unit::kPercentPerDegF, sens, 0);
  return law;
}

// [1 mHz, 1 MHz]: the stiffness damping xi = eta / (2 pi f) of the wall stays finite (1e-320 Hz
// made it inf, refused only by the material's own check, with no line).
namespace {
const Range kDampingReferenceFrequencyHz = Range::Closed(1e-3, 1e6);
}  // namespace

material::ShaftMaterial ReadLaminateMaterial(const Table& t) {
  material::ShaftMaterial m;
  m.name = t.String("name");
  const Table ply = t.Subtable("ply");
  m.layup = ReadLayup(t, ReadPly(ply));
  // The plies' strain allowables (the thesis gives none: the defaults are stated assumptions,
  // material::PlyStrainAllowables).
  const material::PlyStrainAllowables def;
  material::PlyStrainAllowables& a = m.ply_strain_allowables;
  const Range strain = Range::Closed(1e-4, 100);  // percent
  a.fibre_tension = ply.Quantity("fibre_tension_strain_allowable_percent", unit::kPercent, strain,
                                 def.fibre_tension * 100);
  a.fibre_compression = ply.Quantity("fibre_compression_strain_allowable_percent", unit::kPercent,
                                     strain, def.fibre_compression * 100);
  a.transverse_tension = ply.Quantity("transverse_tension_strain_allowable_percent", unit::kPercent,
                                      strain, def.transverse_tension * 100);
  a.transverse_compression = ply.Quantity("transverse_compression_strain_allowable_percent",
                                          unit::kPercent, strain, def.transverse_compression * 100);
  a.in_plane_shear = ply.Quantity("shear_strain_allowable_percent", unit::kPercent, strain,
                                  def.in_plane_shear * 100);
  m.wall_options.damping_reference_frequency_Hz = t.Quantity(
      "damping_reference_frequency_Hz", unit::kHertz, kDampingReferenceFrequencyHz, 10.0);
  m.wall_options.deformation =
      t.Choice("deformation", {"membrane", "free_curvature"}, "membrane") == "free_curvature"
          ? material::WallDeformation::kFreeCurvature
          : material::WallDeformation::kMembrane;
  if (const auto temperature = t.OptionalSubtable("temperature")) {
    const TemperatureLaw law = ReadTemperatureLaw(*temperature);
    m.sensitivity = law.sensitivity;
    m.nominal_temperature_K = law.nominal_temperature_K;
  }
  std::string error;
  if (!m.IsValid(&error)) t.Fail("angles_deg", error);
  return m;
}

}  // namespace design::study
