#include "design/study/driveline_input.h"

#include <cmath>

#include "design/core/units.h"
#include "design/section/tube.h"
#include "design/study/laminate_input.h"

namespace design::study {

namespace {

const std::vector<std::string> kDofNames = {"axial",   "lateral_y",  "lateral_z",
                                            "torsion", "rotation_y", "rotation_z"};

model::Dof DofFromName(const std::string& name) {
  for (std::size_t i = 0; i < kDofNames.size(); ++i) {
    if (kDofNames[i] == name) return model::kAllDofs[i];
  }
  return model::Dof::kAxial;  // unreachable: names are validated by Choice
}

// An isotropic `[[driveline.materials]]` entry.
material::ShaftMaterial ReadIsotropicMaterial(const Table& t) {
  material::ShaftMaterial m;
  m.name = t.String("name");
  m.density_kg_m3 = t.Quantity("density_kg_m3", unit::kDensity, Range::NonNegative());
  m.youngs_modulus_Pa = t.Quantity("youngs_modulus_GPa", unit::kGigapascal, Range::Positive());
  m.shear_modulus_Pa = t.Quantity("shear_modulus_GPa", unit::kGigapascal, Range::Positive());
  const double nu = m.youngs_modulus_Pa / (2 * m.shear_modulus_Pa) - 1;
  if (!(nu > -1 && nu < 0.5)) {
    t.Fail("shear_modulus_GPa",
           "E/(2G) - 1 = " + std::to_string(nu) + " is not a Poisson ratio in (-1, 0.5)");
  }
  const bool has_xi = t.Has("stiffness_damping_s");
  const bool has_eta = t.Has("loss_factor");
  if (has_xi && has_eta) t.Fail("loss_factor", "give stiffness_damping_s or loss_factor, not both");
  if (has_xi) {
    m.stiffness_damping_s = t.Quantity("stiffness_damping_s", unit::kSecond, Range::NonNegative());
  }
  if (has_eta) {
    const double eta = t.Number("loss_factor", Range::Closed(0, 2));
    // [1 mHz, 1 MHz]: xi = eta / (2 pi f) stays finite (1e-320 Hz made it inf, refused only by
    // the material's own check, with no line).
    const double f = t.Quantity("loss_frequency_Hz", unit::kHertz, Range::Closed(1e-3, 1e6));
    m.stiffness_damping_s = eta / (2 * units::kPi * f);  // C = xi K matches eta at 2 pi f
  }
  return m;
}

Eigen::Matrix2d ReadMatrix2(const Table& t, const std::string& stem, const Unit& u) {
  Eigen::Matrix2d k = Eigen::Matrix2d::Zero();
  const std::string iso = stem + "_" + u.suffix;
  if (t.Has(iso)) {
    const double v = t.Quantity(iso, u, Range::NonNegative());
    k(0, 0) = k(1, 1) = v;
    for (const char* c : {"yy", "zz", "yz", "zy"}) {
      if (t.Has(stem + "_" + c + "_" + u.suffix)) {
        t.Fail(stem + "_" + c + "_" + u.suffix, "give either " + iso + " or the four components");
      }
    }
    return k;
  }
  k(0, 0) = t.Quantity(stem + "_yy_" + u.suffix, u, Range::Any(), 0);
  k(1, 1) = t.Quantity(stem + "_zz_" + u.suffix, u, Range::Any(), 0);
  k(0, 1) = t.Quantity(stem + "_yz_" + u.suffix, u, Range::Any(), 0);
  k(1, 0) = t.Quantity(stem + "_zy_" + u.suffix, u, Range::Any(), 0);
  return k;
}

}  // namespace

int DrivelineInput::SegmentIndex(const std::string& name) const {
  for (std::size_t i = 0; i < segment_names.size(); ++i) {
    if (segment_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

model::Dof ReadDof(const Table& table, std::string_view key) {
  return DofFromName(table.Choice(key, kDofNames));
}

model::Station ReadStation(const Table& t, const DrivelineInput& d) {
  const std::string name = t.Choice("segment", d.segment_names);
  const int s = d.SegmentIndex(name);
  const auto& seg = d.spec.segments[static_cast<std::size_t>(s)];
  const double x =
      t.Quantity("x_m", unit::kMetre, Range::Closed(seg.start_m, seg.start_m + seg.length_m));
  return model::Station{s, x};
}

DrivelineInput ReadDriveline(const Table& t) {
  DrivelineInput d;
  const std::string element =
      t.Choice("element", {"euler_bernoulli", "rayleigh", "timoshenko"}, "timoshenko");
  d.build.element.theory = element == "euler_bernoulli" ? model::BeamTheory::kEulerBernoulli
                           : element == "rayleigh"      ? model::BeamTheory::kRayleigh
                                                        : model::BeamTheory::kTimoshenko;

  // Materials: isotropic entries and laminates share one name space; segments name either.
  std::vector<std::string> material_names;
  auto add_material = [&](const Table& entry, material::ShaftMaterial m) {
    for (const std::string& n : material_names) {
      if (n == m.name) entry.Fail("name", "material \"" + m.name + "\" is defined twice");
    }
    material_names.push_back(m.name);
    d.baseline.materials.push_back(std::move(m));
  };
  const std::vector<Table> isotropic = t.TableArray("materials");
  const std::vector<Table> laminates = t.TableArray("laminates");
  if (isotropic.empty() && laminates.empty()) {
    t.Fail("materials",
           "at least one [[driveline.materials]] or [[driveline.laminates]] is needed");
  }
  for (const Table& m : isotropic) add_material(m, ReadIsotropicMaterial(m));
  for (const Table& m : laminates) add_material(m, ReadLaminateMaterial(m));

  for (const Table& s : t.TableArray("segments", 1)) {
    model::SegmentSpec seg;
    seg.name = s.String("name");
    if (d.SegmentIndex(seg.name) >= 0)
      s.Fail("name", "segment \"" + seg.name + "\" is defined twice");
    // Physical ranges: a driveline is metres to a few hundred metres long and centimetres to
    // metres thick; beyond these a model only fails later with a message about its numerics.
    seg.start_m = s.Quantity("start_m", unit::kMetre, Range::Closed(-1e4, 1e4));
    seg.length_m = s.Quantity("length_m", unit::kMetre, Range{1e-4, 1e4, false, false});
    parametric::SegmentWall wall;
    wall.outer_diameter_m =
        s.Quantity("outer_diameter_m", unit::kMetre, Range{1e-4, 10.0, false, false});
    const std::string material_name = s.Choice("material", material_names);
    for (std::size_t k = 0; k < material_names.size(); ++k) {
      if (material_names[k] == material_name) wall.material = static_cast<int>(k);
    }
    const material::ShaftMaterial& mat =
        d.baseline.materials[static_cast<std::size_t>(wall.material)];
    if (mat.IsLaminate()) {
      if (s.Has("wall_mm")) {
        s.Fail("wall_mm", "the wall of a segment of laminate \"" + mat.name + "\" is its layup (" +
                              std::to_string(mat.layup.Thickness() * 1e3) +
                              " mm): remove wall_mm, or change the plies");
      }
      wall.wall_thickness_m = mat.layup.Thickness();
    } else {
      wall.wall_thickness_m = s.Has("wall_mm") ? s.Quantity("wall_mm", unit::kMillimetre,
                                                            Range{1e-3, 5e3, false, false})
                                               : wall.outer_diameter_m / 2;
    }
    const section::TubeSection tube{wall.outer_diameter_m, wall.wall_thickness_m};
    std::string error;
    if (!tube.IsValid(&error)) s.Fail(mat.IsLaminate() ? "outer_diameter_m" : "wall_mm", error);
    seg.section = parametric::TubeBeamSection(material::EvaluateShaftMaterial(mat), tube);
    seg.num_elements = static_cast<int>(s.Integer("elements", 1, 10000, 8));
    seg.rotating = s.Boolean("rotating", true);
    seg.axial_force_N = s.Quantity("axial_force_N", unit::kNewton, Range::Any(), 0);
    seg.torque_N_m = s.Quantity("torque_Nm", unit::kNewtonMetre, Range::Any(), 0);
    d.spec.segments.push_back(seg);
    d.segment_names.push_back(seg.name);
    d.baseline.walls.push_back(wall);
  }

  for (const Table& c : t.TableArray("couplings")) {
    model::CouplingSpec cs;
    cs.from_segment = d.SegmentIndex(c.Choice("from", d.segment_names));
    cs.to_segment = d.SegmentIndex(c.Choice("to", d.segment_names));
    const std::string type = c.Choice("type", {"rigid", "pinned", "flexible"});
    cs.kind = type == "rigid"    ? model::CouplingKind::kRigid
              : type == "pinned" ? model::CouplingKind::kPinned
                                 : model::CouplingKind::kFlexible;
    cs.transverse_stiffness_N_m =
        c.Quantity("transverse_stiffness_N_m", unit::kNewtonPerMetre, Range::NonNegative(), 0);
    cs.axial_stiffness_N_m =
        c.Quantity("axial_stiffness_N_m", unit::kNewtonPerMetre, Range::NonNegative(), 0);
    cs.angular_stiffness_N_m_rad = c.Quantity("angular_stiffness_Nm_rad",
                                              unit::kNewtonMetrePerRadian, Range::NonNegative(), 0);
    cs.torsional_stiffness_N_m_rad = c.Quantity(
        "torsional_stiffness_Nm_rad", unit::kNewtonMetrePerRadian, Range::NonNegative(), 0);
    cs.loss_coefficient_s =
        c.Quantity("loss_coefficient_s", unit::kSecond, Range::NonNegative(), 0);
    d.spec.couplings.push_back(cs);
  }

  for (const Table& k : t.TableArray("disks")) {
    model::DiskSpec disk;
    disk.at = ReadStation(k, d);
    disk.mass_kg = k.Quantity("mass_kg", unit::kKilogram, Range::Closed(0, 1e5));
    disk.polar_inertia_kg_m2 =
        k.Quantity("polar_inertia_kg_m2", unit::kKilogramSquareMetre, Range::Closed(0, 1e4), 0);
    disk.transverse_inertia_kg_m2 = k.Quantity(
        "transverse_inertia_kg_m2", unit::kKilogramSquareMetre, Range::Closed(0, 1e4), 0);
    d.spec.disks.push_back(disk);
  }

  for (const Table& b : t.TableArray("bearings")) {
    model::BearingSpec bearing;
    bearing.at = ReadStation(b, d);
    // OptionalSubtable, not IsTable: `amb_pd = nan` (or any non-table) must be refused, not
    // read as "no AMB here" with the bearing silently dropped.
    if (const std::optional<Table> amb_table = b.OptionalSubtable("amb_pd")) {
      // An AMB under decentralised PD control seen as a bearing: the collocated,
      // filter-free equivalent k = k_i kp - k_x, c = k_i kd with the linearised gains of thesis
      // Eq. 2.72, k_x = 4 Gb ib^2 / h^3 and k_i = 4 Gb ib / h^2. Identical gains on both
      // control axes make it isotropic whatever the axis angle. The full loop (sensor offset,
      // amplifier, filters, integrator) is the closed-loop model's business, not this one's.
      const Table& amb = *amb_table;
      const double Gb = amb.Number("force_constant_N_m2_A2", Range::Positive());
      const double ib = amb.Quantity("bias_current_A", unit::kAmpere, Range::Positive());
      const double h = amb.Quantity("gap_um", unit::kMicrometre, Range::Positive());
      const double kp = amb.Number("kp_A_m", Range::NonNegative());
      const double kd = amb.Number("kd_A_s_m", Range::NonNegative());
      const double kx = 4 * Gb * ib * ib / (h * h * h);
      const double ki = 4 * Gb * ib / (h * h);
      if (ki * kp <= kx) {
        amb.Fail("kp_A_m", "k_i kp = " + std::to_string(ki * kp) + " N/m does not overcome the " +
                               "negative stiffness k_x = " + std::to_string(kx) +
                               " N/m: the bearing cannot levitate (need kp > " +
                               std::to_string(kx / ki) + " A/m)");
      }
      bearing.stiffness_N_m = Eigen::Matrix2d::Identity() * (ki * kp - kx);
      bearing.damping_N_s_m = Eigen::Matrix2d::Identity() * (ki * kd);
    } else {
      bearing.stiffness_N_m = ReadMatrix2(b, "stiffness", unit::kNewtonPerMetre);
      bearing.damping_N_s_m = ReadMatrix2(b, "damping", unit::kNewtonSecondPerMetre);
    }
    bearing.axial_stiffness_N_m =
        b.Quantity("axial_stiffness_N_m", unit::kNewtonPerMetre, Range::NonNegative(), 0);
    bearing.torsional_stiffness_N_m_rad = b.Quantity(
        "torsional_stiffness_Nm_rad", unit::kNewtonMetrePerRadian, Range::NonNegative(), 0);
    d.spec.bearings.push_back(bearing);
  }

  for (const Table& k : t.TableArray("dampers")) {
    model::DamperSpec damper;
    damper.at = ReadStation(k, d);
    damper.damping_N_s_m =
        k.Quantity("damping_N_s_m", unit::kNewtonSecondPerMetre, Range::NonNegative());
    d.spec.dampers.push_back(damper);
  }

  for (const Table& k : t.TableArray("constraints")) {
    model::ConstraintSpec c;
    c.at = ReadStation(k, d);
    for (const std::string& name : k.Strings("dofs", kDofNames, 1, 6)) {
      c.dofs.push_back(DofFromName(name));
    }
    d.spec.constraints.push_back(c);
  }
  d.baseline.structure = d.spec;
  d.baseline.build = d.build;
  return d;
}

}  // namespace design::study
