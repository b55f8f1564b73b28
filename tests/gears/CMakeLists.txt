# Integer controls by outer convexification (docs/dsl.md): the sum-up rounding kernel
# against hand-computed roundings and its bound, and a switched vehicle whose relaxed
# optimum is checked against every gear sequence with at most two shifts.
rtigen_add_gtest(test_sur_rounding LABEL unit SOURCES test_sur_rounding.cpp LIBS rti_kernels)
rtigen_add_generated(gears_gearcar_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/gearcar.rti"
  SOURCES gearcar_model.c gearcar_nmpc.c gearcar_model.h gearcar_nmpc.h)
rtigen_add_gtest(test_gearcar LABEL integration SOURCES test_gearcar.cpp LIBS gears_gearcar_gen)
# The convexified solver's C: strict C89 (with and without OpenMP), Cortex-M7, no heap.
get_property(gearcar_dir TARGET gears_gearcar_gen PROPERTY RTIGEN_OUTPUT_DIR)
add_test(NAME gears_gearcar_c89_and_cortex_m7
  COMMAND sh "${PROJECT_SOURCE_DIR}/tests/ocp/check_embedded.sh" "${gearcar_dir}")
set_tests_properties(gears_gearcar_c89_and_cortex_m7 PROPERTIES LABELS integration)
# The engine-speed bound as vanishing constraints (gearcar_speed.rti): the relaxed plan
# uses a gear only within its bound, and the rounded gear keeps it on the plant in a
# closed loop.
rtigen_add_generated(gears_gearcar_speed_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/gearcar_speed.rti"
  SOURCES gearcar_engine_model.c gearcar_speed.c gearcar_engine_model.h gearcar_speed.h)
rtigen_add_gtest(test_gearcar_speed LABEL integration SOURCES test_gearcar_speed.cpp
  LIBS gears_gearcar_speed_gen)
get_property(gearcar_speed_dir TARGET gears_gearcar_speed_gen PROPERTY RTIGEN_OUTPUT_DIR)
add_test(NAME gears_gearcar_speed_c89_and_cortex_m7
  COMMAND sh "${PROJECT_SOURCE_DIR}/tests/ocp/check_embedded.sh" "${gearcar_speed_dir}")
set_tests_properties(gears_gearcar_speed_c89_and_cortex_m7 PROPERTIES LABELS integration)
