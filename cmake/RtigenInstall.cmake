# cmake --install: the generator (and rtigen-sim, rtigen-qp when built) into bin/, and
# the package (rtigenConfig.cmake, its version file, rtigen_add_solver, the Cortex-M7
# toolchain file) into lib/cmake/rtigen/. The C kernels are embedded in the generator.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(programs rtigen)
if(RTIGEN_BUILD_RUNTIME)
  list(APPEND programs rtigen-sim rtigen-qp)
endif()
install(TARGETS ${programs} RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
set(cfg_dir "${CMAKE_INSTALL_LIBDIR}/cmake/rtigen")
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/rtigenConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/package/rtigenConfig.cmake" INSTALL_DESTINATION "${cfg_dir}"
  PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/package/rtigenConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion
  ARCH_INDEPENDENT)  # a host program and CMake code: usable from a 32-bit cross build
install(FILES "${PROJECT_BINARY_DIR}/package/rtigenConfig.cmake"
  "${PROJECT_BINARY_DIR}/package/rtigenConfigVersion.cmake"
  "${CMAKE_CURRENT_LIST_DIR}/RtigenAddSolver.cmake" DESTINATION "${cfg_dir}")
install(FILES "${CMAKE_CURRENT_LIST_DIR}/toolchains/cortex-m7.cmake"
  DESTINATION "${cfg_dir}/toolchains")
