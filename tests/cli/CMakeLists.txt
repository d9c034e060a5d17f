# End-to-end tests of the `design` program as a user runs it.
design_test(cli_design SOURCES design_cli_test.cc DEPS design::core nlohmann_json::nlohmann_json)
if(TARGET test_cli_design)
  add_dependencies(test_cli_design design_cli)
endif()
design_test(cli_full_box_map_resume SOURCES full_box_map_resume_test.cc
  DEPS nlohmann_json::nlohmann_json)
if(TARGET test_cli_full_box_map_resume)
  add_dependencies(test_cli_full_box_map_resume design_cli)
endif()
