configure_file(version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/version.cc @ONLY)
design_library(core INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES error.cc ${CMAKE_CURRENT_BINARY_DIR}/version.cc
  PUBLIC_DEPS Eigen3::Eigen)
