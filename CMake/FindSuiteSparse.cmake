# Finds the parts of SuiteSparse the project uses (CHOLMOD and what it needs).
# Debian ships SuiteSparse without a CMake package configuration.
# Defines the imported target SuiteSparse::CHOLMOD.

find_path(SuiteSparse_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
foreach(_lib cholmod amd colamd camd ccolamd suitesparseconfig)
  find_library(SuiteSparse_${_lib}_LIBRARY NAMES ${_lib})
  list(APPEND _SuiteSparse_LIBRARY_VARS SuiteSparse_${_lib}_LIBRARY)
endforeach()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR ${_SuiteSparse_LIBRARY_VARS})

if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::CHOLMOD)
  add_library(SuiteSparse::CHOLMOD INTERFACE IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SuiteSparse_cholmod_LIBRARY};${SuiteSparse_amd_LIBRARY};${SuiteSparse_colamd_LIBRARY};${SuiteSparse_camd_LIBRARY};${SuiteSparse_ccolamd_LIBRARY};${SuiteSparse_suitesparseconfig_LIBRARY}")
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR ${_SuiteSparse_LIBRARY_VARS})
