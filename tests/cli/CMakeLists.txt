# The rtigen command as a user runs it: exit codes, diagnostics, no partial output,
# report.json, deterministic output, and the C it writes compiles strictly.
rtigen_add_gtest(test_rtigen_cli LABEL unit SOURCES test_rtigen_cli.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_rtigen_cli rtigen)
target_compile_definitions(test_rtigen_cli PRIVATE RTIGEN_EXE="$<TARGET_FILE:rtigen>")

# --version on the three executables and the provenance stamp of generated files.
rtigen_add_gtest(test_version LABEL unit SOURCES test_version.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_version rtigen rtigen-sim rtigen-qp)
target_compile_definitions(test_version PRIVATE RTIGEN_EXE="$<TARGET_FILE:rtigen>"
  RTIGEN_SIM_EXE="$<TARGET_FILE:rtigen-sim>" RTIGEN_QP_EXE="$<TARGET_FILE:rtigen-qp>"
  RTIGEN_PROJECT_VERSION="${PROJECT_VERSION}")

# The solver headers of the kit: the documented API, named rows, the MHE's own text.
rtigen_add_gtest(test_kit_header LABEL unit SOURCES test_kit_header.cpp)
add_dependencies(test_kit_header rtigen)
target_compile_definitions(test_kit_header PRIVATE RTIGEN_EXE="$<TARGET_FILE:rtigen>")

# The guard rails: memory in the report, --max-memory, declared ranges in the C.
rtigen_add_gtest(test_cli_guards LABEL unit SOURCES test_cli_guards.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_guards rtigen)
target_compile_definitions(test_cli_guards PRIVATE RTIGEN_EXE="$<TARGET_FILE:rtigen>")

# The generated setters' input checks on the pendulum and vehicle NMPCs (tests/ocp
# generates both).
if(NOT RTIGEN_TEST_FOLDERS OR "ocp" IN_LIST RTIGEN_TEST_FOLDERS)
  rtigen_add_gtest(test_input_checks LABEL unit SOURCES test_input_checks.cpp
    LIBS ocp_pendulum_gen ocp_vehicle_gen)
endif()
