# C emitters: one function from a DAG, a model's functions, and (included files) the
# integrator and solver units.
target_sources(rtigen_core PRIVATE algebraic.cpp c_function.cpp c_number.cpp model_emitter.cpp kernel_text.cpp
  solver_emitter.cpp solver_memory.cpp struct_layout.cpp host_adapters.cpp
  external_functions.cpp solver_layout.cpp solver_costs.cpp solver_perstage.cpp solver_header.cpp kit_example.cpp kit_emitter.cpp solver_ranges.cpp memory_guard.cpp
  table_functions.cpp rounding_emitter.cpp product_kernels.cpp)
foreach(part integrator solver)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake")
  endif()
endforeach()
