# Numerical back-ends behind small interfaces. Each backend is its own target;
# third-party solver libraries are linked PRIVATE and never reach a public header.
set(DESIGN_SOLVER_TARGETS "")
foreach(backend parallel floquet harmonic hinf)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${backend}/CMakeLists.txt)
    add_subdirectory(${backend})
    if(TARGET design_${backend})
      list(APPEND DESIGN_SOLVER_TARGETS design_${backend})
    endif()
  endif()
endforeach()
set(DESIGN_SOLVER_TARGETS ${DESIGN_SOLVER_TARGETS} PARENT_SCOPE)
