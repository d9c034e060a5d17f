# Tests of the design Python module, run by /usr/bin/python3 (or the interpreter the module was
# built for) with unittest; skipped when the module is (no pybind11).
if(NOT TARGET design_python)
  message(STATUS "design: Python tests skipped (no Python module)")
  return()
endif()

set(design_python_tests
  test_study test_model test_floquet test_robust test_design test_ross test_example
  test_evaluators)
# Under DESIGN_SANITIZE the interpreter is not instrumented: the ASan runtime is preloaded so the
# module can load, and leak detection is off (the interpreter keeps its objects at exit).
set(python_sanitizer_environment "")
if(DESIGN_SANITIZE)
  # libstdc++ right after it: the interpreter does not load it before the module, and ASan's
  # __cxa_throw interceptor, resolved at start-up, would find nothing (a CHECK failure on the
  # first C++ exception).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
    OUTPUT_VARIABLE libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(python_sanitizer_environment "LD_PRELOAD=${libasan}:${libstdcxx}" "ASAN_OPTIONS=detect_leaks=0:suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizer_suppressions/asan.supp"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizer_suppressions/ubsan.supp")
endif()
foreach(name IN LISTS design_python_tests)
  add_test(NAME Python.${name}
    COMMAND ${DESIGN_PYTHON_EXECUTABLE} -m unittest -v ${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.${name} PROPERTIES LABELS "unit;python"
    ENVIRONMENT "PYTHONPATH=${DESIGN_PYTHON_PATH};DESIGN_SOURCE_DIR=${PROJECT_SOURCE_DIR};DESIGN_BINARY_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;${python_sanitizer_environment}")
endforeach()
