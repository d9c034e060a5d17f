# Optimisation drivers: design spaces, problems, evaluation cache and history, finite-difference
# gradients, smooth surrogates, multistart, and the NLopt / Ipopt drivers. NLopt and Ipopt are
# linked PRIVATE: no public header includes them (STYLE.md §1).
design_library(optimize INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES design_space.cc problem.cc history.cc batch.cc gradient.cc smooth.cc starts.cc
          start_evaluator.cc nlopt_driver.cc ipopt_driver.cc optimize.cc
  PUBLIC_DEPS design_core design_parallel Eigen3::Eigen
  PRIVATE_DEPS NLopt::nlopt PkgConfig::IPOPT nlohmann_json::nlohmann_json)
