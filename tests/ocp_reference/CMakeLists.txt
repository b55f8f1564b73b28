# NMPC solver (generator/kernels/templates/ocp_rti.c) against independent references:
# the converged RTI (SQP) against Ceres on the single-shooting problem, and the condensed
# QP step against the sparse multiple-shooting KKT system solved with UMFPACK.
rtigen_add_generated(ocp_ref_pend_gen MODEL ${PROJECT_SOURCE_DIR}/models/pendulum.rti
  SOURCES pendulum_model.c pendulum_model_interface.c pendulum_swingup.c
          pendulum_swingup_interface.c pendulum_model.h pendulum_swingup.h)
rtigen_add_gtest(test_ocp_reference LABEL integration
  SOURCES test_ocp_reference.cpp
  LIBS ocp_ref_pend_gen Ceres::ceres SuiteSparse::KKT rtigen_core Eigen3::Eigen)
target_include_directories(test_ocp_reference PRIVATE ${PROJECT_SOURCE_DIR}/tests/models)
