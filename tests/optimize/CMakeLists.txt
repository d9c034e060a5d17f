# The optimisation framework on problems of its own with known optima.
design_test(optimize_design_space SOURCES design_space_test.cc DEPS design::optimize)
design_test(optimize_smooth SOURCES smooth_test.cc DEPS design::optimize)
design_test(optimize_starts SOURCES starts_test.cc DEPS design::optimize)
design_test(optimize_gradient SOURCES gradient_test.cc DEPS design::optimize)
design_test(optimize_history SOURCES history_test.cc DEPS design::optimize)
design_test(optimize_drivers SOURCES optimize_test.cc DEPS design::optimize)
design_test(optimize_ranks SOURCES optimize_ranks_test.cc DEPS design::optimize)
design_test(optimize_pid_study SOURCES pid_optimization_study_test.cc
  DEPS design::study design::robust design::control nlohmann_json::nlohmann_json)
design_test(optimize_toolkit_problem SOURCES toolkit_problem_test.cc
  DEPS design::optimize design::material)
design_test(optimize_pid_placement SOURCES pid_placement_study_test.cc
  DEPS design::study design::parametric design::robust design::control nlohmann_json::nlohmann_json)
