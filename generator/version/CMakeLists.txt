# rtigen_version: the version string of the three executables (cmake/RtigenVersion.cmake).
add_library(rtigen_version STATIC version.cpp)
target_include_directories(rtigen_version PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/.."
  PRIVATE "${RTIGEN_VERSION_HEADER_DIR}")
