design_library(parametric INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES driveline.cc design_variables.cc evaluators.cc design_problem.cc config1_pid.cc
          robust_design.cc robust_design_problem.cc config2_plant.cc config2_hinf.cc
          config2_savc.cc model_parameters.cc pareto.cc sensitivity.cc
  PUBLIC_DEPS design_material design_section design_model design_control design_robust
              design_optimize design_floquet design_hinf
  PRIVATE_DEPS design_analysis)
