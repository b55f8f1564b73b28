# Fuzz drivers for the three readers: the DSL front end, the scenario loader and
# rtigen-qp's reader (docs/testing.md). Each is one LLVMFuzzerTestOneInput.
# - With RTIGEN_FUZZ=ON (clang; the `fuzz` preset, build-fuzz/, `make fuzz`) they link
#   with libFuzzer, AddressSanitizer and UBSan.
# - In every other build the same entry points are linked to a replay runner that feeds
#   regressions/<driver>/ (the inputs the fuzzer once broke on) and the seeds through
#   them: ctests fuzz_replay_<driver>, label unit.
option(RTIGEN_FUZZ "build the libFuzzer drivers (needs clang)" OFF)

set(fuzz_libs_dsl rtigen_core)
set(fuzz_libs_scenario rtigen_sim)
set(fuzz_libs_qp rtigen_qp_driver nlohmann_json::nlohmann_json)
# The seeds, from the checkout: the models, the scenarios, small Maros-Meszaros files
# (copied from shared/data into corpus/qp so that a clone has them).
set(fuzz_seeds_dsl "${PROJECT_SOURCE_DIR}/models" "${PROJECT_SOURCE_DIR}/models/include")
set(fuzz_seeds_scenario "${PROJECT_SOURCE_DIR}/scenarios" "${PROJECT_SOURCE_DIR}/scenarios/campaigns")
set(fuzz_seeds_qp "${CMAKE_CURRENT_SOURCE_DIR}/corpus/qp")

foreach(d dsl scenario qp)
  if(RTIGEN_FUZZ)
    set(target fuzz_${d})
    add_executable(${target} fuzz_${d}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    # for tests/fuzz/run.sh: where the seeds are
    string(REPLACE ";" " " seeds "${fuzz_seeds_${d}}")
    file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${target}.seeds" "${seeds}\n")
  else()
    set(target fuzz_replay_${d})
    add_executable(${target} fuzz_${d}.cpp replay_main.cpp)
    add_test(NAME ${target} COMMAND ${target} "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${d}"
             ${fuzz_seeds_${d}})
    set_tests_properties(${target} PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  target_link_libraries(${target} PRIVATE ${fuzz_libs_${d}})
  target_compile_definitions(${target} PRIVATE RTIGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The readers' error paths found by fuzzing (and the cases issue 34 names).
if(NOT RTIGEN_FUZZ)
  rtigen_add_gtest(test_reader_errors LABEL unit SOURCES test_reader_errors.cpp
    LIBS rtigen_core rtigen_sim)
endif()
