// Drivelines (from a TOML file or a Python dict, through the study-file edge), the FE model's
// matrices as NumPy views, modes, Campbell diagrams, evaluators by name and the design layer's
// optimisation with Python objectives and constraints.

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.h"
#include "design/analysis/campbell.h"
#include "design/analysis/modes.h"
#include "design/core/error.h"
#include "design/model/rotor_model.h"
#include "design/parametric/design_problem.h"
#include "design/parametric/evaluators.h"
#include "design/study/amb_input.h"
#include "design/study/input.h"
#include "kinds/ncv_amb_input.h"

namespace design::python {
namespace {

// --- Python dict -> TOML text (read back through the study edge, so a dict is checked exactly
// like a file and its errors name the key path). --------------------------------------------

py::handle Plain(py::handle v, py::object* keep) {
  // NumPy scalars and arrays: to Python numbers and lists.
  if (py::hasattr(v, "tolist") && !py::isinstance<py::str>(v)) {
    *keep = v.attr("tolist")();
    return *keep;
  }
  return v;
}

void SetIn(toml::table& t, const std::string& key, py::handle v, const std::string& path);

// Where a converted value goes: a key of a table or the end of an array (two concrete types, so
// the recursion through nested lists instantiates finitely many templates).
struct TableSink {
  toml::table* table;
  const std::string* key;
  template <class Node>
  void operator()(Node&& node) const {
    table->insert_or_assign(*key, std::forward<Node>(node));
  }
};
struct ArraySink {
  toml::array* array;
  template <class Node>
  void operator()(Node&& node) const {
    array->push_back(std::forward<Node>(node));
  }
};

template <class Add>
void AddValue(const Add& add, py::handle value, const std::string& path) {
  py::object keep;
  const py::handle v = Plain(value, &keep);
  if (py::isinstance<py::bool_>(v)) {
    add(toml::value<bool>(v.cast<bool>()));
  } else if (py::isinstance<py::int_>(v)) {
    add(toml::value<int64_t>(v.cast<int64_t>()));
  } else if (py::isinstance<py::float_>(v)) {
    add(toml::value<double>(v.cast<double>()));
  } else if (py::isinstance<py::str>(v)) {
    add(toml::value<std::string>(v.cast<std::string>()));
  } else if (py::isinstance<py::dict>(v)) {
    toml::table sub;
    for (auto item : v.cast<py::dict>()) {
      const std::string k = py::str(item.first);
      SetIn(sub, k, item.second, path.empty() ? k : path + "." + k);
    }
    add(std::move(sub));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    std::size_t i = 0;
    for (auto item : v) {
      AddValue(ArraySink{&a}, item, path + "[" + std::to_string(i++) + "]");
    }
    add(std::move(a));
  } else {
    throw InputError(path + ": a value of Python type " +
                     std::string(py::str(v.get_type().attr("__name__"))) +
                     " has no TOML form (numbers, strings, booleans, lists and dicts)");
  }
}

void SetIn(toml::table& t, const std::string& key, py::handle v, const std::string& path) {
  AddValue(TableSink{&t, &key}, v, path);
}

std::string DictToToml(const py::dict& d) {
  toml::table root;
  for (auto item : d) {
    const std::string k = py::str(item.first);
    SetIn(root, k, item.second, k);
  }
  std::ostringstream os;
  os << root;
  return os.str();
}

// --- The driveline object. -----------------------------------------------------------------

/// A driveline read through the study edge, with its FE model built once (immutable).
struct Driveline {
  study::AmbDrivelineInput input;
  std::shared_ptr<const model::RotorModel> model;
  std::string source;  ///< file, or "<dict>"
};

Driveline ReadDrivelineFrom(const study::StudyInput& in, bool strict, const std::string& source) {
  Driveline d;
  d.source = source;
  const study::Table root = in.Root();
  d.input = study::ReadAmbDriveline(root.Subtable("driveline"));
  // The U-joint chain, when the file has one: the Floquet evaluators need it.
  if (const auto ncv = root.OptionalSubtable("ncv")) {
    study::ReadNcvCouplings(*ncv, d.input.driveline, &d.input.driveline.baseline);
  }
  if (strict) in.CheckAllKnown();
  d.model = std::make_shared<const model::RotorModel>(
      model::BuildRotorModel(d.input.driveline.spec, d.input.driveline.build));
  return d;
}

Eigen::MatrixXd RigidTranslation(const model::RotorModel& model, model::Dof dof) {
  // The rigid translation along one axis in reduced coordinates: q_full = T q_r with T of 0/1
  // entries; a DOF tied by a coupling shares its column, a fixed DOF has none.
  Eigen::VectorXd full = Eigen::VectorXd::Zero(model.num_full_dofs());
  for (int node = 0; node < static_cast<int>(model.nodes().size()); ++node) {
    full(model.FullDofIndex(node, dof)) = 1.0;
  }
  const Eigen::MatrixXd& t = model.constraint_map();
  Eigen::VectorXd counts = t.colwise().sum().transpose();
  Eigen::VectorXd reduced = t.transpose() * full;
  for (int k = 0; k < reduced.size(); ++k) reduced(k) = counts(k) > 0 ? reduced(k) / counts(k) : 0;
  if ((t * reduced - full).cwiseAbs().maxCoeff() > 1e-12) {
    throw InputError(
        "translational_mass_kg: the model's constraints do not allow a rigid "
        "translation along that axis");
  }
  return reduced;
}

model::Dof DofByName(const std::string& name) {
  if (name == "x" || name == "axial") return model::Dof::kAxial;
  if (name == "y" || name == "lateral_y") return model::Dof::kLateralY;
  if (name == "z" || name == "lateral_z") return model::Dof::kLateralZ;
  throw InputError("axis: expected \"x\", \"y\" or \"z\", not \"" + name + "\"");
}

py::dict ValueDict(const parametric::EvaluatorValue& v, const std::string& unit) {
  py::dict d;
  d["value"] = v.value;
  d["ok"] = v.ok;
  d["message"] = v.message;
  d["unit"] = unit;
  return d;
}

parametric::EvaluatorSettings SettingsFrom(const py::dict& s) {
  parametric::EvaluatorSettings settings;
  for (auto item : s) {
    const std::string k = py::str(item.first);
    if (k == "design_torque_N_m") {
      settings.design_torque_N_m = item.second.cast<double>();
    } else if (k == "temperature_deviations_K") {
      settings.temperature_deviations_K = item.second.cast<std::vector<double>>();
    } else if (k == "speed_rad_s") {
      settings.speed_rad_s = item.second.cast<double>();
    } else if (k == "damping_max_frequency_Hz") {
      settings.damping_max_frequency_Hz = item.second.cast<double>();
    } else if (k == "speeds_rad_s") {  // the uncertainty box of the Floquet evaluators
      settings.robust.box.speeds_rad_s = item.second.cast<std::vector<double>>();
    } else if (k == "torques_N_m") {
      settings.robust.box.torques_N_m = item.second.cast<std::vector<double>>();
    } else if (k == "misalignments_rad") {
      settings.robust.box.misalignments_rad = item.second.cast<std::vector<double>>();
    } else if (k == "misalignment_plane_rad") {
      settings.robust.box.misalignment_plane_rad = item.second.cast<double>();
    } else if (k == "refine_speeds") {
      settings.robust.refine_speeds = item.second.cast<bool>();
    } else if (k == "multiplier_tolerance") {
      settings.robust.floquet.multiplier_tolerance = item.second.cast<double>();
    } else {
      throw InputError("settings." + k +
                       ": unknown key; known keys: design_torque_N_m, temperature_deviations_K, "
                       "speed_rad_s, damping_max_frequency_Hz, and for the Floquet evaluators "
                       "speeds_rad_s, torques_N_m, misalignments_rad, misalignment_plane_rad, "
                       "refine_speeds, multiplier_tolerance");
    }
  }
  // A box given by its speeds alone is at zero torque and misalignment.
  auto& box = settings.robust.box;
  if (!box.speeds_rad_s.empty()) {
    if (box.torques_N_m.empty()) box.torques_N_m = {0.0};
    if (box.misalignments_rad.empty()) box.misalignments_rad = {0.0};
  }
  std::string error;
  if (!settings.IsValid(&error)) throw InputError("settings: " + error);
  return settings;
}

/// A design point as a Python objective sees it: the evaluators by name at this design.
struct DesignView {
  parametric::Design design;
  /// The built-in evaluators and the problem's settings, shared (a DesignPoint the Python code
  /// keeps after the optimisation still evaluates).
  std::shared_ptr<const parametric::EvaluatorRegistry> registry;
  std::shared_ptr<const parametric::EvaluatorSettings> settings;
  std::vector<std::string> variable_names;
  std::vector<double> values;
};

// Callbacks into Python from the optimiser's threads: take the GIL, stop on Ctrl-C, and keep
// the first Python exception to re-raise it once the optimiser has returned.
struct CallbackState {
  const std::atomic<bool>* cancel{nullptr};
  std::mutex mutex;
  std::exception_ptr first_error;
};

parametric::EvaluatorValue CallPython(const py::object& f, const DesignView& view,
                                      CallbackState* state) {
  parametric::EvaluatorValue out;
  if (state->cancel && state->cancel->load()) throw Cancelled();
  py::gil_scoped_acquire acquire;
  try {
    out.value = f(view).cast<double>();
    out.ok = std::isfinite(out.value);
    if (!out.ok) out.message = "the Python function returned a non-finite value";
  } catch (...) {
    // A Python exception, or a result that is not a number (pybind11's cast_error).
    {
      std::lock_guard<std::mutex> lock(state->mutex);
      if (!state->first_error) state->first_error = std::current_exception();
    }
    throw;  // the driver records the start as failed; the exception is raised afterwards
  }
  return out;
}

parametric::DesignVariable VariableFrom(const py::dict& v) {
  parametric::DesignVariable var;
  for (auto item : v) {
    const std::string k = py::str(item.first);
    if (k == "name") {
      var.name = item.second.cast<std::string>();
    } else if (k == "kind") {
      const std::string kind = item.second.cast<std::string>();
      if (!parametric::VariableKindFromName(kind, &var.kind)) {
        std::string names;
        for (const auto& n : parametric::VariableKindNames()) names += " " + n;
        throw InputError("variables: kind \"" + kind + "\" unknown; the kinds:" + names);
      }
    } else if (k == "target") {
      var.target = item.second.cast<std::string>();
    } else if (k == "plies") {
      var.plies = item.second.cast<std::vector<int>>();
    } else if (k == "lower") {
      var.lower = item.second.cast<double>();
    } else if (k == "upper") {
      var.upper = item.second.cast<double>();
    } else if (k == "initial") {
      var.initial = item.second.cast<double>();
    } else if (k == "log") {
      var.scaling = item.second.cast<bool>() ? optimize::Scaling::kLog : optimize::Scaling::kLinear;
    } else {
      throw InputError("variables: unknown key \"" + k +
                       "\"; known keys: name, kind, target, plies, lower, upper, initial, log "
                       "(bounds in SI units)");
    }
  }
  return var;
}

}  // namespace

void RegisterModel(py::module_& m) {
  py::class_<Driveline, std::shared_ptr<Driveline>> dl(
      m, "Driveline",
      "A driveline (the [driveline] table of a study file: segments, materials or laminates, "
      "couplings, disks, bearings, AMBs) with its FE model built. Matrices are SI, in the "
      "model's reduced DOFs.");
  dl.def_static(
        "from_toml",
        [](const std::string& path, bool strict) {
          py::gil_scoped_release release;
          return std::make_shared<Driveline>(
              ReadDrivelineFrom(study::StudyInput::Load(path), strict, path));
        },
        py::arg("path"), py::arg("strict") = true,
        "Reads [driveline] from a TOML file (includes merged). strict: keys outside what the "
        "driveline reader asked for are errors (use False for a whole study file).")
      .def_static(
          "from_dict",
          [](const py::dict& d, bool strict) {
            py::dict doc = d.contains("driveline") ? d : py::dict(py::arg("driveline") = d);
            const std::string text = DictToToml(doc);
            py::gil_scoped_release release;
            return std::make_shared<Driveline>(
                ReadDrivelineFrom(study::StudyInput::Parse(text, "<dict>"), strict, "<dict>"));
          },
          py::arg("d"), py::arg("strict") = true,
          "Reads a driveline from a dict with the keys of a [driveline] table (or a dict with a "
          "'driveline' key), checked exactly like a file.")
      .def_static("toml_of_dict", &DictToToml, py::arg("d"),
                  "The TOML text a dict is read as (line numbers in from_dict errors refer to it).")
      .def_property_readonly("source", [](const Driveline& d) { return d.source; })
      .def_property_readonly("segment_names",
                             [](const Driveline& d) { return d.input.driveline.segment_names; })
      .def_property_readonly("amb_names",
                             [](const Driveline& d) {
                               std::vector<std::string> names;
                               for (const auto& a : d.input.ambs) names.push_back(a.name);
                               return names;
                             })
      .def_property_readonly("num_dofs", [](const Driveline& d) { return d.model->num_dofs(); })
      .def_property_readonly("node_positions_m",
                             [](const Driveline& d) {
                               Eigen::VectorXd x(d.model->nodes().size());
                               for (std::size_t i = 0; i < d.model->nodes().size(); ++i) {
                                 x(static_cast<Eigen::Index>(i)) = d.model->nodes()[i].x_m;
                               }
                               return x;
                             })
      // Views into the immutable model, no copy: the array keeps the driveline alive.
      .def_property_readonly(
          "mass_matrix",
          [](const Driveline& d) -> const Eigen::MatrixXd& { return d.model->mass(); },
          py::return_value_policy::reference_internal, "M [kg, kg m^2] (read-only view)")
      .def_property_readonly(
          "stiffness_matrix",
          [](const Driveline& d) -> const Eigen::MatrixXd& { return d.model->stiffness(); },
          py::return_value_policy::reference_internal, "elastic K (read-only view)")
      .def_property_readonly(
          "damping_matrix",
          [](const Driveline& d) -> const Eigen::MatrixXd& { return d.model->damping(); },
          py::return_value_policy::reference_internal, "speed-independent damping (read-only view)")
      .def_property_readonly(
          "gyroscopic_matrix",
          [](const Driveline& d) -> const Eigen::MatrixXd& { return d.model->gyroscopic(); },
          py::return_value_policy::reference_internal, "G per unit spin speed (read-only view)")
      .def_property_readonly(
          "rotating_damping_matrix",
          [](const Driveline& d) -> const Eigen::MatrixXd& { return d.model->rotating_damping(); },
          py::return_value_policy::reference_internal, "K_rd per unit spin speed (read-only view)")
      .def(
          "matrices_at",
          [](const Driveline& d, double speed_rad_s) {
            model::SystemMatrices s = d.model->MatricesAt(speed_rad_s);
            // Moved into NumPy (the arrays own the buffers Eigen computed: no copy).
            return py::make_tuple(py::cast(std::move(s.mass)), py::cast(std::move(s.damping)),
                                  py::cast(std::move(s.stiffness)));
          },
          py::arg("speed_rad_s"), "(M, C(Omega), K(Omega)) at a spin speed.")
      .def(
          "translational_mass_kg",
          [](const Driveline& d, const std::string& axis) {
            const Eigen::VectorXd r = RigidTranslation(*d.model, DofByName(axis));
            return r.dot(d.model->mass() * r);
          },
          py::arg("axis") = "y",
          "r^T M r for the rigid translation r along an axis: the mass the FE model carries "
          "(shafts, disks, AMB rotors) [kg].")
      .def(
          "undamped_modes",
          [](const Driveline& d, int max_modes, double max_frequency_rad_s) {
            analysis::UndampedModesOptions o;
            o.max_modes = max_modes;
            o.max_frequency_rad_s = max_frequency_rad_s;
            analysis::UndampedModesResult r;
            {
              py::gil_scoped_release release;
              r = analysis::UndampedModes(*d.model, o);
            }
            if (r.status != analysis::Status::kSuccess) throw InputError(r.message);
            return py::make_tuple(py::cast(std::move(r.frequencies_rad_s)),
                                  py::cast(std::move(r.shapes)));
          },
          py::arg("max_modes") = 0, py::arg("max_frequency_rad_s") = 0.0,
          "Undamped, non-gyroscopic modes: (frequencies [rad/s] ascending, mass-normalised "
          "shapes as columns).")
      .def(
          "damped_modes",
          [](const Driveline& d, double speed_rad_s, int max_modes) {
            analysis::DampedModesOptions o;
            o.max_modes = max_modes;
            analysis::DampedModesResult r;
            {
              py::gil_scoped_release release;
              r = analysis::DampedModes(*d.model, speed_rad_s, o);
            }
            if (r.status != analysis::Status::kSuccess) throw InputError(r.message);
            py::list out;
            for (const auto& mode : r.modes) {
              py::dict md;
              md["eigenvalue"] = mode.eigenvalue;
              md["frequency_rad_s"] = mode.frequency_rad_s;
              md["damping_ratio"] = mode.damping_ratio;
              md["log_decrement"] = mode.log_decrement;
              md["whirl"] = std::string(analysis::ToString(mode.whirl));
              md["forward_index"] = mode.forward_index;
              out.append(md);
            }
            return out;
          },
          py::arg("speed_rad_s"), py::arg("max_modes") = 0,
          "Damped complex modes at a spin speed, ascending damped frequency.")
      .def(
          "campbell",
          [](const Driveline& d, const Eigen::VectorXd& speeds_rad_s, int num_branches,
             const std::vector<int>& orders, int threads) {
            analysis::CampbellOptions o;
            o.num_branches = num_branches;
            o.orders = orders;
            analysis::CampbellResult r;
            {
              py::gil_scoped_release release;
              r = analysis::CampbellDiagram(*d.model, speeds_rad_s, o,
                                            parallel::Parallelism{threads});
            }
            if (r.status != analysis::Status::kSuccess) throw InputError(r.message);
            const auto nb = static_cast<Eigen::Index>(r.branches.size());
            const Eigen::Index ns = r.speeds_rad_s.size();
            Eigen::MatrixXd f(nb, ns), zeta(nb, ns), fwd(nb, ns);
            for (Eigen::Index b = 0; b < nb; ++b) {
              f.row(b) = r.branches[b].frequency_rad_s.transpose();
              zeta.row(b) = r.branches[b].damping_ratio.transpose();
              fwd.row(b) = r.branches[b].forward_index.transpose();
            }
            py::list crit;
            for (const auto& c : r.critical_speeds) {
              py::dict cd;
              cd["branch"] = c.branch;
              cd["order"] = c.order;
              cd["speed_rad_s"] = c.speed_rad_s;
              cd["frequency_rad_s"] = c.frequency_rad_s;
              cd["whirl"] = std::string(analysis::ToString(c.whirl));
              cd["damping_ratio"] = c.damping_ratio;
              crit.append(cd);
            }
            py::dict out;
            out["speeds_rad_s"] = py::cast(std::move(r.speeds_rad_s));
            out["frequencies_rad_s"] = py::cast(std::move(f));
            out["damping_ratios"] = py::cast(std::move(zeta));
            out["forward_index"] = py::cast(std::move(fwd));
            out["critical_speeds"] = crit;
            out["message"] = r.message;
            return out;
          },
          py::arg("speeds_rad_s"), py::arg("num_branches") = 8,
          py::arg("orders") = std::vector<int>{1, 2}, py::arg("threads") = 1,
          "Campbell diagram (MAC-tracked branches): frequencies_rad_s and damping_ratios are "
          "branches x speeds; critical_speeds lists the crossings with the order lines.")
      .def(
          "evaluate",
          [](const Driveline& d, const std::vector<std::string>& names, const py::dict& settings) {
            const parametric::EvaluatorRegistry registry = parametric::BuiltinEvaluators();
            const parametric::EvaluatorSettings s = SettingsFrom(settings);
            for (const auto& n : names) registry.Get(n);  // unknown names: InputError
            parametric::Design design;
            design.driveline = d.input.driveline.baseline;
            // One evaluator at a time on a worker thread: Ctrl-C stops after the one under way
            // (an evaluator has no cancellation point of its own; a Floquet box runs to its end).
            const std::vector<parametric::NamedValue> values =
                RunInterruptible([&](const std::atomic<bool>* cancel) {
                  std::vector<parametric::NamedValue> out;
                  for (const std::string& n : names) {
                    if (cancel->load()) throw Cancelled();
                    const std::vector<parametric::NamedValue> one =
                        parametric::EvaluateAll(design, {n}, registry, s);
                    out.insert(out.end(), one.begin(), one.end());
                  }
                  return out;
                });
            py::dict out;
            for (const auto& v : values) out[py::str(v.name)] = ValueDict(v.value, v.unit);
            return out;
          },
          py::arg("names"), py::arg("settings") = py::dict(),
          "Evaluators by name at this driveline (design.evaluator_names()): "
          "{name: {value, ok, message, unit}}. settings: design_torque_N_m, "
          "temperature_deviations_K, speed_rad_s, damping_max_frequency_Hz, and the box of the "
          "Floquet evaluators (speeds_rad_s, torques_N_m, misalignments_rad, "
          "misalignment_plane_rad, refine_speeds, multiplier_tolerance; needs the file's [ncv] "
          "U-joint chain). Ctrl-C stops after the evaluator under way.");

  m.def(
      "evaluator_names",
      [] {
        const parametric::EvaluatorRegistry registry = parametric::BuiltinEvaluators();
        py::list out;
        for (const auto& n : registry.Names()) {
          const auto& info = registry.Get(n);
          out.append(py::make_tuple(info.name, info.unit, info.description));
        }
        return out;
      },
      "The evaluators by name: (name, SI unit, description).");
}

void RegisterDesign(py::module_& m) {
  py::class_<DesignView>(m, "DesignPoint",
                         "One design point of an optimisation, as a Python objective or "
                         "constraint sees it.")
      .def_readonly("variable_names", &DesignView::variable_names)
      .def_readonly("values", &DesignView::values, "the variables' values (SI), in order")
      .def(
          "evaluate",
          [](const DesignView& v, const std::string& name) {
            const parametric::EvaluatorInfo& info = v.registry->Get(name);
            // Other starts' Python callbacks may run meanwhile.
            py::gil_scoped_release release;
            return info.evaluate(v.design, *v.settings).value;
          },
          py::arg("name"), "The built-in evaluator `name` at this design (NaN if it failed).");

  m.def(
      "optimize_design",
      [](const Driveline& d, const std::vector<py::dict>& variables, const py::object& objective,
         const std::string& sense, const std::vector<py::dict>& constraints,
         const py::dict& settings, int starts, int max_evaluations, int threads,
         std::uint64_t seed) {
        auto problem = std::make_shared<parametric::DesignProblem>();
        problem->baseline.driveline = d.input.driveline.baseline;
        for (const auto& v : variables) problem->variables.push_back(VariableFrom(v));
        problem->settings = SettingsFrom(settings);
        DESIGN_THROW_UNLESS(sense == "minimize" || sense == "maximize",
                            "sense: \"minimize\" or \"maximize\", not \"" + sense + "\"");
        auto registry =
            std::make_shared<parametric::EvaluatorRegistry>(parametric::BuiltinEvaluators());
        auto state = std::make_shared<CallbackState>();
        std::vector<std::string> names;
        for (const auto& v : problem->variables) names.push_back(v.name);
        // A Python callable becomes one more named evaluator; the design it sees carries the
        // variable values ApplyDesign used (recovered from the design by BaselineValue).
        auto builtin =
            std::make_shared<const parametric::EvaluatorRegistry>(parametric::BuiltinEvaluators());
        auto shared_settings =
            std::make_shared<const parametric::EvaluatorSettings>(problem->settings);
        const std::vector<parametric::DesignVariable> vars = problem->variables;
        auto named = [&](const py::object& f, const std::string& fallback) -> std::string {
          if (py::isinstance<py::str>(f)) return f.cast<std::string>();
          const std::string name = "python:" + fallback;
          // Held through a shared pointer whose deleter takes the GIL: copies of the evaluator
          // (on any thread) then never touch Python reference counts without it.
          std::shared_ptr<py::object> fn(new py::object(f), [](py::object* o) {
            py::gil_scoped_acquire acquire;
            delete o;
          });
          parametric::EvaluatorInfo info;
          info.name = name;
          info.unit = "";
          info.description = "a Python function of the design";
          info.evaluate = [fn, names, vars, builtin, shared_settings, state](
                              const parametric::Design& design,
                              const parametric::EvaluatorSettings&) {
            DesignView view{design, builtin, shared_settings, names, {}};
            for (const auto& var : vars)
              view.values.push_back(parametric::BaselineValue(design, var));
            return CallPython(*fn, view, state.get());
          };
          registry->Add(std::move(info));
          return name;
        };
        problem->objective.evaluator = named(objective, "objective");
        problem->objective.sense =
            sense == "minimize" ? optimize::Sense::kMinimize : optimize::Sense::kMaximize;
        int k = 0;
        for (const auto& c : constraints) {
          parametric::DesignConstraint dc;
          const std::string label = "constraint" + std::to_string(k++);
          DESIGN_THROW_UNLESS(c.contains("evaluator"),
                              "constraints[" + std::to_string(k - 1) +
                                  "]: needs 'evaluator' (a name or a Python function)");
          dc.evaluator = named(c["evaluator"].cast<py::object>(), label);
          DESIGN_THROW_UNLESS(c.contains("min") != c.contains("max"),
                              "constraints[" + std::to_string(k - 1) + "]: give min or max");
          dc.type =
              c.contains("min") ? optimize::Bound::kGreaterEqual : optimize::Bound::kLessEqual;
          dc.bound = c.contains("min") ? c["min"].cast<double>() : c["max"].cast<double>();
          if (c.contains("scale")) dc.scale = c["scale"].cast<double>();
          problem->constraints.push_back(dc);
        }
        optimize::OptimizeOptions options;
        options.driver.max_evaluations = max_evaluations;
        options.multistart.num_starts = starts;
        options.multistart.seed = seed;
        options.parallelism = parallel::Parallelism{threads};
        const parametric::DesignSolution s = RunInterruptible([&](const std::atomic<bool>* cancel) {
          state->cancel = cancel;
          options.cancel = cancel;
          return parametric::SolveDesignProblem(*problem, *registry, options);
        });
        if (state->first_error) std::rethrow_exception(state->first_error);
        py::dict out;
        out["status_message"] = s.result.message;
        out["report"] = s.result.BriefReport();
        out["feasible"] = s.result.feasible;
        out["evaluations"] = s.result.evaluations;
        py::dict best;
        for (std::size_t i = 0; i < s.best_values.size(); ++i) {
          best[py::str(names[i])] = s.best_values[i];
        }
        out["best"] = best;
        py::dict at_best, at_baseline;
        for (const auto& v : s.at_best) at_best[py::str(v.name)] = v.value.value;
        for (const auto& v : s.at_baseline) at_baseline[py::str(v.name)] = v.value.value;
        out["at_best"] = at_best;
        out["at_baseline"] = at_baseline;
        return out;
      },
      py::arg("driveline"), py::arg("variables"), py::arg("objective"),
      py::arg("sense") = "minimize", py::arg("constraints") = std::vector<py::dict>{},
      py::arg("settings") = py::dict(), py::arg("starts") = 2, py::arg("max_evaluations") = 200,
      py::arg("threads") = 1, py::arg("seed") = 1,
      "The design layer's optimisation (NLopt COBYLA multistart): variables as dicts {name, "
      "kind, target, plies, lower, upper} in SI, an objective and constraints {evaluator, min | "
      "max} each an evaluator name or a Python function of a DesignPoint. Releases the GIL; "
      "Ctrl-C stops every start.");
}

}  // namespace design::python
