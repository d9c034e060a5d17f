# The shipped study files the library has built in (design/study/embedded_files.h).
set(DESIGN_EMBEDDED_STUDY_FILES
  studies/drivelines/ah64_config1.toml
  studies/drivelines/ah64_config1_ncv.toml)
set(DESIGN_EMBEDDED_STUDY_PATHS "")
foreach(rel IN LISTS DESIGN_EMBEDDED_STUDY_FILES)
  list(APPEND DESIGN_EMBEDDED_STUDY_PATHS "${PROJECT_SOURCE_DIR}/${rel}")
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cc
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cc
          "-DFILES=${DESIGN_EMBEDDED_STUDY_FILES}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedStudyFiles.cmake
  DEPENDS ${DESIGN_EMBEDDED_STUDY_PATHS} ${PROJECT_SOURCE_DIR}/cmake/EmbedStudyFiles.cmake
  COMMENT "Embedding the built-in study files"
  VERBATIM)
design_library(study INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES input.cc configuration_one.cc ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cc key_recorder.cc output.cc result_json.cc run_context.cc sweep.cc study_kind.cc runner.cc builtin.cc
          kinds/laminate_study.cc kinds/rotordynamics_study.cc kinds/floquet_study.cc
          driveline_input.cc amb_input.cc static_input.cc laminate_input.cc
          kinds/ncv_stability_study.cc kinds/amb_frequency_response_study.cc
          kinds/amb_ncv_robust_study.cc
          results/floquet.cc results/hinf.cc results/laminate.cc
          results/ncv_stability.cc results/config2_hinf.cc
          results/avc_simulation.cc results/amb_ncv_robust.cc
          results/avc.cc
          kinds/pid_optimization_study.cc kinds/ncv_amb_input.cc
          kinds/design_optimization_study.cc kinds/avc_study.cc kinds/hinf_study.cc
          kinds/avc_simulation_study.cc
          kinds/config2_hinf_study.cc
          ${DESIGN_STUDY_KIND_SOURCES}
  PUBLIC_DEPS design_core design_parallel design_model design_control design_robust design_parametric nlohmann_json::nlohmann_json
  PRIVATE_DEPS tomlplusplus::tomlplusplus design_material design_section design_analysis design_floquet design_optimize design_hinf
               ${DESIGN_STUDY_KIND_DEPS})
target_compile_definitions(design_study PRIVATE DESIGN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Typed results of the amb_frequency_response, rotordynamics, design_optimization and
# pid_optimization kinds (design/study/results/<kind>.h), serialised once each.
target_sources(design_study PRIVATE
  results/amb_frequency_response.cc results/rotordynamics.cc results/pid_optimization.cc
  results/design_optimization.cc)
