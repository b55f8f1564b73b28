# Tests of the closed-loop runtime (runtime/sim): unit tests on hand-written and generated
# models and on fake solvers; scenario tests once the generated solvers exist.
rtigen_add_generated(sim_test_oscillator MODEL "${CMAKE_CURRENT_SOURCE_DIR}/oscillator.rti"
  SOURCES sim_oscillator_model.c sim_oscillator_model_interface.c sim_oscillator_model.h)
rtigen_add_generated(sim_test_spatial MODEL "${CMAKE_CURRENT_SOURCE_DIR}/spatial.rti"
  SOURCES sim_spatial_model.c sim_spatial_model_interface.c sim_spatial_model.h)
foreach(t sim_test_oscillator sim_test_spatial)
  target_include_directories(${t} PUBLIC "${PROJECT_SOURCE_DIR}/generator/kernels")
endforeach()

rtigen_add_gtest(test_sim_unit LABEL unit
  SOURCES test_timing_stats.cpp test_noise.cpp test_scenario_loader.cpp test_rk4_plant.cpp
          test_scenario_overrides.cpp test_faults.cpp
          test_closed_loop.cpp fake_solvers.cpp
  LIBS rtigen_sim_registry sim_test_oscillator sim_test_spatial)
target_include_directories(test_sim_unit PRIVATE "${PROJECT_SOURCE_DIR}/tests")

# The command line: exit codes and output files, on open-loop scenarios.
rtigen_add_gtest(test_sim_cli LABEL unit SOURCES test_cli.cpp test_cli_batch.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_sim_cli PRIVATE RTIGEN_SIM_EXE="$<TARGET_FILE:rtigen-sim>"
  SIM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(test_sim_cli rtigen-sim)

# Closed-loop scenarios with the generated solvers (linked into rtigen-sim).
foreach(scenario pendulum_swingup crane cart_friction)
  add_test(NAME scenario.${scenario}
    COMMAND rtigen-sim "${PROJECT_SOURCE_DIR}/scenarios/${scenario}.toml"
            --out "${PROJECT_BINARY_DIR}/scenario-runs/${scenario}")
  set_tests_properties(scenario.${scenario} PROPERTIES LABELS scenario TIMEOUT 900)
endforeach()

# The paper's scenario with a sensor fault (scenarios/icy_obstacles_*.toml): its criteria
# met through rtigen-sim's exit status, and the fault counted and dealt with (about 2 s
# each).
foreach(scenario icy_obstacles_zero_frame icy_obstacles_gps_glitch icy_obstacles_gps_1e6)
  add_test(NAME scenario.${scenario}
    COMMAND rtigen-sim "${PROJECT_SOURCE_DIR}/scenarios/${scenario}.toml"
            --out "${PROJECT_BINARY_DIR}/scenario-runs/${scenario}" -q)
  set_tests_properties(scenario.${scenario} PROPERTIES LABELS scenario TIMEOUT 300)
endforeach()
rtigen_add_gtest(test_sim_fault_scenarios LABEL scenario TIMEOUT 300
  SOURCES test_fault_scenarios.cpp LIBS rtigen_sim_registry)

# The same closed loops under valgrind's memcheck: an out-of-bounds read or an
# uninitialised value in the generated solvers or the simulator fails the test (the
# numbers alone can hide one: it only made the bend scenario fail at random).
find_program(VALGRIND valgrind)
if(VALGRIND)
  foreach(scenario cart_friction crane pendulum_swingup icy_obstacles)
    add_test(NAME memcheck.${scenario}
      COMMAND ${VALGRIND} --error-exitcode=3 --errors-for-leak-kinds=none -q
              $<TARGET_FILE:rtigen-sim> "${PROJECT_SOURCE_DIR}/scenarios/${scenario}.toml"
              --out "${PROJECT_BINARY_DIR}/scenario-runs/memcheck-${scenario}" -q)
    set_tests_properties(memcheck.${scenario} PROPERTIES LABELS integration TIMEOUT 900)
  endforeach()
endif()
