# The generated solvers as an ECU runs them: their RAM as the generator states it
# (<PREFIX>_MEMORY_BYTES against sizeof, host and Cortex-M7), their Cortex-M7 code and
# worst-case stack (the bench JSON bench_footprint.json), and closed loops as
# bare-metal images on QEMU's MPS2 boards against the host build of the same C.
# Label embedded (`make embedded`); the quick ones run in `make test` too.
find_package(Python3 COMPONENTS Interpreter)
find_program(RTIGEN_ARM_GCC arm-none-eabi-gcc)
find_program(RTIGEN_QEMU_ARM qemu-system-arm)
if(NOT Python3_Interpreter_FOUND OR NOT RTIGEN_ARM_GCC)
  return()
endif()
set(here "${CMAKE_CURRENT_SOURCE_DIR}")
set(work "${CMAKE_CURRENT_BINARY_DIR}")

# The paper's NMPC + MHE stay within the RAM they take now (issue 27 aims at 1.0 MB in
# double and 0.5 MB in single; see docs/embedded.md): a change that makes them larger fails.
add_test(NAME embedded.memory_bytes_is_sizeof
  COMMAND ${Python3_EXECUTABLE} "${here}/footprint.py" --rtigen $<TARGET_FILE:rtigen>
          --work "${work}/memory" --memory-only
          --ram-budget vehicle_nmpc+vehicle_est=922000:474000)
set_tests_properties(embedded.memory_bytes_is_sizeof PROPERTIES LABELS unit TIMEOUT 600)

add_test(NAME embedded.footprint_cortex_m7
  COMMAND ${Python3_EXECUTABLE} "${here}/footprint.py" --rtigen $<TARGET_FILE:rtigen>
          --work "${work}/footprint" --json "${PROJECT_BINARY_DIR}/bench_footprint.json")
set_tests_properties(embedded.footprint_cortex_m7 PROPERTIES LABELS "embedded;bench" TIMEOUT 1800)

if(NOT RTIGEN_QEMU_ARM)
  return()
endif()
# <loop>_<cpu>_<precision>: the Cortex-M7 (mps2-an500) in double, the Cortex-M4F
# (mps2-an386, single-precision FPU) in single; the pendulum's and crane's double
# loops take about a minute and run in `make test`.
foreach(cfg "pendulum;m7;double;integration" "crane;m7;double;integration"
            "vehicle;m7;double;embedded" "pendulum;m4;single;embedded"
            "crane;m4;single;embedded" "vehicle;m4;single;embedded")
  list(GET cfg 0 loop)
  list(GET cfg 1 cpu)
  list(GET cfg 2 precision)
  list(GET cfg 3 label)
  set(name embedded.qemu_${loop}_${cpu}_${precision})
  add_test(NAME ${name}
    COMMAND ${Python3_EXECUTABLE} "${here}/run_loop.py" --rtigen $<TARGET_FILE:rtigen>
            --loop ${loop} --cpu ${cpu} --precision ${precision} --qemu "${RTIGEN_QEMU_ARM}"
            --work "${work}/${loop}_${cpu}_${precision}"
            --json "${PROJECT_BINARY_DIR}/bench_qemu_${loop}_${cpu}_${precision}.json")
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 1800)
endforeach()

# Instructions per prepare / feedback: x86-64 -O2 and -O3 (callgrind) beside the
# Cortex-M7's in double and the Cortex-M4F's in single (the QEMU loops' JSON above, or a
# run of them): `make bench` prints them. The fixture bench_instructions: bench_rti and
# bench.vehicle_table3 print its rows for their solvers.
find_program(RTIGEN_VALGRIND valgrind)
if(RTIGEN_VALGRIND)
  add_test(NAME bench.instructions_x86_arm
    COMMAND ${Python3_EXECUTABLE} "${here}/instructions.py" --rtigen $<TARGET_FILE:rtigen>
            --work "${work}/instructions" --qemu-json-dir "${PROJECT_BINARY_DIR}"
            --json "${PROJECT_BINARY_DIR}/bench_instructions.json")
  set_tests_properties(bench.instructions_x86_arm PROPERTIES LABELS bench TIMEOUT 3600
    FIXTURES_SETUP bench_instructions)
endif()
