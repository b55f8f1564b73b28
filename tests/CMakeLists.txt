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
