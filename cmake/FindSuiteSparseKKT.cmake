# Finds the parts of Debian's SuiteSparse the tests use as an independent sparse
# reference (UMFPACK for unsymmetric KKT systems, CHOLMOD), as the imported target
# SuiteSparse::KKT. Debian 12 ships no CMake config for SuiteSparse 5.
find_path(SUITESPARSE_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
foreach(lib umfpack cholmod amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib})
  list(APPEND SUITESPARSE_LIBRARIES_ ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparseKKT DEFAULT_MSG
  SUITESPARSE_INCLUDE_DIR SUITESPARSE_umfpack_LIBRARY SUITESPARSE_cholmod_LIBRARY
  SUITESPARSE_suitesparseconfig_LIBRARY)
if(SuiteSparseKKT_FOUND AND NOT TARGET SuiteSparse::KKT)
  add_library(SuiteSparse::KKT INTERFACE IMPORTED)
  set_target_properties(SuiteSparse::KKT PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SUITESPARSE_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SUITESPARSE_LIBRARIES_}")
endif()
