# The generated RTI NMPC solvers: closed loop, robustness, the C89 / Cortex-M7 builds,
# and the timing benchmark.
set(models "${PROJECT_SOURCE_DIR}/models")
rtigen_add_generated(ocp_pendulum_gen MODEL "${models}/pendulum.rti"
  SOURCES pendulum_model.c pendulum_model_interface.c pendulum_swingup.c
          pendulum_swingup_interface.c pendulum_model.h pendulum_swingup.h)
rtigen_add_generated(ocp_crane_gen MODEL "${models}/crane.rti"
  SOURCES crane_model.c crane_model_interface.c crane_nmpc.c crane_nmpc_interface.c
          crane_nmpc50.c crane_nmpc50_interface.c crane_limited.c crane_model.h crane_nmpc.h
          crane_nmpc50.h crane_limited.h)
# The paper's vehicle NMPC (nx 15, nu 6 + 1 slack, N 20), for the benchmark.
rtigen_add_generated(ocp_vehicle_gen MODEL "${models}/vehicle_nmpc.rti"
  SOURCES vehicle_model.c vehicle_nmpc.c vehicle_model.h vehicle_nmpc.h)

rtigen_add_gtest(test_rti_closed_loop LABEL integration SOURCES test_closed_loop.cpp
  LIBS ocp_pendulum_gen ocp_crane_gen)
rtigen_add_gtest(test_rti_robustness LABEL unit SOURCES test_robustness.cpp
  LIBS ocp_pendulum_gen rtigen_test_heap_counter)
# `qp max_iterations` / set_max_qp_iterations: honoured, reported, within bounds.
rtigen_add_gtest(test_qp_iteration_limit LABEL unit SOURCES test_qp_iteration_limit.cpp
  LIBS ocp_pendulum_gen)
rtigen_add_gtest(test_gauss_newton_blocks LABEL unit SOURCES test_gauss_newton_blocks.cpp
  LIBS ocp_pendulum_gen Eigen3::Eigen)
# The preparation's interval claims (templates/interval_claims.c) in a C harness.
add_library(interval_claims_harness STATIC interval_claims_harness.c)
target_include_directories(interval_claims_harness PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
  PRIVATE "${PROJECT_SOURCE_DIR}/generator/kernels")
target_link_libraries(interval_claims_harness PUBLIC OpenMP::OpenMP_C)
rtigen_add_gtest(test_interval_claims LABEL unit SOURCES test_interval_claims.cpp
  LIBS interval_claims_harness)

# The strict C89 / Cortex-M7 builds of every generated file of every models/*.rti:
# tests/every_model (check_embedded.sh).
add_custom_target(ocp_generated_all ALL DEPENDS ocp_pendulum_gen ocp_crane_gen ocp_vehicle_gen)

# Chain of masses for the benchmark: one generated unit per n_masses (models/chain.rti,
# solvers chain_n10 .. chain_n80; every ocp block is generated, only the benchmarked
# solvers are compiled), one bench_chain executable per (masses, N).
set(bench_chains)
foreach(cfg "3;20" "5;20" "7;20" "10;20" "4;10" "4;20" "4;40" "4;80")
  list(GET cfg 0 masses)
  list(GET cfg 1 n)
  set(gen ocp_chain_m${masses}_gen)
  if(NOT TARGET ${gen})
    if(masses EQUAL 4)
      set(ns 10 20 40 80)
    else()
      set(ns 20)
    endif()
    set(srcs chain_model.c chain_model.h)
    foreach(k ${ns})
      list(APPEND srcs chain_n${k}.c chain_n${k}.h)
    endforeach()
    rtigen_add_generated(${gen} MODEL "${models}/chain.rti" ARGS -q -D n_masses=${masses}
      SOURCES ${srcs})
  endif()
  get_property(dir TARGET ${gen} PROPERTY RTIGEN_OUTPUT_DIR)
  set(exe bench_chain_m${masses}_n${n})
  add_executable(${exe} bench_chain.cpp)
  target_compile_definitions(${exe} PRIVATE CHAIN_SOLVER=chain_n${n} CHAIN_SOLVER_UC=CHAIN_N${n})
  target_link_libraries(${exe} PRIVATE ${gen} nlohmann_json::nlohmann_json)
  list(APPEND bench_chains --chain $<TARGET_FILE:${exe}>
       --size chain_m${masses}_n${n}=${dir}/chain_n${n}.c)
