# Dense QP kernels (generator/kernels/qp_*.c) and rtigen-qp.
rtigen_add_gtest(test_qp_generated LABEL unit
  SOURCES test_qp_generated.cpp LIBS rti_kernels Eigen3::Eigen)
rtigen_add_gtest(test_qp_maros_meszaros LABEL integration TIMEOUT 300
  SOURCES test_qp_maros_meszaros.cpp LIBS rtigen_qp_driver)
rtigen_add_gtest(test_qp_cli LABEL unit
  SOURCES test_qp_cli.cpp LIBS rtigen_qp_driver)
add_dependencies(test_qp_cli rtigen-qp)
target_compile_definitions(test_qp_cli PRIVATE RTIGEN_QP_EXE="$<TARGET_FILE:rtigen-qp>")
rtigen_add_gtest(test_qp_c89 LABEL unit SOURCES test_qp_c89.cpp)
