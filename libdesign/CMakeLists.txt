# The library: one static library per area, design::design links them all.
set(DESIGN_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include)

# Areas in dependency order. An area exists once its src/<area>/CMakeLists.txt does.
set(DESIGN_AREAS core material section model coupling control analysis robust optimize parametric study)
set(design_present_areas "")
foreach(area IN LISTS DESIGN_AREAS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/CMakeLists.txt)
    add_subdirectory(src/${area})
    if(TARGET design_${area})
      list(APPEND design_present_areas design_${area})
    endif()
  endif()
endforeach()

add_library(design INTERFACE)
add_library(design::design ALIAS design)
set_target_properties(design PROPERTIES EXPORT_NAME design)
target_link_libraries(design INTERFACE ${design_present_areas} ${DESIGN_SOLVER_TARGETS})
# Consumers compile Eigen code that exchanges objects with ours: same instruction set (see the
# top-level DESIGN_ARCH).
target_compile_options(design INTERFACE ${DESIGN_ARCH_FLAGS} ${DESIGN_SANITIZE_FLAGS})
if(DESIGN_SANITIZE)
  target_link_options(design INTERFACE -fsanitize=${DESIGN_SANITIZE})
endif()
install(TARGETS design EXPORT designTargets)

option(DESIGN_BUILD_PYTHON "Build the design Python module (needs pybind11)" ON)
if(DESIGN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
