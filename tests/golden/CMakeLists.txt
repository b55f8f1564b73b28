# The generated C of every model in models/ against a committed table of hashes
# (generated.sha256): a refactoring of the generator must leave every byte as it was.
# scripts/update-generated-hashes.sh refreshes the table when a change is meant to
# alter the output.
add_test(NAME golden_generated_files
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/check-generated.sh" "$<TARGET_FILE:rtigen>"
          "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(golden_generated_files PROPERTIES LABELS unit TIMEOUT 300)
