design_library(coupling INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES fourier.cc ncv_kinematics.cc ncv_periodic_terms.cc
  PUBLIC_DEPS design::core Eigen3::Eigen)
