# The generated folder of every model in models/ as a build kit (issue 28): built from
# the folder alone with its CMakeLists.txt, with its Makefile, and for a Cortex-M7, and
# its examples run (check_kit.sh). One test per model file (a glob, not a list).
file(GLOB kit_models CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/models/*.rti")
foreach(model ${kit_models})
  get_filename_component(name "${model}" NAME_WE)
  add_test(NAME kit_${name}
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/check_kit.sh" "$<TARGET_FILE:rtigen>" "${model}"
            "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(kit_${name} PROPERTIES LABELS integration TIMEOUT 900)
endforeach()
# A model that calls an external C function (tests/ocp_casadi/external.rti): the kit
# copies the user's file and builds it as <model>_external.
add_test(NAME kit_external_function
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/check_kit.sh" "$<TARGET_FILE:rtigen>"
          "${PROJECT_SOURCE_DIR}/tests/ocp_casadi/external.rti" "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(kit_external_function PROPERTIES LABELS integration TIMEOUT 900)
