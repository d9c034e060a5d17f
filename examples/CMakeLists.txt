# One small program per idea, each showing how to write a custom study against the API.
file(GLOB example_sources ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src IN LISTS example_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE design::design)
  design_warnings(example_${name})
endforeach()
