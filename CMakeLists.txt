cmake_minimum_required(VERSION 3.22)
project(rtigen VERSION 0.1.0 LANGUAGES C CXX)

# Top level (a checkout built on its own) or inside another project (add_subdirectory,
# FetchContent): then only the generator is built, with its three dependencies, no
# tests, and nothing is set on the consumer's build.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(RTIGEN_TOP_LEVEL ON)
else()
  set(RTIGEN_TOP_LEVEL OFF)
endif()
# A cross build (a microcontroller's toolchain file) cannot run a generator it builds:
# as a subproject it then takes the host's rtigen (RTIGEN_HOST_GENERATOR, found on the
# PATH by default) and provides only rtigen_add_solver.
if(CMAKE_CROSSCOMPILING AND NOT RTIGEN_TOP_LEVEL)
  find_program(RTIGEN_HOST_GENERATOR rtigen DOC "the host's rtigen, for a cross build")
  if(NOT RTIGEN_HOST_GENERATOR)
    message(FATAL_ERROR "rtigen: cross-compiling; set RTIGEN_HOST_GENERATOR to a host rtigen")
  endif()
  add_executable(rtigen::rtigen IMPORTED GLOBAL)
  set_target_properties(rtigen::rtigen PROPERTIES IMPORTED_LOCATION "${RTIGEN_HOST_GENERATOR}")
  execute_process(COMMAND "${RTIGEN_HOST_GENERATOR}" --help OUTPUT_VARIABLE help ERROR_QUIET)
  string(FIND "${help}" "--precision" precision_at)
  if(precision_at GREATER -1)
    set(RTIGEN_GENERATOR_HAS_PRECISION ON CACHE INTERNAL "")
  endif()
  string(FIND "${help}" "--threads-max" threads_at)
  if(threads_at GREATER -1)
    set(RTIGEN_GENERATOR_HAS_THREADS_MAX ON CACHE INTERNAL "")
  endif()
  include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/RtigenAddSolver.cmake")
  return()
endif()

option(RTIGEN_BUILD_TESTS "rtigen's own tests (Ceres, GTest, SuiteSparse)" ${RTIGEN_TOP_LEVEL})
option(RTIGEN_BUILD_RUNTIME "rtigen-sim and rtigen-qp (toml++, OpenMP)" ${RTIGEN_TOP_LEVEL})
if(RTIGEN_BUILD_TESTS AND NOT RTIGEN_BUILD_RUNTIME)
  message(FATAL_ERROR "RTIGEN_BUILD_TESTS needs RTIGEN_BUILD_RUNTIME")
endif()

# Host code is C++17; the generated code is C89 and is checked separately with the
# compilers (tests/embedded), so no global C standard is forced here.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(RTIGEN_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
if(RTIGEN_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(RTIGEN_BUILD_RUNTIME)
  find_package(OpenMP COMPONENTS C CXX)   # optional: the generated code runs serially without
  find_package(tomlplusplus REQUIRED)
endif()
if(RTIGEN_BUILD_TESTS)
  find_package(OpenMP REQUIRED)
  find_package(Ceres REQUIRED)
  find_package(GTest REQUIRED)
  find_package(SuiteSparseKKT REQUIRED)   # cmake/FindSuiteSparseKKT.cmake: UMFPACK + CHOLMOD
endif()

include(RtigenTargetArch)
include(EmbedKernels)
include(RtigenAddGenerated)
include(RtigenVersion)

set(RTIGEN_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "shared/ beside the checkout (paper, Maros-Meszaros data)")

add_subdirectory(generator)
add_executable(rtigen::rtigen ALIAS rtigen)
# Whether the generator's CLI takes --precision and --threads-max, for
# rtigen_add_solver's PRECISION and THREADS_MAX (cache entries: the consumer's
# directories call the function too).
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/generator/cli/main.cpp" cli_text)
foreach(flag precision threads-max)
  string(TOUPPER "${flag}" name)
  string(REPLACE "-" "_" name "${name}")
  string(FIND "${cli_text}" "\"--${flag}\"" flag_at)
  if(flag_at GREATER -1)
    set(RTIGEN_GENERATOR_HAS_${name} ON CACHE INTERNAL "")
  else()
    set(RTIGEN_GENERATOR_HAS_${name} OFF CACHE INTERNAL "")
  endif()
endforeach()
include(RtigenAddSolver)
if(RTIGEN_BUILD_RUNTIME)
  add_subdirectory(runtime)
endif()
if(RTIGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
include(RtigenInstall)
