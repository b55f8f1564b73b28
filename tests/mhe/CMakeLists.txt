# The generated MHE: exactness on a linear system (Kalman filter), robustness, builds.
rtigen_add_generated(mhe_lti_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/lti.rti"
  SOURCES lti_model.c lti_model_interface.c lti_mhe.c lti_mhe_interface.c lti_model.h lti_mhe.h)
rtigen_add_gtest(test_mhe_kalman LABEL unit SOURCES test_mhe_kalman.cpp LIBS mhe_lti_gen Eigen3::Eigen)
get_property(dir TARGET mhe_lti_gen PROPERTY RTIGEN_OUTPUT_DIR)
add_test(NAME mhe_lti_gen_c89_and_cortex_m7
  COMMAND sh "${PROJECT_SOURCE_DIR}/tests/ocp/check_embedded.sh" "${dir}")
set_tests_properties(mhe_lti_gen_c89_and_cortex_m7 PROPERTIES LABELS unit)
