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

rtigen_add_gtest(test_precision LABEL unit SOURCES test_precision.cpp
  LIBS rtigen_core nlohmann_json::nlohmann_json)

rtigen_add_gtest(test_single_closed_loop LABEL integration TIMEOUT 900
  SOURCES test_single_closed_loop.cpp LIBS rtigen_sim nlohmann_json::nlohmann_json)
target_compile_definitions(test_single_closed_loop PRIVATE
  RTIGEN_SIM="$<TARGET_FILE:rtigen-sim>" RTIGEN_SIM_SINGLE="$<TARGET_FILE:rtigen-sim-single>")
add_dependencies(test_single_closed_loop rtigen-sim rtigen-sim-single)
