# Checks over every model file of the project, found by globbing models/ and tests/ (a new
# file is covered without being listed here):
#  - every generated file of every models/*.rti through the strict C89 host compiler and
#    the Cortex-M7 one, no heap or stdio symbol (tests/ocp/check_embedded.sh);
#  - every solver (each `ocp` and `mhe` block of every file) against the property that no
#    state survives from one sample into the next but the plan and its warm starts
#    (plan_property.hpp);
#  - every solver of models/ under injected faults (fault_injection.hpp): the output
#    contract, recovery without a user call, 1 and 2 threads bitwise the same.
set(every_dir "${CMAKE_CURRENT_BINARY_DIR}")
file(GLOB model_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/models/*.rti")
file(GLOB_RECURSE test_model_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/*.rti")
list(SORT model_files)
list(SORT test_model_files)

# The generator over one file into its own folder; sets <out_dir> and adds the target.
function(every_generate file out_var)
  get_filename_component(name "${file}" NAME_WE)
  get_filename_component(parent "${file}" DIRECTORY)
  get_filename_component(parent "${parent}" NAME)
  set(dir "${every_dir}/gen_${parent}_${name}")
  file(GLOB siblings "${parent}/*.rti")
  add_custom_command(OUTPUT "${dir}/report.json"
    COMMAND rtigen "${file}" -o "${dir}" -q
    DEPENDS rtigen "${file}" ${siblings}
    COMMENT "rtigen ${parent}/${name}.rti (every_model)" VERBATIM)
  add_custom_target(every_gen_${parent}_${name} ALL DEPENDS "${dir}/report.json")
  set(${out_var} "${dir}" PARENT_SCOPE)
endfunction()

foreach(file ${model_files})
  get_filename_component(name "${file}" NAME_WE)
  every_generate("${file}" dir)
  add_test(NAME every_model_${name}_c89_and_cortex_m7
    COMMAND sh "${PROJECT_SOURCE_DIR}/tests/ocp/check_embedded.sh" "${dir}")
  set_tests_properties(every_model_${name}_c89_and_cortex_m7 PROPERTIES LABELS unit)
endforeach()

# The solvers of a file: its `ocp NAME of` and `mhe NAME of` lines.
set(plan_sources)
set(plan_libs)
set(fault_sources)
set(fault_libs)
foreach(file ${model_files} ${test_model_files})
  file(STRINGS "${file}" blocks REGEX "^[ \t]*(ocp|mhe)[ \t]+[A-Za-z_][A-Za-z_0-9]*[ \t]+of[ \t]")
  if(NOT blocks)
    continue()
  endif()
  get_filename_component(name "${file}" NAME_WE)
  get_filename_component(parent "${file}" DIRECTORY)
  get_filename_component(parent "${parent}" NAME)
  set(lib every_lib_${parent}_${name})
  set(dir "${every_dir}/${lib}")
  set(srcs)
  foreach(line ${blocks})
    string(REGEX MATCH "^[ \t]*(ocp|mhe)[ \t]+([A-Za-z_][A-Za-z_0-9]*)[ \t]+of[ \t]+([A-Za-z_][A-Za-z_0-9]*)"
      m "${line}")
    set(kind "${CMAKE_MATCH_1}")
    set(P "${CMAKE_MATCH_2}")
    set(MODEL "${CMAKE_MATCH_3}")
    string(TOUPPER "${P}" PU)
    # the solver, its host descriptor, and its model's right-hand side (the fault
    # test's plant) with the model's descriptor
    list(APPEND srcs ${P}.c ${P}.h ${P}_interface.c ${MODEL}_model.c ${MODEL}_model_interface.c)
    set(HEADER "${dir}/${P}.h")
    if(kind STREQUAL "mhe")
      set(MHE 1)
    else()
      set(MHE 0)
    endif()
    configure_file(solver_adapter.hpp.in "${every_dir}/adapter_${P}.hpp" @ONLY)
    configure_file(plan_property_solver.cpp.in "${every_dir}/plan_${P}.cpp" @ONLY)
    list(APPEND plan_sources "${every_dir}/plan_${P}.cpp")
    if(parent STREQUAL "models")
      configure_file(fault_solver.cpp.in "${every_dir}/fault_${P}.cpp" @ONLY)
      list(APPEND fault_sources "${every_dir}/fault_${P}.cpp")
    endif()
  endforeach()
  # a model's external C functions: the generator copies each user file beside its code
  file(STRINGS "${file}" externals REGEX "^[ \t]*external[ \t].*from[ \t]+\"[^\"]+\"")
  set(deps)
  foreach(line ${externals})
    string(REGEX MATCH "from[ \t]+\"([^\"]+)\"" m "${line}")
    get_filename_component(user_file "${CMAKE_MATCH_1}" NAME)
    list(APPEND srcs "${user_file}")
    get_filename_component(file_dir "${file}" DIRECTORY)
    list(APPEND deps "${file_dir}/${CMAKE_MATCH_1}")
  endforeach()
  list(REMOVE_DUPLICATES srcs)
  rtigen_add_generated(${lib} MODEL "${file}" SOURCES ${srcs} ARGS -q DEPENDS ${deps})
  list(APPEND plan_libs ${lib})
  if(parent STREQUAL "models")
    list(APPEND fault_libs ${lib})
  endif()
endforeach()

rtigen_add_gtest(test_plan_property LABEL unit
  SOURCES ${plan_sources} LIBS ${plan_libs})
target_include_directories(test_plan_property PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

rtigen_add_gtest(test_fault_injection LABEL integration
  SOURCES ${fault_sources} LIBS ${fault_libs})
target_include_directories(test_fault_injection PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
