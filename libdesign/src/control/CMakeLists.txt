design_library(control INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES amb.cc siso_block.cc controller_blocks.cc axis_controller.cc amb_placement.cc
          closed_loop.cc frequency_response.cc levitation.cc closed_loop_modes.cc balance.cc
          synchronous_response.cc frequency_placement.cc eigenvalue_tracking.cc
  PUBLIC_DEPS design::core Eigen3::Eigen)
