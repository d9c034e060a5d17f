// Floquet analysis of a user's periodic system (Fourier coefficients, uniform samples of A(t)
// or a Python callable A(t)), the AMB-NCV driveline's periodic closed loop at an operating point
// and its robust stability over a grid of operating points.

#include "design/floquet/floquet.h"

#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bindings.h"
#include "design/core/error.h"
#include "design/parallel/executor.h"
#include "design/robust/ncv_amb_driveline.h"
#include "design/robust/robust_stability.h"
#include "design/study/configuration_one.h"
#include "design/study/input.h"
#include "kinds/ncv_amb_input.h"

namespace design::python {
namespace {

constexpr double kPi = 3.14159265358979323846;

floquet::FloquetOptions OptionsFrom(double tolerance, const std::string& method, int fixed_steps) {
  floquet::FloquetOptions o;
  o.multiplier_tolerance = tolerance;
  o.fixed_steps = fixed_steps;
  if (!floquet::MethodFromName(method, &o.method)) {
    std::string names;
    for (const auto& n : floquet::MethodNames()) names += " " + n;
    throw InputError("method: \"" + method + "\" unknown; the methods:" + names);
  }
  std::string error;
  if (!o.IsValid(&error)) throw InputError("floquet options: " + error);
  return o;
}

const char* VerdictName(floquet::Verdict v) {
  switch (v) {
    case floquet::Verdict::kStable:
      return "stable";
    case floquet::Verdict::kUnstable:
      return "unstable";
    case floquet::Verdict::kMarginal:
      break;
  }
  return "marginal";
}

const char* StatusName(floquet::FloquetStatus s) {
  switch (s) {
    case floquet::FloquetStatus::kConverged:
      return "converged";
    case floquet::FloquetStatus::kVerdictDecided:
      return "verdict_decided";
    case floquet::FloquetStatus::kNotConverged:
      return "not_converged";
    case floquet::FloquetStatus::kFailed:
      break;
  }
  return "failed";
}

/// Trigonometric interpolation of N uniform samples A(k T / N), k = 0..N-1 (shape N x n x n):
/// the mean and the harmonics 1..floor((N-1)/2) (and the cosine at N/2 for even N). Exact for a
/// trigonometric polynomial of degree < N/2.
floquet::FourierMatrix FourierFromSamples(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& s) {
  DESIGN_THROW_UNLESS(s.ndim() == 3 && s.shape(1) == s.shape(2) && s.shape(0) >= 1,
                      "samples: expected an array of shape (N, n, n)");
  const auto count = static_cast<int>(s.shape(0));
  const auto n = static_cast<Eigen::Index>(s.shape(1));
  auto sample = [&](int k) {
    return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        s.data(k, 0, 0), n, n);
  };
  floquet::FourierMatrix f;
  f.mean = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < count; ++k) f.mean += sample(k);
  f.mean /= count;
  for (int h = 1; 2 * h <= count; ++h) {
    floquet::MatrixHarmonic harmonic;
    harmonic.order = h;
    harmonic.sine = Eigen::MatrixXd::Zero(n, n);
    harmonic.cosine = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < count; ++k) {
      const double phase = 2.0 * kPi * h * k / count;
      harmonic.cosine += std::cos(phase) * sample(k);
      harmonic.sine += std::sin(phase) * sample(k);
    }
    const bool nyquist = 2 * h == count;
    harmonic.cosine *= (nyquist ? 1.0 : 2.0) / count;
    harmonic.sine *= nyquist ? 0.0 : 2.0 / count;
    f.harmonics.push_back(std::move(harmonic));
  }
  return f;
}

using Harmonics = std::vector<std::tuple<int, Eigen::MatrixXd, Eigen::MatrixXd>>;

floquet::FourierMatrix FourierFrom(const Eigen::MatrixXd& mean, const Harmonics& h) {
  floquet::FourierMatrix f;
  f.mean = mean;
  for (const auto& [order, sine, cosine] : h) f.harmonics.push_back({order, sine, cosine});
  return f;
}

/// The Python face of a FloquetResult: the result is kept whole and its monodromy is handed to
/// NumPy as a view (the array keeps this object alive).
struct Result {
  floquet::FloquetResult r;
};

