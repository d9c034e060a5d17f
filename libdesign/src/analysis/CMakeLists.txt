design_library(analysis INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES modes.cc campbell.cc unbalance.cc modal_reduction.cc static_equilibrium.cc
    misalignment.cc synchronous_excitation.cc frequency_response.cc mesh_convergence.cc
  PUBLIC_DEPS design::model design::core design::parallel Eigen3::Eigen)
