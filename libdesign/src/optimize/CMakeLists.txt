# Optimisation drivers: design spaces, problems, evaluation cache and history, finite-difference
# gradients, smooth surrogates, multistart, and the NLopt / Ipopt drivers. NLopt and Ipopt are
# linked PRIVATE: no public header includes them (STYLE.md §1).
#
# A static library carries its private link dependencies into the exported package. The package
# config (cmake/designConfig.cmake.in) does not look for NLopt or Ipopt, so the imported targets
# are used only in the build tree and an installed consumer links the two shared libraries by
# name (each carries its own dependencies: MUMPS, LAPACK).
design_library(optimize INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES design_space.cc problem.cc history.cc batch.cc gradient.cc smooth.cc starts.cc
          start_evaluator.cc nlopt_driver.cc ipopt_driver.cc optimize.cc ranks.cc
  PUBLIC_DEPS design_core design_parallel Eigen3::Eigen
  PRIVATE_DEPS $<BUILD_INTERFACE:NLopt::nlopt> $<BUILD_INTERFACE:PkgConfig::IPOPT>
               $<INSTALL_INTERFACE:nlopt> $<INSTALL_INTERFACE:ipopt>
               nlohmann_json::nlohmann_json)
