# The exported CMake package: install the toolkit to a scratch prefix, then build and run a
# consumer project that only does find_package(design) and links design::design.
add_test(NAME package.find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
          -DGENERATOR=${CMAKE_GENERATOR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(package.find_package_consumer PROPERTIES LABELS "unit" TIMEOUT 600)
