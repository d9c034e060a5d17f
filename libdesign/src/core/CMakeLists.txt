configure_file(version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/version.cc @ONLY)
# The git revision is taken at build time (not configure time), see cmake/GitRevision.cmake.
set(git_revision_cc ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cc)
add_custom_target(design_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${git_revision_cc}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${git_revision_cc}
  COMMENT "git revision")
design_library(core INCLUDE_DIR ${DESIGN_INCLUDE_DIR}
  SOURCES error.cc ${CMAKE_CURRENT_BINARY_DIR}/version.cc ${git_revision_cc}
  PUBLIC_DEPS Eigen3::Eigen)
add_dependencies(design_core design_git_revision)