py::object Analyze(const floquet::PeriodicSystem& system, const floquet::FloquetOptions& o) {
  auto out = std::make_shared<Result>();
  {
    py::gil_scoped_release release;
    out->r = floquet::AnalyzeFloquet(system, o);
  }
  return py::cast(out);
}

py::dict PointDict(const robust::DrivelineOperatingPoint& p) {
  py::dict d;
  d["speed_rad_s"] = p.speed_rad_s;
  d["load_torque_N_m"] = p.load_torque_N_m;
  d["misalignment_v_rad"] = p.misalignment_v_rad;
  d["misalignment_w_rad"] = p.misalignment_w_rad;
  d["temperature_deviation_K"] = p.temperature_deviation_K;
  return d;
}

robust::DrivelineOperatingPoint PointFrom(const py::dict& d) {
  robust::DrivelineOperatingPoint p;
  for (auto item : d) {
    const std::string k = py::str(item.first);
    const double v = item.second.cast<double>();
    if (k == "speed_rad_s") {
      p.speed_rad_s = v;
    } else if (k == "load_torque_N_m") {
      p.load_torque_N_m = v;
    } else if (k == "misalignment_v_rad") {
      p.misalignment_v_rad = v;
    } else if (k == "misalignment_w_rad") {
      p.misalignment_w_rad = v;
    } else if (k == "temperature_deviation_K") {
      p.temperature_deviation_K = v;
    } else {
      throw InputError("point." + k +
                       ": unknown key; known keys: speed_rad_s, load_torque_N_m, "
                       "misalignment_v_rad, misalignment_w_rad, temperature_deviation_K");
    }
  }
  DESIGN_THROW_UNLESS(p.speed_rad_s >= 0, "point.speed_rad_s: must be >= 0");
  return p;
}

robust::OperatingBox BoxFrom(const py::dict& d) {
  robust::OperatingBox b;
  for (auto item : d) {
    const std::string k = py::str(item.first);
    if (k == "speeds_rad_s") {
      b.speeds_rad_s = item.second.cast<std::vector<double>>();
    } else if (k == "torques_N_m") {
      b.torques_N_m = item.second.cast<std::vector<double>>();
    } else if (k == "misalignments_rad") {
      b.misalignments_rad = item.second.cast<std::vector<double>>();
    } else if (k == "temperature_deviations_K") {
      b.temperature_deviations_K = item.second.cast<std::vector<double>>();
    } else if (k == "misalignment_plane_rad") {
      b.misalignment_plane_rad = item.second.cast<double>();
    } else {
      throw InputError("box." + k +
                       ": unknown key; known keys: speeds_rad_s, torques_N_m, misalignments_rad, "
                       "temperature_deviations_K, misalignment_plane_rad");
    }
  }
  std::string error;
  if (!b.IsValid(&error)) throw InputError("box: " + error);
  return b;
}

/// The AMB-NCV driveline and the controller it came with.
struct NcvDriveline {
  std::shared_ptr<const robust::NcvAmbDriveline> model;
  control::AxisControllerOptions controller;
  std::optional<robust::OperatingBox> box;  ///< the study file's [box], if any
};

control::AxisControllerOptions Gains(const NcvDriveline& d, const py::object& kp,
                                     const py::object& kd, const py::object& ki) {
  control::AxisControllerOptions c = d.controller;
  if (!kp.is_none()) c.pid.kp_A_m = kp.cast<double>();
  if (!kd.is_none()) c.pid.kd_A_s_m = kd.cast<double>();
  if (!ki.is_none()) c.pid.ki_A_m_s = ki.cast<double>();
  std::string error;
  if (!c.IsValid(&error)) throw InputError("controller: " + error);
  return c;
}

