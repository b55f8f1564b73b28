# The paper's closed-loop vehicle scenario (issue 6): NMPC + MHE on scenarios/icy_obstacles.toml,
# through the simulator's library (rtigen_sim_registry links the generated vehicle solvers).
rtigen_add_gtest(test_vehicle_scenario LABEL scenario TIMEOUT 300
  SOURCES test_vehicle_scenario.cpp LIBS rtigen_sim_registry)

# Table 3 of the paper: prepare / feedback timings of both solvers over a run, and the
# preparation speedup at 2 threads against 1 (ctest -L bench -V prints the table).
add_executable(bench_vehicle bench_vehicle.cpp machine_probe.cpp)
target_link_libraries(bench_vehicle PRIVATE rtigen_sim_registry)
target_compile_definitions(bench_vehicle PRIVATE RTIGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME bench.vehicle_table3
  COMMAND bench_vehicle "${PROJECT_BINARY_DIR}/bench_vehicle.json")
set_tests_properties(bench.vehicle_table3 PROPERTIES LABELS bench TIMEOUT 900)

# A failing interval in either solver's preparation: a status, not a hang, at 1-3 threads.
rtigen_add_gtest(test_vehicle_failure LABEL unit TIMEOUT 120
  SOURCES test_vehicle_failure.cpp LIBS rtigen_sim_registry)
