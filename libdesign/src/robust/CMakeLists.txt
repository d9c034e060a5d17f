# Robust stability studies. two_segment_driveline: the non-dimensional Ch. 3 driveline (modal
# model + exact NCV terms + Floquet stability).
design_library(robust INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES two_segment_driveline.cc
  PUBLIC_DEPS design_core design_coupling design_floquet Eigen3::Eigen)
