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

# The powertrain vehicle (models/vehicle_powertrain.rti) in closed loop on
# scenarios/gear_hill.toml: rtigen-sim's criteria, and the rounded gear, the engine speed
# and the dwell recomputed from its log (check_gear_hill.py; about 5 s).
add_test(NAME scenario.gear_hill
  COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/check_gear_hill.py" $<TARGET_FILE:rtigen-sim>
          "${PROJECT_SOURCE_DIR}/scenarios/gear_hill.toml" "${PROJECT_BINARY_DIR}/scenario-runs/gear_hill")
set_tests_properties(scenario.gear_hill PROPERTIES LABELS "scenario;integration" TIMEOUT 300)
# The paper's obstacle course with the powertrain (tests/gears/vehicle_gears.rti): the
# obstacles cleared, the engine speed within its bounds in the applied gear, the dwell
# (rtigen-sim's criteria; about 2 s).
add_test(NAME scenario.gear_obstacle
  COMMAND rtigen-sim "${PROJECT_SOURCE_DIR}/scenarios/gear_obstacle.toml"
          --out "${PROJECT_BINARY_DIR}/scenario-runs/gear_obstacle" -q)
set_tests_properties(scenario.gear_obstacle PROPERTIES LABELS "scenario;integration" TIMEOUT 300)
# Its convexified solver's C: strict C89 (with and without OpenMP), Cortex-M7, no heap
# (the folder rtigen-sim's build generates).
get_property(vehicle_gears_dir TARGET sim_gen_vehicle_gears PROPERTY RTIGEN_OUTPUT_DIR)
add_test(NAME gears_vehicle_gears_c89_and_cortex_m7
  COMMAND sh "${PROJECT_SOURCE_DIR}/tests/ocp/check_embedded.sh" "${vehicle_gears_dir}")
set_tests_properties(gears_vehicle_gears_c89_and_cortex_m7 PROPERTIES LABELS integration TIMEOUT 900)

# The cost of the convexification: instructions per prepare and feedback (callgrind) of
# the powertrain NMPC against the same OCP with the gear fixed (`make bench`).
find_program(RTIGEN_GEARS_VALGRIND valgrind)
if(RTIGEN_GEARS_VALGRIND)
  add_test(NAME bench_gears_powertrain_instructions
    COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/bench_powertrain.py" $<TARGET_FILE:rtigen>
            "${CMAKE_CURRENT_BINARY_DIR}/bench_powertrain")
  set_tests_properties(bench_gears_powertrain_instructions PROPERTIES LABELS bench TIMEOUT 900)
endif()
