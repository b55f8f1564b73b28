# The rtigen command as a user runs it: exit codes, diagnostics, no partial output,
# report.json, deterministic output, and the C it writes compiles strictly.
rtigen_add_gtest(test_rtigen_cli LABEL unit SOURCES test_rtigen_cli.cpp
  LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_rtigen_cli rtigen)
target_compile_definitions(test_rtigen_cli PRIVATE RTIGEN_EXE="$<TARGET_FILE:rtigen>")
