add_executable(rtigen main.cpp generate.cpp provenance.cpp)
target_link_libraries(rtigen PRIVATE rtigen_core rtigen_version CLI11::CLI11)
target_include_directories(rtigen PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
