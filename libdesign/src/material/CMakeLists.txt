design_library(material INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES isotropic.cc orthotropic_ply.cc layup.cc lamination.cc damping.cc equivalent_wall.cc
          temperature.cc reference_data.cc shaft_material.cc ply_strain.cc
  PUBLIC_DEPS design::core Eigen3::Eigen)
