design_library(model INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES mode_energy.cc rotor_model.cc static_load.cc
  PUBLIC_DEPS design::core Eigen3::Eigen)
