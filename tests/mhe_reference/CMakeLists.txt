# Generated MHE solvers (generator/kernels/templates/mhe_phases.c) against independent
# references and closed-loop behaviour:
#   test_mhe_ceres   (integration) converged SQP on one fixed window of a nonlinear model
#                    = the Ceres optimum of the same discretised least-squares problem;
#   test_mhe_huber   (unit) Huber vs L2 penalty on a parameter's driving control;
#   bench_mhe        (bench) preparation / feedback timings (reports, asserts no times).
rtigen_add_generated(mheref_pend_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/pend_damp.rti"
  SOURCES pend_damp_model.c pend_damp_model_interface.c pend_mhe.c pend_mhe_interface.c
          pend_damp_model.h pend_mhe.h)
rtigen_add_generated(mheref_fric_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/friction.rti"
  SOURCES friction_model.c friction_model_interface.c fric_huber.c fric_huber_interface.c
          fric_l2.c fric_l2_interface.c friction_model.h fric_huber.h fric_l2.h)

rtigen_add_gtest(test_mhe_ceres LABEL integration SOURCES test_mhe_ceres.cpp
  LIBS mheref_pend_gen Ceres::ceres Eigen3::Eigen)
rtigen_add_gtest(test_mhe_huber LABEL unit SOURCES test_mhe_huber.cpp
  LIBS mheref_fric_gen Eigen3::Eigen)
rtigen_add_gtest(bench_mhe LABEL bench SOURCES bench_mhe.cpp
  LIBS mheref_pend_gen mheref_fric_gen nlohmann_json::nlohmann_json)
target_compile_definitions(bench_mhe PRIVATE MHEREF_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
