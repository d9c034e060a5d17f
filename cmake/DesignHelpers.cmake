# Helpers shared by every directory of the project.

# A target whose sources are not all there yet (work in progress in a shared tree) is skipped
# with a warning instead of breaking the configure step for every other target.
function(design_sources_exist out what)
  set(${out} TRUE PARENT_SCOPE)
  foreach(src IN LISTS ARGN)
    if(NOT IS_ABSOLUTE ${src})
      set(src ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    endif()
    if(NOT EXISTS ${src} AND NOT src MATCHES "^${CMAKE_BINARY_DIR}")
      if(DEFINED ENV{CI})
        # On CI a clean clone must be complete: a missing source is an error, not a skip.
        message(FATAL_ERROR "design: ${what}: missing source ${src}")
      endif()
      message(WARNING "design: skipping ${what}: missing source ${src}")
      set(${out} FALSE PARENT_SCOPE)
      return()
    endif()
  endforeach()
endfunction()

# Warnings on for our own targets only (never for third-party headers).
function(design_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  # GCC 12 reports its own AVX-512 intrinsic headers as reading uninitialised values when Eigen
  # inlines them (GCC bug 105593, fixed in GCC 13): ~1700 false warnings per translation unit
  # that multiplies matrices with DESIGN_ARCH=native on an AVX-512 machine.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13
     AND DESIGN_ARCH_FLAGS)
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
  endif()
endfunction()

# Precompiled headers (DESIGN_PRECOMPILED_HEADERS): Eigen and the standard headers every
# translation unit parses take about a third of its compile time (10.3 s → 6.8 s for a test);
# one header is precompiled per kind of target — libraries (-fPIC) and tests (-fPIE, with
# GoogleTest) — and reused by every target of that kind. ccache does not cache compilations
# that use a precompiled header (unless told to be sloppy about it): a ccache-backed development
# tree builds faster with -DDESIGN_PRECOMPILED_HEADERS=OFF.
set(DESIGN_PCH_HEADERS <Eigen/Dense> <Eigen/Eigenvalues> <algorithm> <cmath> <functional>
    <limits> <map> <memory> <optional> <string> <vector>)
function(design_reuse_pch target kind)
  if(NOT DESIGN_PRECOMPILED_HEADERS)
    return()
  endif()
  set(host design_pch_${kind})
  if(NOT TARGET ${host})
    if(kind STREQUAL "library")
      add_library(${host} OBJECT ${PROJECT_SOURCE_DIR}/cmake/pch_host.cc)
      target_link_libraries(${host} PRIVATE Eigen3::Eigen)
      target_precompile_headers(${host} PRIVATE ${DESIGN_PCH_HEADERS})
    else()
      add_executable(${host} ${PROJECT_SOURCE_DIR}/cmake/pch_host_main.cc)
      target_link_libraries(${host} PRIVATE Eigen3::Eigen GTest::gtest)
      target_precompile_headers(${host} PRIVATE ${DESIGN_PCH_HEADERS} <gtest/gtest.h>)
    endif()
    # The same flags as the targets that reuse it: -Wpedantic, for one, changes the predefined
    # macros (GCC then refuses the header: "__cpp_runtime_arrays not defined").
    design_warnings(${host})
  endif()
  target_precompile_headers(${target} REUSE_FROM ${host})
endfunction()

# design_library(<area> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] INCLUDE_DIR dir)
# Builds the static library design_<area>, aliased design::<area>, exported with the package.
function(design_library area)
  cmake_parse_arguments(ARG "" "INCLUDE_DIR" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target design_${area})
  design_sources_exist(ok "area ${area}" ${ARG_SOURCES})
  if(NOT ok)
    return()
  endif()
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(design::${area} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${area})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${ARG_INCLUDE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  design_warnings(${target})
  design_reuse_pch(${target} library)
  install(TARGETS ${target} EXPORT designTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${ARG_INCLUDE_DIR}/design DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# Under DESIGN_SANITIZE every test (and the `design` program it starts, which inherits the
# environment) runs with leak detection on and the project's suppression files.
set(DESIGN_SANITIZER_TEST_ENVIRONMENT "")
if(DESIGN_SANITIZE)
  set(supp ${PROJECT_SOURCE_DIR}/tests/sanitizer_suppressions)
  set(DESIGN_SANITIZER_TEST_ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_init_order=1:suppressions=${supp}/asan.supp"
    "LSAN_OPTIONS=suppressions=${supp}/lsan.supp:print_suppressions=0"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=${supp}/ubsan.supp")
endif()

# design_test(<name> SOURCES ... DEPS ... [LABELS ...])
# One GoogleTest executable; every TEST becomes a CTest test carrying the labels
# (default label "unit"; long validations use "long" and are excluded from CI).
function(design_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  design_sources_exist(ok "test ${name}" ${ARG_SOURCES})
  if(NOT ok)
    return()
  endif()
  add_executable(test_${name} ${ARG_SOURCES})
  target_link_libraries(test_${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  design_warnings(test_${name})
  design_reuse_pch(test_${name} test)
  # Tests find shipped study files and the built program through these paths.
  target_compile_definitions(test_${name} PRIVATE DESIGN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DESIGN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${ARG_LABELS}"
    ENVIRONMENT "${DESIGN_SANITIZER_TEST_ENVIRONMENT}")
endfunction()

# design_bench(<name> SOURCES ... DEPS ...)
function(design_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  design_sources_exist(ok "benchmark ${name}" ${ARG_SOURCES})
  if(NOT ok)
    return()
  endif()
  add_executable(bench_${name} ${ARG_SOURCES})
  target_link_libraries(bench_${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  design_warnings(bench_${name})
endfunction()
