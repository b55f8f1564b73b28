# NMPC solver (generator/kernels/templates/ocp_rti.c) against independent references:
# the converged RTI (SQP) against Ceres on the single-shooting problem, and the condensed
# QP step against the sparse multiple-shooting KKT system solved with UMFPACK (pendulum
# and crane).
rtigen_add_generated(ocp_ref_pend_gen MODEL ${PROJECT_SOURCE_DIR}/models/pendulum.rti
  SOURCES pendulum_model.c pendulum_model_interface.c pendulum_swingup.c
          pendulum_swingup_interface.c pendulum_model.h pendulum_swingup.h)
# the crane (crane_nmpc): a well-conditioned condensed QP for the sparse KKT comparison
rtigen_add_generated(ocp_ref_crane_gen MODEL ${PROJECT_SOURCE_DIR}/models/crane.rti
  SOURCES crane_model.c crane_nmpc.c crane_model.h crane_nmpc.h)
rtigen_add_gtest(test_ocp_reference LABEL integration
  SOURCES test_ocp_reference.cpp
  LIBS ocp_ref_pend_gen ocp_ref_crane_gen Ceres::ceres SuiteSparse::KKT rtigen_core Eigen3::Eigen)
target_include_directories(test_ocp_reference PRIVATE ${PROJECT_SOURCE_DIR}/tests/models)
