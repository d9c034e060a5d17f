# Harmonic balance of forced linear time-periodic systems (thesis Eq. 4.14-4.21): the
# block-banded complex system assembled sparsely and factorised by UMFPACK (SuiteSparse), which
# stays PRIVATE (no SuiteSparse type reaches the public header). Installed, the static library
# names the plain `umfpack` library (as design_optimize names nlopt and ipopt), so the package
# config need not find SuiteSparse.
design_library(harmonic INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/harmonic_balance.cc src/periodic_orbit.cc
  PUBLIC_DEPS design_floquet design_core Eigen3::Eigen
  PRIVATE_DEPS $<BUILD_INTERFACE:SuiteSparse::umfpack> $<INSTALL_INTERFACE:umfpack>)
