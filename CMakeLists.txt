cmake_minimum_required(VERSION 3.22)
project(rtigen VERSION 0.1.0 LANGUAGES C CXX)

# Host code is C++17; the generated code is C89 and is checked separately with the
# compilers (tests/embedded), so no global C standard is forced here.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(Ceres REQUIRED)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(SuiteSparseKKT REQUIRED)   # cmake/FindSuiteSparseKKT.cmake: UMFPACK + CHOLMOD

include(RtigenTargetArch)
include(EmbedKernels)
include(RtigenAddGenerated)
include(RtigenVersion)

enable_testing()
set(RTIGEN_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "shared/ beside the checkout (paper, Maros-Meszaros data)")

add_subdirectory(generator)
add_subdirectory(runtime)
add_subdirectory(tests)
