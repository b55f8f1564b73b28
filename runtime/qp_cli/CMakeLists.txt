# rtigen-qp: the dense QP kernels on Maros-Meszaros files, and the reader/driver the QP
# tests share.
add_library(rtigen_qp_driver STATIC mm_reader.cpp qp_driver.cpp qp_report.cpp)
target_include_directories(rtigen_qp_driver PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rtigen_qp_driver PUBLIC rti_kernels PRIVATE nlohmann_json::nlohmann_json)

add_executable(rtigen-qp rtigen_qp_main.cpp)
target_link_libraries(rtigen-qp PRIVATE rtigen_qp_driver rtigen_version CLI11::CLI11)
