// The compiled part of the `design` Python package (design._design): the study-file edge
// (validate, run), materials and laminates, and the registration of the other parts. The
// package's __init__.py wraps a study run's output folder into typed results (results.json as
// a dict, CSV tables as NumPy arrays) and adds the reader of ROSS rotor files.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "design/core/error.h"
#include "design/core/version.h"
#include "design/material/lamination.h"
#include "design/material/layup.h"
#include "design/material/reference_data.h"
#include "design/study/progress.h"
#include "design/study/runner.h"

namespace design::python {
namespace {

py::dict ModuliDict(const material::EquivalentModuli& m) {
  py::dict d;
  d["axial_modulus_Pa"] = m.axial_modulus_Pa;
  d["hoop_modulus_Pa"] = m.hoop_modulus_Pa;
  d["shear_modulus_Pa"] = m.shear_modulus_Pa;
  d["axial_hoop_poisson"] = m.axial_hoop_poisson;
  return d;
}

}  // namespace

void RegisterStudy(py::module_& m) {
  m.def(
      "study_kinds", [] { return study::BuiltinStudies().names(); },
      "The study kinds shipped with the toolkit (`design list`).");

  m.def(
      "validate_study",
      [](const std::string& path) {
        const study::StudyRegistry registry = study::BuiltinStudies();
        study::ValidatedStudy v = [&] {
          py::gil_scoped_release release;
          return study::ValidateStudyFile(registry, path);
        }();
        py::dict d;
        d["file"] = v.file;
        d["kind"] = v.kind;
        d["title"] = v.title;
        d["hash"] = v.input.Hash();
        d["files"] = v.input.Files();
        return d;
      },
      py::arg("path"),
      "Loads and validates a study file (`design validate`): every key checked, nothing "
      "computed. Raises design.InputError with file:line:column, key and what is allowed.");

  m.def(
      "_run_study",
      [](const std::string& path, const std::string& out_dir, int threads, bool plots,
         bool resume) {
        study::RunOptions options;
        options.output_dir = out_dir;
        options.parallelism.num_threads = threads;
        options.resume = resume;
        options.plots.enabled = plots;
        const study::RunReport report = RunInterruptible([&](const std::atomic<bool>* cancel) {
          const study::StudyRegistry registry = study::BuiltinStudies();
          study::SilentProgress progress;
          return study::RunStudyFile(registry, path, options, progress, cancel);
        });
        py::dict d;
        d["complete"] = report.status.code == study::StudyStatus::Code::kComplete;
        d["message"] = report.status.message;
        d["results_json"] = report.results_json;
        d["wall_time_s"] = report.wall_time_s;
        return d;
      },
      py::arg("path"), py::arg("out_dir"), py::arg("threads") = 1, py::arg("plots") = false,
      py::arg("resume") = false,
      "Validates and runs a study into out_dir (`design run`); releases the GIL, Ctrl-C stops "
      "it as SIGINT stops the CLI (journals kept, KeyboardInterrupt raised).");
}

void RegisterMaterial(py::module_& m) {
  py::class_<material::OrthotropicPly>(m, "OrthotropicPly",
                                       "A unidirectional ply in its principal axes (SI).")
      .def(py::init([](double density_kg_m3, double longitudinal_modulus_Pa,
                       double transverse_modulus_Pa, double in_plane_shear_modulus_Pa,
                       double major_poisson_ratio, double longitudinal_loss_factor,
                       double transverse_loss_factor, double shear_loss_factor) {
             material::OrthotropicPly p;
             p.density_kg_m3 = density_kg_m3;
             p.longitudinal_modulus_Pa = longitudinal_modulus_Pa;
             p.transverse_modulus_Pa = transverse_modulus_Pa;
             p.in_plane_shear_modulus_Pa = in_plane_shear_modulus_Pa;
             p.major_poisson_ratio = major_poisson_ratio;
             p.longitudinal_loss_factor = longitudinal_loss_factor;
             p.transverse_loss_factor = transverse_loss_factor;
             p.shear_loss_factor = shear_loss_factor;
             std::string error;
             if (!p.IsValid(&error)) throw InputError("OrthotropicPly: " + error);
             return p;
           }),
           py::kw_only(), py::arg("density_kg_m3"), py::arg("longitudinal_modulus_Pa"),
           py::arg("transverse_modulus_Pa"), py::arg("in_plane_shear_modulus_Pa"),
           py::arg("major_poisson_ratio"), py::arg("longitudinal_loss_factor") = 0.0,
           py::arg("transverse_loss_factor") = 0.0, py::arg("shear_loss_factor") = 0.0)
      .def_readonly("density_kg_m3", &material::OrthotropicPly::density_kg_m3)
      .def_readonly("longitudinal_modulus_Pa", &material::OrthotropicPly::longitudinal_modulus_Pa)
      .def_readonly("transverse_modulus_Pa", &material::OrthotropicPly::transverse_modulus_Pa)
      .def_readonly("in_plane_shear_modulus_Pa",
                    &material::OrthotropicPly::in_plane_shear_modulus_Pa)
      .def_readonly("major_poisson_ratio", &material::OrthotropicPly::major_poisson_ratio);

  m.def("fmc_ply", &material::reference::FmcPly, "The FMC ply of thesis Table 5.1.");
  m.def("fmc_angles_rad", &material::reference::FmcPlyAnglesRad,
        "The Table 5.1 layup's angles, inner to outer [rad].");
  m.def("fmc_ply_thickness_m", &material::reference::FmcPlyThickness_m);

  m.def(
      "analyze_laminate",
      [](const material::OrthotropicPly& ply, const std::vector<double>& angles_rad,
         double ply_thickness_m) {
        const material::LaminateAnalysis a =
            material::AnalyzeLaminate(material::MakeLayup(ply, angles_rad, ply_thickness_m));
        py::dict d;
        d["A"] = Eigen::Matrix3d(a.stiffness.A);
        d["B"] = Eigen::Matrix3d(a.stiffness.B);
        d["D"] = Eigen::Matrix3d(a.stiffness.D);
        d["thickness_m"] = a.stiffness.thickness_m;
        d["membrane"] = ModuliDict(a.membrane);
        d["free_curvature"] = ModuliDict(a.free_curvature);
        d["density_kg_m3"] = a.density_kg_m3;
        d["symmetric"] = a.couplings.symmetric;
        d["balanced"] = a.couplings.balanced;
        d["extension_bending"] = a.couplings.extension_bending;
        d["extension_shear"] = a.couplings.extension_shear;
        d["bending_twist"] = a.couplings.bending_twist;
        return d;
      },
      py::arg("ply"), py::arg("angles_rad"), py::arg("ply_thickness_m"),
      "Classical lamination theory of a tube wall of identical plies (angles inner to outer): "
      "A, B, D, the equivalent moduli with curvatures held (membrane, thesis Eq. F.5) and free, "
      "density and couplings.");
}

}  // namespace design::python

PYBIND11_MODULE(_design, m) {
  namespace py = pybind11;
  using namespace design::python;
  m.doc() = "design: robust design of actively controlled drivelines on magnetic bearings";
  // Bad input: the library's InputError (and the study edge's StudyFileError, whose message
  // reads "file:line:col: error: key: ...") arrives as design.InputError, a ValueError.
  static py::exception<design::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const design::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const Cancelled&) {
      PyErr_SetString(PyExc_KeyboardInterrupt, "design: interrupted");
    }
  });
  m.def("version", [] { return design::Version() + " (git " + design::GitRevision() + ")"; });
  RegisterStudy(m);
  RegisterMaterial(m);
  RegisterModel(m);
  RegisterFloquet(m);
  RegisterRobust(m);
  RegisterDesign(m);
}
