cmake_minimum_required(VERSION 3.20)
project(design VERSION 0.1.0 DESCRIPTION
  "Design toolkit for actively controlled drivelines on magnetic bearings" LANGUAGES CXX)

# Release by default: every study and test is numerical and a debug build is ~20x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Instruction set. The Floquet step loops and the robust sweeps are matrix products; Eigen's
# kernels for the host's vector units (AVX2/AVX-512 with FMA) run them 2.2-2.8x faster than the
# x86-64 baseline's SSE2 (docs/performance.md, "Round 6"). The flag is part of the ABI: Eigen
# aligns its allocations to the vector width, so every translation unit that shares Eigen objects
# must use the same value. It is applied to every target here and exported to consumers of
# find_package(design). Set it empty (-DDESIGN_ARCH=) for a portable build, or to a fixed level
# such as x86-64-v3 for binaries that run on other machines.
set(DESIGN_ARCH "native" CACHE STRING
  "Value of -march= for the project and its consumers; empty for the compiler's default")
set(DESIGN_ARCH_FLAGS "")
if(DESIGN_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=${DESIGN_ARCH}" DESIGN_ARCH_SUPPORTED_${DESIGN_ARCH})
  if(DESIGN_ARCH_SUPPORTED_${DESIGN_ARCH})
    set(DESIGN_ARCH_FLAGS "-march=${DESIGN_ARCH}")
    add_compile_options(${DESIGN_ARCH_FLAGS})
  else()
    message(WARNING "design: the compiler does not accept -march=${DESIGN_ARCH}; building for its default")
  endif()
endif()
message(STATUS "design: instruction set: ${DESIGN_ARCH_FLAGS}")

# Sanitizers (a build folder of its own): -DDESIGN_SANITIZE=address,undefined instruments every
# target, the tests and the `design` program the tests start; consumers of the exported package
# link the runtime through design::design. UBSan reports abort (-fno-sanitize-recover), so a
# report fails its test; tests/sanitizer_suppressions/ holds the documented suppressions the
# tests run with (ASAN_OPTIONS, UBSAN_OPTIONS, LSAN_OPTIONS are set by design_test()).
set(DESIGN_SANITIZE "" CACHE STRING
  "Comma-separated -fsanitize= list for every target (e.g. address,undefined); empty for none")
set(DESIGN_SANITIZE_FLAGS "")
if(DESIGN_SANITIZE)
  set(DESIGN_SANITIZE_FLAGS -fsanitize=${DESIGN_SANITIZE} -fno-omit-frame-pointer)
  if(DESIGN_SANITIZE MATCHES "undefined")
    list(APPEND DESIGN_SANITIZE_FLAGS -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${DESIGN_SANITIZE_FLAGS})
  add_link_options(-fsanitize=${DESIGN_SANITIZE})
  message(STATUS "design: sanitizers: ${DESIGN_SANITIZE}")
endif()

option(DESIGN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DESIGN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(DESIGN_BUILD_EXAMPLES "Build the API examples" ON)
option(DESIGN_PRECOMPILED_HEADERS
  "Precompile Eigen and the standard headers for the libraries and tests (OFF under ccache)" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(DesignHelpers)
include(GNUInstallDirs)

# --- Dependencies: Debian packages only, nothing is downloaded. -----------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)        # dense/sparse linear algebra
find_package(nlohmann_json 3.10 REQUIRED)           # results.json, journals
find_package(tomlplusplus 3 REQUIRED)               # study files, with source positions
find_package(CLI11 2 REQUIRED)                      # the `design` command line
find_package(Threads REQUIRED)                      # the explicit executor
# Optimisation and sparse back-ends: each is linked PRIVATE by its own target in solvers/.
find_package(NLopt 2.7 REQUIRED CONFIG)             # derivative-free and global optimisers
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)   # interior-point NLP (Debian: 3.11)
find_package(SuiteSparse REQUIRED)                  # UMFPACK: sparse LU of the harmonic balance

add_subdirectory(solvers)
add_subdirectory(libdesign)
add_subdirectory(studies)

if(DESIGN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(DESIGN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(DESIGN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

# --- Installation and the exported package: find_package(design) ---------------
include(CMakePackageConfigHelpers)
install(EXPORT designTargets NAMESPACE design:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/design)
configure_package_config_file(cmake/designConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/designConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/design)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/designConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/designConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/designConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/design)
