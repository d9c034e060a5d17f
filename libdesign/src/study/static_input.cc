#include "design/study/static_input.h"

#include <cmath>

#include "design/core/error.h"

namespace design::study {

namespace {

Eigen::Vector3d Vector3(const Table& t, const std::string& key, const Unit& u) {
  if (!t.Has(key)) return Eigen::Vector3d::Zero();
  const auto v = t.Quantities(key, u, Range::Any(), 3, 3);
  return {v[0], v[1], v[2]};
}

model::StaticLoadCase ReadLoadCase(const Table& t, DrivelineInput* d) {
  model::StaticLoadCase c;
  c.name = t.String("name");
  if (t.Has("gravity_direction")) {
    const auto v = t.Numbers("gravity_direction", Range::Any(), 3, 3);
    c.gravity_direction = {v[0], v[1], v[2]};
    if (c.gravity_direction.norm() == 0) {
      t.Fail("gravity_direction", "is the zero vector: omit it for a case without gravity");
    }
    c.gravity_direction.normalize();
    c.gravity_m_s2 = 9.80665 * t.Number("g_level", Range::NonNegative(), 1.0);
  }
  for (const Table& p : t.TableArray("point_loads")) {
    model::PointLoad l;
    l.at = ReadStation(p, *d);
    l.force_N = Vector3(p, "force_N", unit::kNewton);
    l.moment_N_m = Vector3(p, "moment_Nm", unit::kNewtonMetre);
    d->spec.extra_stations.push_back(l.at);
    c.point_loads.push_back(l);
  }
  for (const Table& p : t.TableArray("line_loads")) {
    model::LineLoad l;
    const std::string name = p.Choice("segment", d->segment_names);
    l.segment = d->SegmentIndex(name);
    const auto& seg = d->spec.segments[static_cast<std::size_t>(l.segment)];
    const Range on = Range::Closed(seg.start_m, seg.start_m + seg.length_m);
    l.start_m = p.Quantity("start_m", unit::kMetre, on);
    l.end_m = p.Quantity("end_m", unit::kMetre, on);
    if (!(l.end_m > l.start_m)) p.Fail("end_m", "must exceed start_m");
    l.start_N_m = Vector3(p, "start_N_m", unit::kNewtonPerMetre);
    l.end_N_m = p.Has("end_N_m") ? Vector3(p, "end_N_m", unit::kNewtonPerMetre) : l.start_N_m;
    c.line_loads.push_back(l);
  }
  if (c.gravity_direction.norm() == 0 && c.point_loads.empty() && c.line_loads.empty()) {
    t.Fail("name", "load case \"" + c.name +
                       "\" has no load: give gravity_direction, point_loads or line_loads");
  }
  return c;
}

InfluenceInput::Angle ReadAngle(const Table& t, DrivelineInput* d, bool allow_chord) {
  InfluenceInput::Angle a;
  a.name = t.String("name", "");
  std::vector<std::string> types = {"coupling", "slope", "relative"};
  if (allow_chord) types.push_back("chord");
  a.type = t.Choice("type", types);
  if (a.type == "coupling") {
    const int from = d->SegmentIndex(t.Choice("from", d->segment_names));
    const int to = d->SegmentIndex(t.Choice("to", d->segment_names));
    for (std::size_t k = 0; k < d->spec.couplings.size(); ++k) {
      const auto& c = d->spec.couplings[k];
      if (c.from_segment == from && c.to_segment == to) a.coupling = static_cast<int>(k);
    }
    if (a.coupling < 0) t.Fail("to", "no [[driveline.couplings]] joins these segments");
  } else if (a.type == "slope") {
    a.a = ReadStation(t, *d);
    // A joint's misalignment is output-side slope minus input-side slope: a shaft that is the
    // joint's input side (the last joint, to a fixed load shaft) sees minus its slope.
    a.negate = t.Choice("shaft_side", {"output", "input"}, "output") == "input";
    d->spec.extra_stations.push_back(a.a);
  } else {
    const char* ka = a.type == "chord" ? "a" : "from";
    const char* kb = a.type == "chord" ? "b" : "to";
    a.a = ReadStation(t.Subtable(ka), *d);
    a.b = ReadStation(t.Subtable(kb), *d);
    if (a.type == "chord" && a.a.x_m == a.b.x_m) t.Fail(kb, "a chord needs two distinct x_m");
    d->spec.extra_stations.push_back(a.a);
    d->spec.extra_stations.push_back(a.b);
  }
  return a;
}

analysis::AngleObservation Observe(const model::RotorModel& m, const InfluenceInput::Angle& a) {
  if (a.type == "coupling") return analysis::CouplingAngle(m, a.coupling, a.name);
  if (a.type == "slope") {
    analysis::AngleObservation o = analysis::SlopeAngle(m, a.a, a.name);
    if (a.negate) o.v_row = -o.v_row, o.w_row = -o.w_row;
    return o;
  }
  if (a.type == "relative") return analysis::RelativeSlopeAngle(m, a.a, a.b, a.name);
  return analysis::ChordAngle(m, a.a, a.b, a.name);
}

}  // namespace

StaticInput ReadStatic(const Table& root, DrivelineInput* d) {
  StaticInput in;
  const auto t = root.OptionalSubtable("static");
  if (!t) return in;
  in.present = true;
  in.speed_rad_s = t->Quantity("speed_rpm", unit::kRpm, Range::NonNegative(), 0);
  std::vector<std::string> names;
  for (const Table& c : t->TableArray("load_cases")) {
    in.load_cases.push_back(ReadLoadCase(c, d));
    for (const auto& n : names) {
      if (n == in.load_cases.back().name) c.Fail("name", "load case \"" + n + "\" given twice");
    }
    names.push_back(in.load_cases.back().name);
  }
  const auto f = t->OptionalSubtable("influence");
  if (!f) return in;
  InfluenceInput& inf = in.influence;
  inf.present = true;
  if (f->Has("c_v") || f->Has("c_w")) {
    inf.given = true;
    auto& g = inf.given_coefficients;
    g.c_v = f->Numbers("c_v", Range::Any(), 1);
    g.c_w = f->Numbers("c_w", Range::Any(), g.c_v.size(), g.c_v.size());
    if (f->Has("joints")) g.joints = f->Strings("joints", {}, g.c_v.size(), g.c_v.size());
    g.source = f->String("source", "given in " + f->Location().file);
    std::string error;
    if (!g.IsValid(&error)) f->Fail("c_v", error);
    return in;
  }
  if (in.load_cases.empty()) {
    f->Fail("", "computed influence coefficients need [[static.load_cases]] (or give c_v, c_w)");
  }
  for (const Table& j : f->TableArray("joints", 1)) inf.joints.push_back(ReadAngle(j, d, false));
  if (const auto o = f->OptionalSubtable("overall")) inf.overall = ReadAngle(*o, d, true);
  inf.amplitudes = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(in.load_cases.size()));
  if (f->Has("amplitudes")) {
    const auto a =
        f->Numbers("amplitudes", Range::Any(), in.load_cases.size(), in.load_cases.size());
    for (std::size_t k = 0; k < a.size(); ++k) inf.amplitudes[static_cast<Eigen::Index>(k)] = a[k];
  } else {
    const std::string c = f->Choice("load_case", names);
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k] == c) inf.amplitudes[static_cast<Eigen::Index>(k)] = 1;
    }
  }
  return in;
}

std::vector<analysis::AngleObservation> BuildAngles(const model::RotorModel& model,
                                                    const InfluenceInput& influence,
                                                    analysis::AngleObservation* overall) {
  std::vector<analysis::AngleObservation> joints;
  for (const auto& a : influence.joints) joints.push_back(Observe(model, a));
  if (overall)
    *overall = influence.overall.type.empty() ? analysis::AngleObservation{}
                                              : Observe(model, influence.overall);
  return joints;
}

analysis::MisalignmentInfluence ResolveInfluence(const model::RotorModel& model,
                                                 const StaticInput& input) {
  if (input.influence.given) return input.influence.given_coefficients;
  analysis::AngleObservation overall;
  const auto joints = BuildAngles(model, input.influence, &overall);
  analysis::StaticOptions o;
  o.speed_rad_s = input.speed_rad_s;
  const auto s =
      analysis::ComputeMisalignmentSensitivity(model, input.load_cases, joints, overall, o);
  DESIGN_THROW_UNLESS(s.status == analysis::Status::kSuccess,
                      "influence coefficients: " + s.message);
  return analysis::InfluenceCoefficients(s, input.influence.amplitudes);
}

}  // namespace design::study
