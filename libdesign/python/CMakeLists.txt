# The `design` Python package: pybind11 bindings (design._design) and the pure-Python parts
# (typed study results, the ROSS rotor reader). Optional: without pybind11 it is skipped.
#
# The build tree holds an importable package in ${DESIGN_PYTHON_PACKAGE_DIR}/.. (tests set
# PYTHONPATH there); `cmake --install` puts it in ${DESIGN_PYTHON_INSTALL_DIR}.

# NumPy and matplotlib come with the Debian interpreter: build for /usr/bin/python3 unless the
# user names another one (a second python3 earlier on PATH would not see them).
if(NOT DEFINED Python_EXECUTABLE AND DEFINED Python3_EXECUTABLE)
  set(Python_EXECUTABLE ${Python3_EXECUTABLE})
elseif(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "design: pybind11 not found (Debian: pybind11-dev python3-dev): "
                 "the Python module and its tests are skipped")
  return()
endif()
message(STATUS "design: Python module for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

set(DESIGN_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/design)
# NO_EXTRAS: no link-time optimisation. The module relinks whenever the git revision changes
# (every commit) and LTO recompiled its three binding files each time (~3 min on 2 cores); the
# numerics are in the static libraries, which are not LTO-compiled anyway.
pybind11_add_module(design_python NO_EXTRAS module.cc model.cc floquet.cc)
set_target_properties(design_python PROPERTIES OUTPUT_NAME _design
  LIBRARY_OUTPUT_DIRECTORY ${DESIGN_PYTHON_PACKAGE_DIR})
# kinds/ncv_amb_input.h: the study edge's Configuration I readers (private to libdesign).
target_include_directories(design_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/libdesign/src/study)
target_link_libraries(design_python PRIVATE design::design tomlplusplus::tomlplusplus)
design_warnings(design_python)
# pybind11's own headers trip -Wshadow and -Wold-style-cast; they are not our code.
target_compile_options(design_python PRIVATE -Wno-shadow -Wno-old-style-cast)

set(design_python_sources __init__.py ross.py)
foreach(src IN LISTS design_python_sources)
  configure_file(design/${src} ${DESIGN_PYTHON_PACKAGE_DIR}/${src} COPYONLY)
endforeach()

set(DESIGN_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "interpreter of the module")
set(DESIGN_PYTHON_PATH ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "PYTHONPATH of the module")

set(DESIGN_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
  "Where `cmake --install` puts the design Python package (relative to the prefix)")
install(TARGETS design_python LIBRARY DESTINATION ${DESIGN_PYTHON_INSTALL_DIR}/design)
install(FILES design/__init__.py design/ross.py DESTINATION ${DESIGN_PYTHON_INSTALL_DIR}/design)
