#pragma once
// Shared by the translation units of the `design` Python module: long calls on a worker thread
// with Ctrl-C watched on the Python main thread, and the registration functions of each part.

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>

namespace design::python {

namespace py = pybind11;

/// Thrown inside a worker (a Python callback saw the cancel flag) to unwind the library call.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("design: interrupted") {}
};

/// Runs `work(cancel)` on a worker thread with the GIL released, while the calling (Python)
/// thread wakes every 20 ms, takes the GIL for a moment and asks Python whether a signal
/// arrived (PyErr_CheckSignals: Ctrl-C runs the KeyboardInterrupt handler there). On a signal
/// the cancel flag is set — the library stops where it watches the flag (study runs, sweeps,
/// optimisers) and Python callbacks stop at their next call — and once the worker has returned
/// the Python exception is raised. Why a worker thread: signals are delivered to the main
/// thread only, and the library's long loops must not hold the GIL (Python callbacks from its
/// worker threads take it themselves).
template <class Work>
auto RunInterruptible(Work&& work) {
  using Result = std::invoke_result_t<Work&, const std::atomic<bool>*>;
  std::atomic<bool> cancel{false};
  std::atomic<bool> done{false};
  std::optional<Result> result;
  std::exception_ptr error;
  PyObject *type = nullptr, *value = nullptr, *traceback = nullptr;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(work(&cancel));
      } catch (...) {
        error = std::current_exception();
      }
      done.store(true);
    });
    while (!done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (type == nullptr) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) {
          PyErr_Fetch(&type, &value, &traceback);
          cancel.store(true);
        }
      }
    }
    worker.join();
  }
  if (type != nullptr) {
    PyErr_Restore(type, value, traceback);
    throw py::error_already_set();
  }
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

void RegisterStudy(py::module_& m);
void RegisterMaterial(py::module_& m);
void RegisterModel(py::module_& m);
void RegisterFloquet(py::module_& m);
void RegisterRobust(py::module_& m);
void RegisterDesign(py::module_& m);

}  // namespace design::python
