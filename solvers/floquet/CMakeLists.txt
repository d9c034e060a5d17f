# Floquet engine for linear time-periodic systems E(t) x' = A(t) x (thesis Ch. 3.3, 4.4.1).
# Depends on Eigen only at the interface; design_core provides the error macros. solvers/ is
# configured before libdesign/, so design_core is named by its plain target name, which CMake
# resolves when it generates the build.
design_library(floquet INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/expm.cc
    src/periodic_system.cc
    src/monodromy.cc
    src/floquet.cc
    src/low_rank.cc
  PUBLIC_DEPS design_core Eigen3::Eigen)
