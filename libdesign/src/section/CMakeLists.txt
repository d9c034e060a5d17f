design_library(section INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES tube.cc torsional_buckling.cc
  PUBLIC_DEPS design::material design::core)
