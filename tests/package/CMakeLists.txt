# rtigen taken in by another project (issue 28): an installed tree through find_package,
# the checkout through add_subdirectory, and the Cortex-M7 toolchain file with the
# generator from the host install (check_package.sh). The install reuses this build.
set(check sh "${CMAKE_CURRENT_SOURCE_DIR}/check_package.sh")
set(args "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME package_install COMMAND ${check} install ${args})
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP rtigen_prefix)
foreach(mode find_package cortex_m7)
  add_test(NAME package_${mode} COMMAND ${check} ${mode} ${args})
  set_tests_properties(package_${mode} PROPERTIES FIXTURES_REQUIRED rtigen_prefix)
endforeach()
add_test(NAME package_subdirectory COMMAND ${check} subdirectory ${args})
set_tests_properties(package_install package_find_package package_subdirectory
  package_cortex_m7 PROPERTIES LABELS integration TIMEOUT 900 RESOURCE_LOCK rtigen_package)
