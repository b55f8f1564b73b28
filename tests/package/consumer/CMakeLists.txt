# An outside project taking rtigen in: through find_package (an installed rtigen) or,
# with -DCONSUMER_RTIGEN_SOURCE=<checkout>, through add_subdirectory. Under a cross
# toolchain only the solver library is built.
cmake_minimum_required(VERSION 3.22)
project(rtigen_consumer LANGUAGES C)
if(CONSUMER_RTIGEN_SOURCE)
  add_subdirectory("${CONSUMER_RTIGEN_SOURCE}" rtigen EXCLUDE_FROM_ALL)
else()
  find_package(rtigen 0.1 REQUIRED)
endif()
rtigen_add_solver(mass_ctrl MODEL "${CMAKE_CURRENT_SOURCE_DIR}/tiny.rti")
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(consumer main.c)
  target_link_libraries(consumer PRIVATE mass_ctrl)
  # the same solver in single precision with OpenMP, named explicitly
  rtigen_add_solver(mass_ctrl_single MODEL "${CMAKE_CURRENT_SOURCE_DIR}/tiny.rti"
    SOLVERS mass_nmpc PRECISION single OPENMP)
  add_executable(consumer_single main.c)
  target_link_libraries(consumer_single PRIVATE mass_ctrl_single)
  target_compile_definitions(consumer_single PRIVATE CONSUMER_SINGLE)
endif()
