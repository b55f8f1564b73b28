add_executable(rtigen main.cpp)
target_link_libraries(rtigen PRIVATE rtigen_core CLI11::CLI11)
