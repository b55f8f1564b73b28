# The paper's closed-loop vehicle scenario (issue 6): NMPC + MHE on scenarios/icy_obstacles.toml,
# through the simulator's library (rtigen_sim_registry links the generated vehicle solvers).
rtigen_add_gtest(test_vehicle_scenario LABEL scenario TIMEOUT 300
  SOURCES test_vehicle_scenario.cpp LIBS rtigen_sim_registry)

# Table 3 of the paper: prepare / feedback timings of both solvers over a run, and the
# preparation speedup at 2 threads against 1 (ctest -L bench -V prints the table).
add_executable(bench_vehicle bench_vehicle.cpp machine_probe.cpp)
target_link_libraries(bench_vehicle PRIVATE rtigen_sim_registry)
target_include_directories(bench_vehicle PRIVATE "${PROJECT_SOURCE_DIR}/tests/ocp")  # bench_common.hpp
target_compile_definitions(bench_vehicle PRIVATE RTIGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Beside the times, both solvers' instructions per call (bench.instructions_x86_arm, the
# fixture; where valgrind and QEMU are).
add_test(NAME bench.vehicle_table3
  COMMAND bench_vehicle "${PROJECT_BINARY_DIR}/bench_vehicle.json"
          --instructions "${PROJECT_BINARY_DIR}/bench_instructions.json")
set_tests_properties(bench.vehicle_table3 PROPERTIES LABELS bench TIMEOUT 900
  FIXTURES_REQUIRED bench_instructions)

# A failing interval in either solver's preparation: a status, not a hang, at 1-3 threads.
rtigen_add_gtest(test_vehicle_failure LABEL unit TIMEOUT 120
  SOURCES test_vehicle_failure.cpp LIBS rtigen_sim_registry)

# The task timeline (scripts/perf/task_timeline.py, a developer's tool) still finds the
# condensing's tasks in both generated vehicle solvers, and its copy compiles: a template
# change that moves them fails here, not in the next round's measurements.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  foreach(solver mhe nmpc)
    if(solver STREQUAL "mhe")
      set(gen_dir "${PROJECT_BINARY_DIR}/runtime/sim/sim_gen_vehicle_mhe")
    else()
      set(gen_dir "${PROJECT_BINARY_DIR}/runtime/sim/sim_gen_vehicle")
    endif()
    set(copy "${CMAKE_CURRENT_BINARY_DIR}/task_timeline_${solver}.c")
    add_test(NAME perf.task_timeline_instruments_${solver}
      COMMAND sh -c "\"$0\" \"$1\" --build \"$2\" --solver ${solver} --instrument-only \"$3\" && \"$4\" -fopenmp -std=gnu99 -Wall -Werror -fsyntax-only -I\"$5\" -I\"$6\" \"$3\""
              ${Python3_EXECUTABLE} "${PROJECT_SOURCE_DIR}/scripts/perf/task_timeline.py"
              "${PROJECT_BINARY_DIR}" "${copy}" "${CMAKE_C_COMPILER}" "${gen_dir}"
              "${PROJECT_SOURCE_DIR}/generator/kernels")
    set_tests_properties(perf.task_timeline_instruments_${solver} PROPERTIES LABELS unit TIMEOUT 120)
  endforeach()
endif()
