#include "design/parametric/design_variables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "design/core/error.h"

namespace design::parametric {
namespace {

struct KindInfo {
  VariableKind kind;
  const char* name;
  const char* unit;
};
constexpr KindInfo kKinds[] = {
    {VariableKind::kPlyAngle, "ply_angle", "rad"},
    {VariableKind::kPlyThickness, "ply_thickness", "m"},
    {VariableKind::kPlyCount, "ply_count", ""},
    {VariableKind::kOuterDiameter, "outer_diameter", "m"},
    {VariableKind::kWallThickness, "wall_thickness", "m"},
    {VariableKind::kAmbPosition, "amb_position", "m"},
    {VariableKind::kSensorOffset, "sensor_offset", "m"},
    {VariableKind::kProportionalGain, "kp", "A/m"},
    {VariableKind::kDerivativeGain, "kd", "A s/m"},
    {VariableKind::kIntegralGain, "ki", "A/(m s)"},
    {VariableKind::kDerivativeRolloff, "derivative_rolloff", "Hz"},
    {VariableKind::kAvcEffortWeight, "avc_effort_weight", "m2/A2"},
    {VariableKind::kAvcPerformanceWeight, "avc_performance_weight", ""},
    {VariableKind::kSegmentLength, "segment_length", "m"},
    {VariableKind::kHinfControlWeight, "hinf_control_weight", ""},
    {VariableKind::kHinfNoiseWeight, "hinf_noise_weight", ""},
};

std::string Str(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

bool IsPlyKind(VariableKind k) {
  return k == VariableKind::kPlyAngle || k == VariableKind::kPlyThickness ||
         k == VariableKind::kPlyCount;
}
bool IsTubeKind(VariableKind k) {
  return k == VariableKind::kOuterDiameter || k == VariableKind::kWallThickness;
}
bool IsAmbKind(VariableKind k) {
  return k == VariableKind::kAmbPosition || k == VariableKind::kSensorOffset;
}

// Segment `s` of `d` made `length` long: the segments that start at or after its far end, and
// every station on them or on that end, move by the change; stations inside it stay.
void ResizeSegment(Driveline* d, int s, double length) {
  model::RotorSpec& spec = d->structure;
  model::SegmentSpec& seg = spec.segments[static_cast<std::size_t>(s)];
  const double old_end = seg.start_m + seg.length_m;
  const double delta = length - seg.length_m;
  const double tol = 1e-9 * seg.length_m;
  std::vector<bool> moves(spec.segments.size(), false);
  for (std::size_t k = 0; k < spec.segments.size(); ++k) {
    moves[k] = static_cast<int>(k) != s && spec.segments[k].start_m >= old_end - tol;
  }
  auto shift = [&](model::Station& at) {
    if (moves[static_cast<std::size_t>(at.segment)] ||
        (at.segment == s && std::abs(at.x_m - old_end) <= tol)) {
      at.x_m += delta;
    }
  };
  for (model::DiskSpec& x : spec.disks) shift(x.at);
  for (model::LumpedMassSpec& x : spec.lumped_masses) shift(x.at);
  for (model::BearingSpec& x : spec.bearings) shift(x.at);
  for (model::DamperSpec& x : spec.dampers) shift(x.at);
  for (model::ConstraintSpec& x : spec.constraints) shift(x.at);
  for (model::Station& x : spec.extra_stations) shift(x);
  for (robust::AmbSite& a : d->ambs) shift(a.at);
  for (std::size_t k = 0; k < spec.segments.size(); ++k) {
    if (moves[k]) spec.segments[k].start_m += delta;
  }
  seg.length_m = length;
}

// The largest station position strictly inside segment `s` (not at its ends), or its start.
double LastInteriorStation(const Driveline& d, int s) {
  const model::SegmentSpec& seg = d.structure.segments[static_cast<std::size_t>(s)];
  const double end = seg.start_m + seg.length_m, tol = 1e-9 * seg.length_m;
  double last = seg.start_m;
  auto see = [&](const model::Station& at, double extra = 0.0) {
    if (at.segment == s && at.x_m < end - tol) last = std::max(last, at.x_m + extra);
  };
  const model::RotorSpec& spec = d.structure;
  for (const model::DiskSpec& x : spec.disks) see(x.at);
  for (const model::BearingSpec& x : spec.bearings) see(x.at);
  for (const model::DamperSpec& x : spec.dampers) see(x.at);
  for (const model::ConstraintSpec& x : spec.constraints) see(x.at);
  for (const model::Station& x : spec.extra_stations) see(x);
  for (const robust::AmbSite& a : d.ambs) see(a.at, std::max(0.0, a.amb.sensor_offset_m));
  return last;
}

// A name as messages echo it: at most 60 bytes (cut at a character boundary) and the length.
std::string Echo(const std::string& name) {
  if (name.size() <= 60) return name;
  std::size_t cut = 60;
  while (cut > 0 && (static_cast<unsigned char>(name[cut]) & 0xC0) == 0x80) --cut;
  return name.substr(0, cut) + "… (" + std::to_string(name.size()) + " bytes)";
}

[[noreturn]] void Throw(const DesignVariable& v, const std::string& message) {
  throw InputError("design variable \"" + Echo(v.name) + "\" (" + ToString(v.kind) +
                   "): " + message);
}

// Segment ends that are joints or supports: a coupling end, or a constraint at the end.
std::vector<double> JointPositions(const model::RotorSpec& spec, int segment) {
  const model::SegmentSpec& s = spec.segments[static_cast<std::size_t>(segment)];
  const double a = s.start_m;
  const double b = s.start_m + s.length_m;
  const double tol = 1e-9 * s.length_m;
  std::vector<double> joints;
  for (const model::CouplingSpec& c : spec.couplings) {
    if (c.from_segment == segment) joints.push_back(b);
    if (c.to_segment == segment) joints.push_back(a);
  }
  for (const model::ConstraintSpec& c : spec.constraints) {
    if (c.at.segment != segment) continue;
    if (std::abs(c.at.x_m - a) < tol) joints.push_back(a);
    if (std::abs(c.at.x_m - b) < tol) joints.push_back(b);
  }
  return joints;
}

const material::ShaftMaterial& PlyMaterial(const Driveline& d, const DesignVariable& v) {
  const int m = d.MaterialIndex(v.target);
  if (m < 0) Throw(v, "target \"" + Echo(v.target) + "\" is not a material of the driveline");
  const material::ShaftMaterial& mat = d.materials[static_cast<std::size_t>(m)];
  if (!mat.IsLaminate())
    Throw(v, "material \"" + Echo(v.target) + "\" is isotropic: it has no plies");
  return mat;
}

}  // namespace

const char* ToString(VariableKind kind) {
  for (const KindInfo& k : kKinds) {
    if (k.kind == kind) return k.name;
  }
  return "?";
}

std::vector<std::string> VariableKindNames() {
  std::vector<std::string> names;
  for (const KindInfo& k : kKinds) names.emplace_back(k.name);
  return names;
}

bool VariableKindFromName(const std::string& name, VariableKind* kind) {
  for (const KindInfo& k : kKinds) {
    if (name == k.name) {
      *kind = k.kind;
      return true;
    }
  }
  return false;
}

const char* Unit(VariableKind kind) {
  for (const KindInfo& k : kKinds) {
    if (k.kind == kind) return k.unit;
  }
  return "";
}

// The chain parameter a controller kind names (k_p, k_d, k_I, roll-off).
double& ChainParameter(control::AxisControllerOptions& c, VariableKind kind) {
  switch (kind) {
    case VariableKind::kProportionalGain:
      return c.pid.kp_A_m;
    case VariableKind::kDerivativeGain:
      return c.pid.kd_A_s_m;
    case VariableKind::kIntegralGain:
      return c.pid.ki_A_m_s;
    default:
      return c.pid.derivative_rolloff_hz;
  }
}
double ChainParameter(const control::AxisControllerOptions& c, VariableKind kind) {
  return ChainParameter(const_cast<control::AxisControllerOptions&>(c), kind);
}

bool IsChainKind(VariableKind k) {
  return k == VariableKind::kProportionalGain || k == VariableKind::kDerivativeGain ||
         k == VariableKind::kIntegralGain || k == VariableKind::kDerivativeRolloff;
}

bool IsStructural(VariableKind kind) {
  switch (kind) {
    case VariableKind::kProportionalGain:
    case VariableKind::kDerivativeGain:
    case VariableKind::kIntegralGain:
    case VariableKind::kDerivativeRolloff:
    case VariableKind::kAvcEffortWeight:
    case VariableKind::kAvcPerformanceWeight:
    case VariableKind::kHinfControlWeight:
    case VariableKind::kHinfNoiseWeight:
      return false;
    default:
      return true;
  }
}

static double DrivelineValue(const Driveline& d, const DesignVariable& v) {
  if (IsPlyKind(v.kind)) {
    const material::ShaftMaterial& m = PlyMaterial(d, v);
    if (v.plies.empty()) Throw(v, "plies: list at least one ply index");
    for (int p : v.plies) {
      if (p < 0 || p >= static_cast<int>(m.layup.plies.size())) {
        Throw(v, "plies: index " + std::to_string(p) + " is outside the layup [0, " +
                     std::to_string(m.layup.plies.size() - 1) + "]");
      }
    }
    const material::Ply& ply = m.layup.plies[static_cast<std::size_t>(v.plies.front())];
    if (v.kind == VariableKind::kPlyAngle) return std::abs(ply.angle_rad);
    if (v.kind == VariableKind::kPlyThickness) return ply.thickness_m;
    return 1.0;
  }
  if (IsTubeKind(v.kind)) {
    const int s = d.SegmentIndex(v.target);
    if (s < 0) Throw(v, "target \"" + Echo(v.target) + "\" is not a segment of the driveline");
    const SegmentWall& w = d.walls[static_cast<std::size_t>(s)];
    if (w.material < 0)
      Throw(v, "segment \"" + Echo(v.target) + "\" is not a tube of a named material");
    if (v.kind == VariableKind::kOuterDiameter) return w.outer_diameter_m;
    if (d.materials[static_cast<std::size_t>(w.material)].IsLaminate()) {
      Throw(v, "segment \"" + Echo(v.target) +
                   "\" is laminated: its wall is the layup (free ply_thickness or ply_count)");
    }
    return w.wall_thickness_m;
  }
  if (v.kind == VariableKind::kSegmentLength) {
    const int s = d.SegmentIndex(v.target);
    if (s < 0) Throw(v, "target \"" + Echo(v.target) + "\" is not a segment of the driveline");
    return d.structure.segments[static_cast<std::size_t>(s)].length_m;
  }
  if (IsAmbKind(v.kind)) {
    const int a = d.AmbIndex(v.target);
    if (a < 0) Throw(v, "target \"" + Echo(v.target) + "\" is not an AMB of the driveline");
    const robust::AmbSite& site = d.ambs[static_cast<std::size_t>(a)];
    return v.kind == VariableKind::kAmbPosition ? site.at.x_m : site.amb.sensor_offset_m;
  }
  // The chain's parameters: of one AMB (target = its name) or shared (target empty).
  const control::AxisControllerOptions* chain = &d.controller;
  if (!v.target.empty()) {
    const int a = d.AmbIndex(v.target);
    if (a < 0) {
      Throw(v, "target \"" + Echo(v.target) +
                   "\" is not an AMB of the driveline (name an AMB for a per-AMB gain, or leave "
                   "target empty for the chain every AMB shares)");
    }
    if (!d.amb_controllers.empty()) chain = &d.amb_controllers.at(static_cast<std::size_t>(a));
  }
  return ChainParameter(*chain, v.kind);
}

double BaselineValue(const Design& baseline, const DesignVariable& v) {
  if (v.kind == VariableKind::kAvcEffortWeight || v.kind == VariableKind::kAvcPerformanceWeight) {
    if (!v.target.empty()) Throw(v, "target must be empty: the AVC weights are shared");
    return v.kind == VariableKind::kAvcEffortWeight ? baseline.avc.effort
                                                    : baseline.avc.performance;
  }
  if (v.kind == VariableKind::kHinfControlWeight || v.kind == VariableKind::kHinfNoiseWeight) {
    if (!v.target.empty()) Throw(v, "target must be empty: the H-infinity weights are shared");
    return v.kind == VariableKind::kHinfControlWeight ? baseline.hinf.control
                                                      : baseline.hinf.measurement_noise;
  }
  return DrivelineValue(baseline.driveline, v);
}

void CheckVariables(const Design& design, const std::vector<DesignVariable>& variables,
                    const PlacementLimits& limits) {
  const Driveline& d = design.driveline;
  std::set<std::string> names;
  for (const DesignVariable& v : variables) {
    if (v.name.empty()) Throw(v, "name is empty");
    if (!names.insert(v.name).second) Throw(v, "name is used twice");
    for (const DesignVariable& o : variables) {
      if (&o == &v) break;
      if (o.kind != v.kind) continue;
      if (o.target == v.target && o.plies == v.plies) {
        Throw(v, "frees the same quantity as \"" + Echo(o.name) + "\"");
      }
      if (IsChainKind(v.kind) && (o.target.empty() != v.target.empty())) {
        Throw(v, std::string("a per-AMB ") + ToString(v.kind) + " and the shared " +
                     ToString(v.kind) + " (\"" + o.name +
                     "\") cannot both be free: free it per AMB for every AMB that moves");
      }
    }
    if (!(std::isfinite(v.lower) && std::isfinite(v.upper) && v.lower < v.upper)) {
      Throw(v, "bounds [" + Str(v.lower) + ", " + Str(v.upper) +
                   "] must be finite with lower < upper");
    }
    if (v.scaling == optimize::Scaling::kLog && !(v.lower > 0)) {
      Throw(v, "lower = " + Str(v.lower) + " must be > 0 for log scaling");
    }
    const double kHalfPi = 1.5707963267948966;
    switch (v.kind) {
      case VariableKind::kPlyAngle:
        if (v.lower < 0 || v.upper > kHalfPi + 1e-12) {
          Throw(v, "bounds [" + Str(v.lower) + ", " + Str(v.upper) +
                       "] rad: allowed [0, pi/2] (the magnitude of the angle; each ply keeps its "
                       "sign)");
        }
        break;
      case VariableKind::kPlyCount:
        if (v.lower < 1 || std::round(v.lower) != v.lower || std::round(v.upper) != v.upper ||
            v.upper > 100) {
          Throw(v, "bounds [" + Str(v.lower) + ", " + Str(v.upper) +
                       "]: allowed whole numbers in [1, 100] (a ply count of 0 removes the plies)");
        }
        for (std::size_t i = 1; i < v.plies.size(); ++i) {
          if (v.plies[i] != v.plies[i - 1] + 1) {
            Throw(v, "plies: a repeated group must be contiguous and ascending");
          }
        }
        break;
      case VariableKind::kSegmentLength: {
        if (!(v.lower > 0)) {
          Throw(v, "lower = " + Str(v.lower) + " m: allowed (0, inf) (a length is positive)");
        }
        for (const model::SegmentSpec& seg : d.structure.segments) {
          if (!seg.rotating) {
            Throw(v, "the driveline has a foundation segment (\"" + seg.name +
                         "\"): segment lengths are variables only of rotating segments in series");
          }
        }
        if (d.ncv) {
          Throw(v,
                "the driveline has U-joint couplings: their misalignment influence "
                "coefficients (Table 4.3) follow from the segment lengths, which a length "
                "variable would leave stale");
        }
        for (const DesignVariable& o : variables) {
          if (o.kind == VariableKind::kAmbPosition) {
            Throw(v, "cannot be free together with the AMB position \"" + o.name +
                         "\" (its bounds are absolute positions, which a length change moves)");
          }
        }
        const int s = d.SegmentIndex(v.target);
        if (s >= 0) {
          const model::SegmentSpec& seg = d.structure.segments[static_cast<std::size_t>(s)];
          const double inside = LastInteriorStation(d, s) - seg.start_m;
          if (v.lower <= inside) {
            Throw(v, "lower = " + Str(v.lower) +
                         " m would put a station (a disk, bearing, "
                         "support or AMB plane " +
                         Str(inside) +
                         " m into the segment) off it: "
                         "allowed lengths above " +
                         Str(inside) + " m");
          }
        }
        break;
      }
      case VariableKind::kPlyThickness:
      case VariableKind::kOuterDiameter:
      case VariableKind::kWallThickness:
        if (!(v.lower > 0)) {
          Throw(v, "lower = " + Str(v.lower) + " m: allowed (0, inf) (a length is positive)");
        }
        break;
      case VariableKind::kProportionalGain:
      case VariableKind::kDerivativeGain:
      case VariableKind::kIntegralGain:
      case VariableKind::kDerivativeRolloff:
      case VariableKind::kAvcEffortWeight:
        if (v.lower < 0) Throw(v, "lower = " + Str(v.lower) + ": allowed [0, inf)");
        break;
      case VariableKind::kAvcPerformanceWeight:
      case VariableKind::kHinfControlWeight:
      case VariableKind::kHinfNoiseWeight:
        if (!(v.lower > 0)) Throw(v, "lower = " + Str(v.lower) + ": allowed (0, inf)");
        break;
      case VariableKind::kAmbPosition:
      case VariableKind::kSensorOffset:
        break;
    }
    const double base = BaselineValue(design, v);
    if (v.kind == VariableKind::kAmbPosition || v.kind == VariableKind::kSensorOffset) {
      const robust::AmbSite& site = d.ambs[static_cast<std::size_t>(d.AmbIndex(v.target))];
      const model::SegmentSpec& seg =
          d.structure.segments[static_cast<std::size_t>(site.at.segment)];
      const double a = seg.start_m;
      const double b = seg.start_m + seg.length_m;
      const double lo = v.kind == VariableKind::kAmbPosition ? v.lower : site.at.x_m + v.lower;
      const double hi = v.kind == VariableKind::kAmbPosition ? v.upper : site.at.x_m + v.upper;
      const double off = v.kind == VariableKind::kAmbPosition ? site.amb.sensor_offset_m : 0.0;
      if (lo < a || hi > b || lo + off < a || hi + off > b) {
        Throw(v, "bounds put the " +
                     std::string(v.kind == VariableKind::kAmbPosition ? "actuator" : "sensor") +
                     " plane of " + site.name + " off its segment \"" + seg.name + "\" [" + Str(a) +
                     ", " + Str(b) + "] m");
      }
      if (v.kind == VariableKind::kAmbPosition) {
        for (double j : JointPositions(d.structure, site.at.segment)) {
          const double gap = j <= v.lower ? v.lower - j : j >= v.upper ? j - v.upper : -1.0;
          if (gap < limits.min_joint_clearance_m) {
            Throw(v, "bounds [" + Str(v.lower) + ", " + Str(v.upper) + "] m come within " +
                         Str(limits.min_joint_clearance_m) + " m of the joint or support at " +
                         Str(j) + " m (allowed: at least that far from it)");
          }
        }
      }
    }
    const double start = std::isnan(v.initial) ? base : v.initial;
    if (!(start >= v.lower && start <= v.upper)) {
      Throw(v, std::string(std::isnan(v.initial) ? "the baseline value " : "initial = ") +
                   Str(start) + " is outside the bounds [" + Str(v.lower) + ", " + Str(v.upper) +
                   "] (nothing is clipped: widen the bounds or set initial)");
    }
  }
}

Design ApplyDesign(const Design& baseline, const std::vector<DesignVariable>& variables,
                   const std::vector<double>& values) {
  DESIGN_THROW_UNLESS(values.size() == variables.size(),
                      "ApplyDesign: " + std::to_string(values.size()) + " values for " +
                          std::to_string(variables.size()) + " variables");
  Design out = baseline;
  Driveline& d = out.driveline;
  // Ply counts change the indices of later plies: apply them last, from the outermost group in.
  std::vector<std::size_t> order(variables.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const bool ca = variables[a].kind == VariableKind::kPlyCount;
    const bool cb = variables[b].kind == VariableKind::kPlyCount;
    if (ca != cb) return cb;
    if (ca && cb) return variables[a].plies.front() > variables[b].plies.front();
    return false;
  });
  for (std::size_t i : order) {
    const DesignVariable& v = variables[i];
    double x = values[i];
    if (v.kind == VariableKind::kPlyCount) x = std::round(x);
    if (!(x >= v.lower && x <= v.upper)) {
      Throw(v, "value " + Str(x) + " is outside the bounds [" + Str(v.lower) + ", " + Str(v.upper) +
                   "]");
    }
    if (IsPlyKind(v.kind)) {
      const int m = d.MaterialIndex(v.target);
      if (m < 0) Throw(v, "target \"" + Echo(v.target) + "\" is not a material of the driveline");
      std::vector<material::Ply>& plies = d.materials[static_cast<std::size_t>(m)].layup.plies;
      if (v.kind == VariableKind::kPlyCount) {
        const auto first = plies.begin() + v.plies.front();
        const std::vector<material::Ply> group(first, first + static_cast<long>(v.plies.size()));
        std::vector<material::Ply> repeated;
        for (int k = 0; k < static_cast<int>(x); ++k) {
          repeated.insert(repeated.end(), group.begin(), group.end());
        }
        const auto pos = plies.erase(first, first + static_cast<long>(v.plies.size()));
        plies.insert(pos, repeated.begin(), repeated.end());
        continue;
      }
      for (int p : v.plies) {
        material::Ply& ply = plies[static_cast<std::size_t>(p)];
        if (v.kind == VariableKind::kPlyAngle) {
          ply.angle_rad = std::signbit(ply.angle_rad) ? -x : x;
        } else {
          ply.thickness_m = x;
        }
      }
    } else if (IsTubeKind(v.kind)) {
      SegmentWall& w = d.walls[static_cast<std::size_t>(d.SegmentIndex(v.target))];
      (v.kind == VariableKind::kOuterDiameter ? w.outer_diameter_m : w.wall_thickness_m) = x;
    } else if (v.kind == VariableKind::kSegmentLength) {
      ResizeSegment(&d, d.SegmentIndex(v.target), x);
    } else if (IsAmbKind(v.kind)) {
      robust::AmbSite& site = d.ambs[static_cast<std::size_t>(d.AmbIndex(v.target))];
      (v.kind == VariableKind::kAmbPosition ? site.at.x_m : site.amb.sensor_offset_m) = x;
      // Moving an AMB moves the bending pairs past the torsion modes: where the reduced NCV
      // model's N modes would split a pair of repeated frequencies, it keeps the whole pair
      // (N + 1) rather than refusing the design (the Configuration I PID study's rule).
      if (v.kind == VariableKind::kAmbPosition && d.ncv) {
        d.ncv->chain.complete_repeated_groups = true;
      }
    } else if (IsChainKind(v.kind)) {
      if (v.target.empty()) {
        // The shared chain, and every per-AMB chain's copy of the parameter.
        ChainParameter(d.controller, v.kind) = x;
        for (control::AxisControllerOptions& c : d.amb_controllers) ChainParameter(c, v.kind) = x;
      } else {
        if (d.amb_controllers.empty()) d.amb_controllers.assign(d.ambs.size(), d.controller);
        ChainParameter(d.amb_controllers.at(static_cast<std::size_t>(d.AmbIndex(v.target))),
                       v.kind) = x;
      }
    } else {
      switch (v.kind) {
        case VariableKind::kAvcEffortWeight:
          out.avc.effort = x;
          break;
        case VariableKind::kAvcPerformanceWeight:
          out.avc.performance = x;
          break;
        case VariableKind::kHinfControlWeight:
          out.hinf.control = x;
          break;
        case VariableKind::kHinfNoiseWeight:
          out.hinf.measurement_noise = x;
          break;
        default:
          break;
      }
    }
  }
  std::string why;
  if (!d.IsValid(&why)) throw InputError("the design is not a valid driveline: " + why);
  return out;
}

optimize::DesignSpace MakeDesignSpace(const Design& baseline,
                                      const std::vector<DesignVariable>& variables) {
  optimize::DesignSpace space;
  for (const DesignVariable& v : variables) {
    if (v.kind == VariableKind::kPlyCount) {
      space.discrete.push_back(
          optimize::IntegerParameter(v.name, static_cast<int>(v.lower), static_cast<int>(v.upper)));
      continue;
    }
    optimize::ContinuousParameter p;
    p.name = v.name;
    p.unit = Unit(v.kind);
    p.lower = v.lower;
    p.upper = v.upper;
    p.scaling = v.scaling;
    const double base = BaselineValue(baseline, v);
    p.initial = std::isnan(v.initial) ? base : v.initial;
    space.continuous.push_back(p);
  }
  return space;
}

std::vector<double> VariableValues(const std::vector<DesignVariable>& variables,
                                   const optimize::DesignPoint& point) {
  std::vector<double> values;
  std::size_t c = 0, k = 0;
  for (const DesignVariable& v : variables) {
    if (v.kind == VariableKind::kPlyCount) {
      DESIGN_THROW_UNLESS(k < point.discrete.size(), "VariableValues: too few discrete values");
      values.push_back(point.discrete[k++]);
    } else {
      DESIGN_THROW_UNLESS(static_cast<Eigen::Index>(c) < point.continuous.size(),
                          "VariableValues: too few continuous values");
      values.push_back(point.continuous(static_cast<Eigen::Index>(c++)));
    }
  }
  return values;
}

optimize::DesignPoint MakeDesignPoint(const std::vector<DesignVariable>& variables,
                                      const std::vector<double>& values) {
  DESIGN_THROW_UNLESS(values.size() == variables.size(),
                      "MakeDesignPoint: " + std::to_string(values.size()) + " values for " +
                          std::to_string(variables.size()) + " variables");
  optimize::DesignPoint point;
  std::vector<double> continuous;
  for (std::size_t k = 0; k < variables.size(); ++k) {
    if (variables[k].kind == VariableKind::kPlyCount) {
      point.discrete.push_back(values[k]);
    } else {
      continuous.push_back(values[k]);
    }
  }
  point.continuous = Eigen::Map<const Eigen::VectorXd>(
      continuous.data(), static_cast<Eigen::Index>(continuous.size()));
  return point;
}

double AmbPlacementClearance(const model::RotorSpec& structure,
                             const std::vector<robust::AmbSite>& ambs,
                             const PlacementLimits& limits) {
  double clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ambs.size(); ++i) {
    const robust::AmbSite& a = ambs[i];
    for (double j : JointPositions(structure, a.at.segment)) {
      clearance = std::min(clearance, std::abs(a.at.x_m - j) - limits.min_joint_clearance_m);
    }
    for (std::size_t k = i + 1; k < ambs.size(); ++k) {
      clearance =
          std::min(clearance, std::abs(a.at.x_m - ambs[k].at.x_m) - limits.min_amb_spacing_m);
    }
  }
  return clearance;
}

double AmbPlacementClearance(const Driveline& d, const PlacementLimits& limits) {
  return AmbPlacementClearance(d.structure, d.ambs, limits);
}

}  // namespace design::parametric
