# The generated MHE: exactness on a linear system (Kalman filter), robustness, builds.
rtigen_add_generated(mhe_lti_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/lti.rti"
  SOURCES lti_model.c lti_model_interface.c lti_mhe.c lti_mhe_interface.c lti_model.h lti_mhe.h)
rtigen_add_gtest(test_mhe_kalman LABEL unit SOURCES test_mhe_kalman.cpp
  LIBS mhe_lti_gen Eigen3::Eigen rtigen_test_heap_counter)
get_property(dir TARGET mhe_lti_gen PROPERTY RTIGEN_OUTPUT_DIR)
add_test(NAME mhe_lti_gen_c89_and_cortex_m7
  COMMAND sh "${PROJECT_SOURCE_DIR}/tests/ocp/check_embedded.sh" "${dir}")
set_tests_properties(mhe_lti_gen_c89_and_cortex_m7 PROPERTIES LABELS unit)

# NMPC + MHE in closed loop on the cart with a friction that jumps.
rtigen_add_generated(mhe_cart_gen MODEL "${PROJECT_SOURCE_DIR}/models/cart_friction.rti"
  SOURCES cart_model.c cart_estimation_model.c cart_nmpc.c cart_mhe.c
          cart_model.h cart_estimation_model.h cart_nmpc.h cart_mhe.h)
rtigen_add_gtest(test_mhe_closed_loop LABEL integration SOURCES test_closed_loop_estimation.cpp
  LIBS mhe_cart_gen)

# Refused measurement entries: weight 0 in the window, against the Kalman filter.
rtigen_add_generated(mhe_lti2_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/lti2.rti"
  SOURCES lti2_model.c lti2_model_interface.c lti2_mhe.c lti2_mhe_interface.c lti2_model.h lti2_mhe.h)
rtigen_add_gtest(test_mhe_refused LABEL unit SOURCES test_mhe_refused.cpp
  LIBS mhe_lti2_gen Eigen3::Eigen)

# The MHE's QP cap at run time: capped, reported, usable; SOLVED again once lifted.
rtigen_add_gtest(test_mhe_qp_cap LABEL unit SOURCES test_mhe_qp_cap.cpp LIBS mhe_cart_gen)