endforeach()

add_executable(bench_rti bench_rti.cpp)
target_link_libraries(bench_rti PRIVATE ocp_pendulum_gen ocp_crane_gen ocp_vehicle_gen
  nlohmann_json::nlohmann_json)
foreach(m 3 4 5 7 10)
  add_dependencies(bench_rti ocp_chain_m${m}_gen)
endforeach()
find_program(RTIGEN_ARM_GCC arm-none-eabi-gcc)
get_property(pend_dir TARGET ocp_pendulum_gen PROPERTY RTIGEN_OUTPUT_DIR)
get_property(crane_dir TARGET ocp_crane_gen PROPERTY RTIGEN_OUTPUT_DIR)
get_property(vehicle_dir TARGET ocp_vehicle_gen PROPERTY RTIGEN_OUTPUT_DIR)
set(bench_args --size pendulum_swingup=${pend_dir}/pendulum_swingup.c
    --size crane_nmpc=${crane_dir}/crane_nmpc.c --size crane_nmpc50=${crane_dir}/crane_nmpc50.c
    --size vehicle_nmpc=${vehicle_dir}/vehicle_nmpc.c
    ${bench_chains})
if(RTIGEN_ARM_GCC)
  list(APPEND bench_args --arm-gcc ${RTIGEN_ARM_GCC})
endif()
# beside the times, the instructions per call that bench.instructions_x86_arm
# (tests/embedded, the fixture; where valgrind and QEMU are) writes
add_test(NAME bench_rti COMMAND bench_rti "${CMAKE_CURRENT_BINARY_DIR}/bench_rti.json" ${bench_args}
  --instructions "${PROJECT_BINARY_DIR}/bench_instructions.json")
set_tests_properties(bench_rti PROPERTIES LABELS bench FIXTURES_REQUIRED bench_instructions)
# The instruction table from a given JSON: its numbers printed and copied, and a missing
# file or solver said in one line (bench_instructions_check.cmake).
foreach(case table missing)
  add_test(NAME bench_rti_instructions_${case}
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:bench_rti> "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/instructions_check"
            -DCASE=${case} -P "${CMAKE_CURRENT_SOURCE_DIR}/bench_instructions_check.cmake")
  set_tests_properties(bench_rti_instructions_${case} PROPERTIES LABELS unit TIMEOUT 60)
endforeach()
# The bench's loop options in a short paced run (in make test): the QP cap reaches the
# solver (no feedback above 3 iterations) and the p99.9 / distribution lines are printed.
add_test(NAME bench_rti_options_smoke
  COMMAND bench_rti "${CMAKE_CURRENT_BINARY_DIR}/bench_rti_smoke.json" --only pendulum_swingup
          --samples 60 --paced --period-us 200 --warmup 1 --max-qp-iterations 3 --kick-every 20)
set_tests_properties(bench_rti_options_smoke PROPERTIES LABELS unit TIMEOUT 60
  PASS_REGULAR_EXPRESSION "pendulum_swingup +[0-9.]+ +[0-9.]+ [|] all p50 [0-9]+ p99 [0-9]+ max [0-3] [[]")
# The condensing's register-tiled products (emit/product_kernels), every tile form,
# strict C89, against the plain loop bit for bit.
rtigen_add_testgen(product_kernels_sizes GENERATOR product_kernels_testgen
  SOURCE product_kernels_testgen.cpp DIR "${CMAKE_CURRENT_BINARY_DIR}/product_kernels"
  STEM product_kernels_sizes COMMENT "tiled products")
rtigen_add_gtest(test_product_kernels LABEL unit SOURCES test_product_kernels.cpp
  LIBS product_kernels_sizes Eigen3::Eigen)
