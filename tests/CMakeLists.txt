include(GoogleTest)

# rtigen_add_gtest(<name> LABEL <unit|integration|scenario|bench> SOURCES ... [LIBS ...])
function(rtigen_add_gtest name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    RTIGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RTIGEN_BINARY_DIR="${PROJECT_BINARY_DIR}"
    RTIGEN_SHARED_DIR="${RTIGEN_SHARED_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT})
endfunction()

# rtigen_add_testgen(<lib> GENERATOR <exe> SOURCE <cpp> DIR <dir> STEM <stem> COMMENT <text>)
# A generator of test kernels (<exe> from <cpp>, linked with rtigen_core) run at build time
# into <dir>/<stem>.{c,h}, compiled as the strict C89 static library <lib>.
function(rtigen_add_testgen lib)
  cmake_parse_arguments(G "" "GENERATOR;SOURCE;DIR;STEM;COMMENT" "" ${ARGN})
  add_executable(${G_GENERATOR} ${G_SOURCE})
  target_link_libraries(${G_GENERATOR} PRIVATE rtigen_core)
  add_custom_command(OUTPUT "${G_DIR}/${G_STEM}.c" "${G_DIR}/${G_STEM}.h"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${G_DIR}"
    COMMAND ${G_GENERATOR} "${G_DIR}"
    DEPENDS ${G_GENERATOR} COMMENT "${G_GENERATOR}: ${G_COMMENT}" VERBATIM)
  add_library(${lib} STATIC "${G_DIR}/${G_STEM}.c")
  target_include_directories(${lib} PUBLIC "${G_DIR}")
  set_target_properties(${lib} PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
  target_compile_options(${lib} PRIVATE -Wall -Wextra -pedantic-errors -Werror)
endfunction()

# One folder per pipeline stage; each has its own CMakeLists.txt.
file(GLOB children LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT children)
# RTIGEN_TEST_FOLDERS (a list of folder names) restricts the build to some stages.
set(RTIGEN_TEST_FOLDERS "" CACHE STRING "only these tests/ folders (empty: all)")
foreach(child ${children})
  get_filename_component(folder "${child}" NAME)
  if(RTIGEN_TEST_FOLDERS AND NOT folder IN_LIST RTIGEN_TEST_FOLDERS AND NOT folder STREQUAL "common")
    continue()
  endif()
  if(IS_DIRECTORY "${child}" AND EXISTS "${child}/CMakeLists.txt")
    add_subdirectory("${child}")
  endif()
endforeach()
