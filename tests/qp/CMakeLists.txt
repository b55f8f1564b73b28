# Dense QP kernels (generator/kernels/qp_*.c) and rtigen-qp.
rtigen_add_gtest(test_qp_generated LABEL unit
  SOURCES test_qp_generated.cpp LIBS rti_kernels Eigen3::Eigen)
rtigen_add_gtest(test_qp_maros_meszaros LABEL integration TIMEOUT 300
  SOURCES test_qp_maros_meszaros.cpp LIBS rtigen_qp_driver)
rtigen_add_gtest(test_qp_cli LABEL unit
  SOURCES test_qp_cli.cpp LIBS rtigen_qp_driver nlohmann_json::nlohmann_json)
add_dependencies(test_qp_cli rtigen-qp)
target_compile_definitions(test_qp_cli PRIVATE RTIGEN_QP_EXE="$<TARGET_FILE:rtigen-qp>")
rtigen_add_gtest(test_qp_c89 LABEL unit SOURCES test_qp_c89.cpp)
# The dense QP kernel compiled with OpenMP (its factorisation's parallel parts).
add_library(rti_qp_openmp STATIC "${PROJECT_SOURCE_DIR}/generator/kernels/qp_dense.c"
  "${PROJECT_SOURCE_DIR}/generator/kernels/qp_common.c")
target_include_directories(rti_qp_openmp PUBLIC "${PROJECT_SOURCE_DIR}/generator/kernels")
target_link_libraries(rti_qp_openmp PUBLIC OpenMP::OpenMP_C m)
rtigen_add_gtest(test_qp_threads LABEL unit
  SOURCES test_qp_threads.cpp LIBS rti_qp_openmp Eigen3::Eigen)
rtigen_add_gtest(test_qp_reduced LABEL unit
  SOURCES test_qp_reduced.cpp LIBS rti_qp_openmp Eigen3::Eigen)
rtigen_add_gtest(test_qp_factor_parts LABEL unit
  SOURCES test_qp_factor_parts.cpp LIBS rti_qp_openmp Eigen3::Eigen)
rtigen_add_gtest(test_qp_in_h LABEL unit
  SOURCES test_qp_in_h.cpp LIBS rti_qp_openmp Eigen3::Eigen)
