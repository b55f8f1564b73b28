# The generator: one library (rtigen_core) built from the pipeline stages in the
# sub-folders, and the `rtigen` command on top of it.
add_library(rtigen_core STATIC)
target_include_directories(rtigen_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rtigen_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(rtigen_core PRIVATE -Wall -Wextra)

# Each stage's folder adds its sources to rtigen_core with target_sources().
foreach(stage diagnostics symbolic model dsl ocp emit kernels)
  add_subdirectory(${stage})
endforeach()
add_subdirectory(cli)