py::dict RobustDict(const robust::RobustStabilityResult& r, const robust::OperatingBox& box) {
  py::dict d;
  d["index"] = r.index;
  d["robustly_stable"] = r.robustly_stable;
  d["worst_exponent_per_s"] = r.worst_exponent_per_s;
  d["worst_point"] = PointDict(box.Point(r.worst_point));
  d["worst_point_index"] = r.worst_point;
  d["unstable_count"] = r.unstable_count;
  d["unconverged"] = r.unconverged;
  // Exponents as a (temperature, misalignment, torque, speed) array: speed varies fastest.
  py::array_t<double> e({box.temperature_deviations_K.size(), box.misalignments_rad.size(),
                         box.torques_N_m.size(), box.speeds_rad_s.size()});
  std::copy(r.exponents_per_s.begin(), r.exponents_per_s.end(), e.mutable_data());
  d["exponents_per_s"] = e;
  d["speeds_rad_s"] = box.speeds_rad_s;
  d["torques_N_m"] = box.torques_N_m;
  d["misalignments_rad"] = box.misalignments_rad;
  d["temperature_deviations_K"] = box.temperature_deviations_K;
  return d;
}

}  // namespace

void RegisterFloquet(py::module_& m) {
  py::class_<floquet::PeriodicSystem>(
      m, "PeriodicSystem",
      "E(t) x' = A(t) x with period T, A (and E) as Fourier series: M(t) = M0 + sum_k S_k "
      "sin(k w t) + C_k cos(k w t), w = 2 pi / T.")
      .def(py::init([](double period_s, const Eigen::MatrixXd& mean, const Harmonics& h,
                       const std::optional<Eigen::MatrixXd>& e_mean, const Harmonics& e_h) {
             floquet::PeriodicSystem s;
             s.period_s = period_s;
             s.A = FourierFrom(mean, h);
             if (e_mean) {
               s.E = FourierFrom(*e_mean, e_h);
             } else if (!e_h.empty()) {
               throw InputError("PeriodicSystem: E_harmonics given without E_mean");
             }
             std::string error;
             if (!s.IsValid(&error)) throw InputError("PeriodicSystem: " + error);
             return s;
           }),
           py::arg("period_s"), py::arg("mean"), py::arg("harmonics") = Harmonics{},
           py::arg("E_mean") = py::none(), py::arg("E_harmonics") = Harmonics{},
           "harmonics: [(k, S_k, C_k), ...] (empty matrices for zero); E_mean, E_harmonics: "
           "the descriptor E(t) likewise (identity when absent), invertible for all t.")
      .def_static(
          "from_samples",
          [](double period_s,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& samples) {
            floquet::PeriodicSystem s;
            s.period_s = period_s;
            s.A = FourierFromSamples(samples);
            std::string error;
            if (!s.IsValid(&error)) throw InputError("PeriodicSystem: " + error);
            return s;
          },
          py::arg("period_s"), py::arg("samples"),
          "A(t) from N uniform samples A(k T/N), shape (N, n, n), by trigonometric "
          "interpolation (exact for a trigonometric polynomial of degree < N/2).")
      .def_readonly("period_s", &floquet::PeriodicSystem::period_s)
      .def_property_readonly("num_states", &floquet::PeriodicSystem::num_states)
      .def_property_readonly("mean", [](const floquet::PeriodicSystem& s) { return s.A.mean; })
      .def_property_readonly("harmonics",
                             [](const floquet::PeriodicSystem& s) {
                               py::list out;
                               for (const auto& h : s.A.harmonics) {
                                 out.append(py::make_tuple(h.order, h.sine, h.cosine));
                               }
                               return out;
                             })
      .def_property_readonly("has_descriptor",
                             [](const floquet::PeriodicSystem& s) { return s.E.has_value(); })
      .def(
          "A",
          [](const floquet::PeriodicSystem& s, double t_s) {
            Eigen::MatrixXd out(s.A.mean.rows(), s.A.mean.cols());
            s.A.EvaluateAtPhase(2.0 * kPi * t_s / s.period_s, out);
            return out;
          },
          py::arg("t_s"), "A(t).");

  py::class_<Result, std::shared_ptr<Result>>(m, "FloquetResult")
      .def_property_readonly("status", [](const Result& r) { return StatusName(r.r.status); })
      .def_property_readonly("verdict", [](const Result& r) { return VerdictName(r.r.verdict); })
      .def_property_readonly("message", [](const Result& r) { return r.r.message; })
      .def_property_readonly("spectral_radius", [](const Result& r) { return r.r.spectral_radius; })
      .def_property_readonly("max_real_exponent_per_s",
                             [](const Result& r) { return r.r.max_real_exponent_per_s; })
      .def_property_readonly("steps", [](const Result& r) { return r.r.steps; })
      .def_property_readonly("estimated_multiplier_error",
                             [](const Result& r) { return r.r.estimated_multiplier_error; })
      .def_property_readonly(
          "monodromy", [](const Result& r) -> const Eigen::MatrixXd& { return r.r.monodromy; },
          py::return_value_policy::reference_internal,
          "Phi(T), a read-only view into the result (no copy)")
      .def_property_readonly("multipliers",
                             [](const Result& r) {
                               Eigen::VectorXcd v(r.r.multipliers.size());
                               for (std::size_t i = 0; i < r.r.multipliers.size(); ++i) {
                                 v(static_cast<Eigen::Index>(i)) = r.r.multipliers[i].multiplier;
                               }
                               return v;
                             })
      .def_property_readonly("exponents_per_s",
                             [](const Result& r) {
                               Eigen::VectorXcd v(r.r.multipliers.size());
                               for (std::size_t i = 0; i < r.r.multipliers.size(); ++i) {
                                 v(static_cast<Eigen::Index>(i)) =
                                     r.r.multipliers[i].exponent_per_s;
                               }
                               return v;
                             })
      .def("brief_report", [](const Result& r) { return r.r.BriefReport(); })
      .def("__repr__", [](const Result& r) { return "<FloquetResult " + r.r.BriefReport() + ">"; });

  m.def(
      "floquet",
      [](const floquet::PeriodicSystem& system, double tolerance, const std::string& method,
         int fixed_steps) { return Analyze(system, OptionsFrom(tolerance, method, fixed_steps)); },
      py::arg("system"), py::arg("multiplier_tolerance") = 1e-8, py::arg("method") = "automatic",
      py::arg("fixed_steps") = 0,
      "Floquet analysis of a PeriodicSystem: multipliers, exponents (s^-1), verdict, margin.");

  m.def(
      "floquet_callable",
      [](const py::function& a_of_t, int num_states, double period_s, double tolerance,
         const std::string& method, int fixed_steps, const std::optional<Eigen::MatrixXd>& mean_a) {
        const floquet::FloquetOptions o = OptionsFrom(tolerance, method, fixed_steps);
        floquet::CallablePeriodicSystem system;
        system.period_s = period_s;
        system.num_states = num_states;
        system.mean_A = mean_a;
        auto result = std::make_shared<Result>();
        result->r = RunInterruptible([&](const std::atomic<bool>* cancel) {
          system.evaluate = [&a_of_t, cancel, num_states](double t, Eigen::Ref<Eigen::MatrixXd>,
                                                          Eigen::Ref<Eigen::MatrixXd> a) {
            if (cancel->load()) throw Cancelled();
            py::gil_scoped_acquire acquire;
            const Eigen::MatrixXd value = a_of_t(t).cast<Eigen::MatrixXd>();
            if (value.rows() != num_states || value.cols() != num_states) {
              throw InputError("A(t): the function returned a " + std::to_string(value.rows()) +
                               " x " + std::to_string(value.cols()) + " matrix, expected " +
                               std::to_string(num_states) + " x " + std::to_string(num_states));
            }
            a = value;
          };
          std::string error;
          if (!system.IsValid(&error)) throw InputError("floquet_callable: " + error);
          const floquet::PreparedSystem prepared(system);
          floquet::FloquetWorkspace workspace(prepared);
          return floquet::AnalyzeFloquet(prepared, o, &workspace);
        });
        return result;
      },
      py::arg("A"), py::arg("num_states"), py::arg("period_s"),
      py::arg("multiplier_tolerance") = 1e-8, py::arg("method") = "automatic",
      py::arg("fixed_steps") = 0, py::arg("mean_A") = py::none(),
      "Floquet analysis of x' = A(t) x with A a Python function of t [s] returning an n x n "
      "array. The integration runs with the GIL released (taken per call of A); Ctrl-C stops "
      "it.");
}

