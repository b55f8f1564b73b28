# Single precision (issue 27).
#  - every models/*.rti generated with --precision single: strict C89 with
#    -Wdouble-promotion -Wfloat-conversion on the host and the Cortex-M4F, and no
#    double-precision helper (__aeabi_d*) in any Cortex-M4F object (check_single.sh);
#  - the dialect printer and the DSL's `precision` statement (test_precision);
#  - the closed loops in single against double (test_single_closed_loop, rtigen-sim-single).
file(GLOB model_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/models/*.rti")
file(GLOB_RECURSE model_deps CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/models/*.rti")
foreach(file ${model_files})
  get_filename_component(name "${file}" NAME_WE)
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/single_${name}")
  add_custom_command(OUTPUT "${dir}/report.json"
    COMMAND rtigen "${file}" -o "${dir}" --precision single -q
    DEPENDS rtigen ${model_deps}
    COMMENT "rtigen --precision single ${name}.rti" VERBATIM)
  add_custom_target(precision_single_${name} ALL DEPENDS "${dir}/report.json")
  add_test(NAME precision.single_${name}_float_only
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/check_single.sh" "${dir}")
  set_tests_properties(precision.single_${name}_float_only PROPERTIES LABELS unit TIMEOUT 600)
endforeach()

# The check itself finds double arithmetic that no compiler warning shows (explicit casts).
add_test(NAME precision.check_single_finds_hidden_double
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/check_single.sh" "${CMAKE_CURRENT_SOURCE_DIR}/double_fixture")
set_tests_properties(precision.check_single_finds_hidden_double PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "FAIL: uses_double.c calls [1-9][0-9]* double-precision helpers")

# A precision the generator does not know: exit status 2, nothing written.
add_test(NAME precision.cli_rejects_an_unknown_precision
  COMMAND sh -c "\"$0\" \"$1\" -o \"$2\" --precision half; test $? -eq 2 && test ! -e \"$2\""
          $<TARGET_FILE:rtigen> "${PROJECT_SOURCE_DIR}/models/pendulum.rti"
          "${CMAKE_CURRENT_BINARY_DIR}/half")
set_tests_properties(precision.cli_rejects_an_unknown_precision PROPERTIES LABELS unit)

rtigen_add_gtest(test_precision LABEL unit SOURCES test_precision.cpp
  LIBS rtigen_core nlohmann_json::nlohmann_json)

rtigen_add_gtest(test_single_closed_loop LABEL integration TIMEOUT 900
  SOURCES test_single_closed_loop.cpp LIBS rtigen_sim nlohmann_json::nlohmann_json)
target_compile_definitions(test_single_closed_loop PRIVATE
  RTIGEN_SIM="$<TARGET_FILE:rtigen-sim>" RTIGEN_SIM_SINGLE="$<TARGET_FILE:rtigen-sim-single>")
add_dependencies(test_single_closed_loop rtigen-sim rtigen-sim-single)
