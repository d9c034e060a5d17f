# Finds the SuiteSparse components the toolkit uses (CHOLMOD, UMFPACK) as shipped by Debian's
# libsuitesparse-dev 5.x, which installs neither CMake configs nor pkg-config files.
# Defines SuiteSparse::cholmod and SuiteSparse::umfpack.
find_path(SuiteSparse_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparse_cholmod_LIBRARY cholmod)
find_library(SuiteSparse_umfpack_LIBRARY umfpack)
find_library(SuiteSparse_config_LIBRARY suitesparseconfig)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse REQUIRED_VARS SuiteSparse_INCLUDE_DIR
  SuiteSparse_cholmod_LIBRARY SuiteSparse_umfpack_LIBRARY SuiteSparse_config_LIBRARY)
if(SuiteSparse_FOUND)
  foreach(component cholmod umfpack)
    if(NOT TARGET SuiteSparse::${component})
      add_library(SuiteSparse::${component} UNKNOWN IMPORTED)
      set_target_properties(SuiteSparse::${component} PROPERTIES
        IMPORTED_LOCATION ${SuiteSparse_${component}_LIBRARY}
        INTERFACE_INCLUDE_DIRECTORIES ${SuiteSparse_INCLUDE_DIR}
        INTERFACE_LINK_LIBRARIES ${SuiteSparse_config_LIBRARY})
    endif()
  endforeach()
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR SuiteSparse_cholmod_LIBRARY SuiteSparse_umfpack_LIBRARY
  SuiteSparse_config_LIBRARY)