void RegisterRobust(py::module_& m) {
  py::class_<NcvDriveline, std::shared_ptr<NcvDriveline>>(
      m, "NcvAmbDriveline",
      "A driveline on AMBs with U-joint couplings as a linear periodic closed loop (thesis "
      "Ch. 4): the reduced model of robust::NcvAmbDriveline.")
      .def_static(
          "configuration_one",
          [](int num_modes) {
            robust::NcvAmbDrivelineSpec spec = study::ConfigurationOneSpec();
            spec.num_modes = num_modes;
            auto d = std::make_shared<NcvDriveline>();
            py::gil_scoped_release release;
            d->model = std::make_shared<const robust::NcvAmbDriveline>(spec);
            return d;
          },
          py::arg("num_modes") = 20,
          "Configuration I of thesis Ch. 4 (Tables 4.1-4.3), Table 4.5 PID gains.")
      .def_static(
          "from_study",
          [](const std::string& path) {
            auto d = std::make_shared<NcvDriveline>();
            py::gil_scoped_release release;
            const study::StudyInput in = study::StudyInput::Load(path);
            const study::Table root = in.Root();
            const robust::NcvAmbDrivelineSpec spec =
                study::ReadNcvAmbDriveline(root, &d->controller);
            if (root.Has("box")) {
              bool refine = true;
              d->box = study::ReadOperatingBox(root.Subtable("box"), &refine);
            }
            d->model = std::make_shared<const robust::NcvAmbDriveline>(spec);
            return d;
          },
          py::arg("path"),
          "The driveline, controller and [box] of an amb_ncv_robust / pid_optimization study "
          "file (other tables are not read).")
      .def_property_readonly("num_modes",
                             [](const NcvDriveline& d) { return d.model->num_modes(); })
      .def_property_readonly("controller",
                             [](const NcvDriveline& d) {
                               py::dict c;
                               c["kp_A_m"] = d.controller.pid.kp_A_m;
                               c["kd_A_s_m"] = d.controller.pid.kd_A_s_m;
                               c["ki_A_m_s"] = d.controller.pid.ki_A_m_s;
                               return c;
                             })
      .def_property_readonly("box",
                             [](const NcvDriveline& d) -> py::object {
                               if (!d.box) return py::none();
                               py::dict b;
                               b["speeds_rad_s"] = d.box->speeds_rad_s;
                               b["torques_N_m"] = d.box->torques_N_m;
                               b["misalignments_rad"] = d.box->misalignments_rad;
                               b["temperature_deviations_K"] = d.box->temperature_deviations_K;
                               b["misalignment_plane_rad"] = d.box->misalignment_plane_rad;
                               return b;
                             })
      .def_property_readonly(
          "basis_frequencies_rad_s",
          [](const NcvDriveline& d) -> const Eigen::VectorXd& {
            return d.model->basis_frequencies_rad_s();
          },
          py::return_value_policy::reference_internal)
      .def(
          "closed_loop",
          [](const NcvDriveline& d, const py::dict& point, const py::object& kp,
             const py::object& kd, const py::object& ki) {
            const robust::DrivelineOperatingPoint p = PointFrom(point);
            const control::AmbFeedback feedback =
                control::UniformFeedback(d.model->ambs(), Gains(d, kp, kd, ki));
            py::gil_scoped_release release;
            return robust::ClosedLoopSystem(d.model->Plant(p, d.model->Kinematics(p)), feedback);
          },
          py::arg("point"), py::arg("kp_A_m") = py::none(), py::arg("kd_A_s_m") = py::none(),
          py::arg("ki_A_m_s") = py::none(),
          "The periodic closed loop E(t) x' = A(t) x (period pi/Omega) at an operating point "
          "{speed_rad_s, load_torque_N_m, misalignment_v_rad, misalignment_w_rad, "
          "temperature_deviation_K} under PID gains (default: the driveline's controller).")
      .def(
          "point_stability",
          [](const NcvDriveline& d, const py::dict& point, const py::object& kp,
             const py::object& kd, const py::object& ki, double tolerance) {
            const robust::DrivelineOperatingPoint p = PointFrom(point);
            const control::AmbFeedback feedback =
                control::UniformFeedback(d.model->ambs(), Gains(d, kp, kd, ki));
            floquet::FloquetOptions o;
            o.multiplier_tolerance = tolerance;
            robust::PointStability s;
            {
              py::gil_scoped_release release;
              robust::StabilityWorkspace ws;
              s = robust::EvaluatePointStability(d.model->Plant(p, d.model->Kinematics(p)),
                                                 feedback, o, &ws);
            }
            py::dict out;
            out["verdict"] = VerdictName(s.verdict);
            out["max_real_exponent_per_s"] = s.max_real_exponent_per_s;
            out["spectral_radius"] = s.spectral_radius;
            out["periodic"] = s.periodic;
            out["converged"] = s.converged;
            out["steps"] = s.steps;
            return out;
          },
          py::arg("point"), py::arg("kp_A_m") = py::none(), py::arg("kd_A_s_m") = py::none(),
          py::arg("ki_A_m_s") = py::none(), py::arg("multiplier_tolerance") = 1e-6,
          "Floquet stability of the closed loop at one operating point (at zero speed the "
          "frozen-angle worst case).")
      .def(
          "robust_stability",
          [](const NcvDriveline& d, const py::object& box_arg, const py::object& kp,
             const py::object& kd, const py::object& ki, bool refine_speeds, double tolerance,
             int threads) {
            robust::OperatingBox box;
            if (box_arg.is_none()) {
              DESIGN_THROW_UNLESS(d.box.has_value(),
                                  "box: this driveline has no [box]; give one as a dict");
              box = *d.box;
            } else {
              box = BoxFrom(box_arg.cast<py::dict>());
            }
            const control::AmbFeedback feedback =
                control::UniformFeedback(d.model->ambs(), Gains(d, kp, kd, ki));
            floquet::FloquetOptions o;
            o.multiplier_tolerance = tolerance;
            const parallel::Parallelism parallelism{threads};
            auto [result, used] = RunInterruptible([&](const std::atomic<bool>* cancel) {
              robust::OperatingBox b = box;
              if (refine_speeds) {
                b.speeds_rad_s =
                    robust::RefineSpeedsAtCombinations(*d.model, feedback, b.speeds_rad_s);
              }
              const robust::OperatingBoxKinematics kin =
                  robust::ComputeBoxKinematics(*d.model, b, parallelism);
              // The loop of robust::EvaluateRobustStabilityParallel, with the cancel flag.
              const std::size_t n = b.size();
              std::vector<robust::PointStability> points(n);
              const parallel::ParallelForSummary summary =
                  parallel::ParallelFor<robust::StabilityWorkspace>(
                      parallelism, n, [] { return robust::StabilityWorkspace{}; },
                      [&](std::size_t i, robust::StabilityWorkspace& ws) {
                        points[i] = robust::EvaluatePointStability(
                            d.model->Plant(b.Point(i), kin.cases[b.CaseOf(i)]), feedback, o, &ws);
                      },
                      cancel);
              if (summary.cancelled) throw Cancelled();
              std::vector<double> exponents(n);
              std::vector<bool> stable(n);
              int unconverged = 0;
              for (std::size_t i = 0; i < n; ++i) {
                exponents[i] = points[i].max_real_exponent_per_s;
                stable[i] = points[i].verdict == floquet::Verdict::kStable;
                if (!points[i].converged) ++unconverged;
              }
              robust::RobustStabilityResult r =
                  robust::SummarizeRobustStability(b, std::move(exponents), stable);
              r.unconverged = unconverged;
              return std::make_pair(r, b);
            });
            return RobustDict(result, used);
          },
          py::arg("box") = py::none(), py::arg("kp_A_m") = py::none(),
          py::arg("kd_A_s_m") = py::none(), py::arg("ki_A_m_s") = py::none(),
          py::arg("refine_speeds") = true, py::arg("multiplier_tolerance") = 1e-6,
          py::arg("threads") = 1,
          "Robust stability over a grid (thesis Eq. 4.26-4.29): the Floquet verdict at every "
          "point, the index S, the worst exponent and where; exponents_per_s shaped "
          "(temperature, misalignment, torque, speed). Speeds refined at the design's "
          "combination speeds unless refine_speeds is False. Releases the GIL; Ctrl-C stops.")
      .def(
          "gain_map",
          [](const NcvDriveline& d, const std::vector<double>& kp, const std::vector<double>& kd,
             const py::object& box_arg, const py::object& ki, bool verdict_only, bool refine_speeds,
             double tolerance, long long hint, int threads) {
            DESIGN_THROW_UNLESS(!kp.empty() && !kd.empty(), "kp_A_m, kd_A_s_m: non-empty lists");
            const robust::OperatingBox box =
                box_arg.is_none()
                    ? (d.box ? *d.box
                             : throw InputError("box: this driveline has no [box]; give one"))
                    : BoxFrom(box_arg.cast<py::dict>());
            const control::AxisControllerOptions base = Gains(d, py::none(), py::none(), ki);
            floquet::FloquetOptions o;
            o.multiplier_tolerance = tolerance;
            const parallel::Parallelism parallelism{threads};
            const std::size_t rows = kp.size(), cols = kd.size();
            struct Cell {
              double index, worst, robust, evaluated;
            };
            const std::vector<Cell> cells = RunInterruptible([&](const std::atomic<bool>* cancel) {
              const robust::OperatingBoxKinematics kin =
                  robust::ComputeBoxKinematics(*d.model, box, parallelism);
              std::vector<Cell> out(rows * cols);
              // As the amb_ncv_robust study's map: each design over its own box (speeds refined
              // at its combination speeds), verdicts first, the same hint for every design.
              const parallel::ParallelForSummary summary =
                  parallel::ParallelFor<robust::StabilityWorkspace>(
                      parallelism, rows * cols, [] { return robust::StabilityWorkspace{}; },
                      [&](std::size_t k, robust::StabilityWorkspace& ws) {
                        control::AxisControllerOptions c = base;
                        c.pid.kp_A_m = kp[k / cols];
                        c.pid.kd_A_s_m = kd[k % cols];
                        const control::AmbFeedback fb =
                            control::UniformFeedback(d.model->ambs(), c);
                        const robust::OperatingBoxKinematics own = robust::DesignBoxKinematics(
                            *d.model, fb, kin,
                            refine_speeds ? box.speeds_rad_s : std::vector<double>{});
                        robust::RobustStabilityOptions ro;
                        ro.floquet = o;
                        ro.decide_verdicts_first = true;
                        ro.stop_at_first_unstable = verdict_only;
                        ro.first_point_hint =
                            hint < 0 ? static_cast<std::size_t>(-1)
                                     : robust::CorrespondingPoint(
                                           kin.box, static_cast<std::size_t>(hint), own.box);
                        const robust::RobustStabilityResult r =
                            robust::EvaluateRobustStability(*d.model, own, fb, ro, &ws);
                        const double nan = std::nan("");
                        out[k] = {r.complete ? r.index : nan,
                                  r.complete ? r.worst_exponent_per_s : nan,
                                  r.robustly_stable ? 1.0 : 0.0, static_cast<double>(r.evaluated)};
                      },
                      cancel);
              if (summary.cancelled) throw Cancelled();
              return out;
            });
            const auto r = static_cast<Eigen::Index>(rows), c = static_cast<Eigen::Index>(cols);
            Eigen::MatrixXd index(r, c), worst(r, c), points(r, c);
            Eigen::MatrixXi robust_cells(r, c);
            for (std::size_t k = 0; k < cells.size(); ++k) {
              const auto i = static_cast<Eigen::Index>(k / cols),
                         j = static_cast<Eigen::Index>(k % cols);
              index(i, j) = cells[k].index;
              worst(i, j) = cells[k].worst;
              robust_cells(i, j) = static_cast<int>(cells[k].robust);
              points(i, j) = cells[k].evaluated;
            }
            py::dict out;
            out["kp_A_m"] = kp;
            out["kd_A_s_m"] = kd;
            out["index"] = py::cast(std::move(index));
            out["worst_exponent_per_s"] = py::cast(std::move(worst));
            out["robust"] = py::cast(std::move(robust_cells));
            out["points_evaluated"] = py::cast(std::move(points));
            return out;
          },
          py::arg("kp_A_m"), py::arg("kd_A_s_m"), py::arg("box") = py::none(),
          py::arg("ki_A_m_s") = py::none(), py::arg("verdict_only") = false,
          py::arg("refine_speeds") = true, py::arg("multiplier_tolerance") = 1e-6,
          py::arg("first_point_hint") = -1, py::arg("threads") = 1,
          "Robust stability over (k_p, k_d) (thesis Fig. 4.3): S, the worst exponent and the "
          "verdict of every design over its own box (rows k_p, columns k_d); verdict_only stops "
          "each design at its first unstable point (S and the margin then NaN where not "
          "robust). Designs run in parallel; Ctrl-C stops.");
}

}  // namespace design::python
