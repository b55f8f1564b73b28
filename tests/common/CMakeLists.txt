# Helpers shared by several test folders.
add_library(rtigen_test_heap_counter STATIC heap_counter.cpp)
target_include_directories(rtigen_test_heap_counter PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
