# C89 kernels: compiled as they are (prefix rti_) into rti_kernels for host tools and
# tests, and embedded into the generator, which copies them into generated solvers.
set(RTIGEN_KERNEL_FILES)
file(GLOB RTIGEN_KERNEL_FILES CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*.c" "${CMAKE_CURRENT_SOURCE_DIR}/*.h")
file(GLOB kernel_c CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.c")
# templates/: kernels that need a generated unit's sizes and functions around them;
# embedded only (the solver tests compile them inside generated units).
file(GLOB kernel_templates CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/templates/*")
list(APPEND RTIGEN_KERNEL_FILES ${kernel_templates})
# qp_dense/: the parts of qp_dense.c, which includes them (one translation unit); not
# compiled on their own, embedded so that the generator copies them in at their include.
file(GLOB kernel_parts CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/qp_dense/*.c")
list(APPEND RTIGEN_KERNEL_FILES ${kernel_parts})
if(kernel_c)
  add_library(rti_kernels STATIC ${kernel_c})
else()
  add_library(rti_kernels INTERFACE)
endif()
if(kernel_c)
  target_include_directories(rti_kernels PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
  set_target_properties(rti_kernels PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
  target_compile_options(rti_kernels PRIVATE -Wall -Wextra -pedantic-errors)
  target_link_libraries(rti_kernels PUBLIC m)
endif()
# The embedded text is its own library: custom-command outputs are visible only to
# targets of the folder that declares them.
add_library(rtigen_kernel_text STATIC)
target_include_directories(rtigen_kernel_text PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
rtigen_embed_kernels(TARGET rtigen_kernel_text FILES ${RTIGEN_KERNEL_FILES})
target_link_libraries(rtigen_core PUBLIC rtigen_kernel_text)
