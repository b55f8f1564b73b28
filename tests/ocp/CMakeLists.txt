# The generated RTI NMPC solvers: closed loop, robustness, the C89 / Cortex-M7 builds,
# and the timing benchmark.
set(models "${PROJECT_SOURCE_DIR}/models")
rtigen_add_generated(ocp_pendulum_gen MODEL "${models}/pendulum.rti"
  SOURCES pendulum_model.c pendulum_model_interface.c pendulum_swingup.c
          pendulum_swingup_interface.c pendulum_model.h pendulum_swingup.h)
rtigen_add_generated(ocp_crane_gen MODEL "${models}/crane.rti"
  SOURCES crane_model.c crane_model_interface.c crane_nmpc.c crane_nmpc_interface.c
          crane_nmpc50.c crane_nmpc50_interface.c crane_model.h crane_nmpc.h crane_nmpc50.h)

rtigen_add_gtest(test_rti_closed_loop LABEL integration SOURCES test_closed_loop.cpp
  LIBS ocp_pendulum_gen ocp_crane_gen)
rtigen_add_gtest(test_rti_robustness LABEL unit SOURCES test_robustness.cpp
  LIBS ocp_pendulum_gen)

# Every generated solver file through the strict host compiler and the Cortex-M7 one,
# and no heap / stdio symbol in the objects.
foreach(gen ocp_pendulum_gen ocp_crane_gen)
  get_property(dir TARGET ${gen} PROPERTY RTIGEN_OUTPUT_DIR)
  add_test(NAME ${gen}_c89_and_cortex_m7
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/check_embedded.sh" "${dir}")
  set_tests_properties(${gen}_c89_and_cortex_m7 PROPERTIES LABELS unit)
endforeach()
add_custom_target(ocp_generated_all ALL DEPENDS ocp_pendulum_gen ocp_crane_gen)

add_executable(bench_rti bench_rti.cpp)
target_link_libraries(bench_rti PRIVATE ocp_pendulum_gen ocp_crane_gen nlohmann_json::nlohmann_json)
add_test(NAME bench_rti COMMAND bench_rti "${CMAKE_CURRENT_BINARY_DIR}/bench_rti.json")
set_tests_properties(bench_rti PROPERTIES LABELS bench)
