# rtigen_add_solver(<target> MODEL <file.rti> [SOLVERS <name> ...]
#                   [PRECISION single|double] [OPENMP] [THREADS_MAX <n>]
#                   [ARGS <generator options> ...])
#
# Runs the rtigen generator (the target rtigen::rtigen: installed, or built in the same
# tree) at build time on MODEL into ${CMAKE_CURRENT_BINARY_DIR}/<target>/ and compiles
# the named solvers (default: every `ocp`/`mhe` block of MODEL itself; name them when
# the blocks are in included files) into the static C library <target>, whose users get
# the folder as include directory and libm. Every .rti file beside MODEL is a
# dependency, so an edit in an included file regenerates too.
#   PRECISION  forwarded as `--precision` when the generator accepts it; otherwise
#              `single` defines <SOLVER>_SINGLE for the solver (float arithmetic with
#              the double-precision generated code), `double` is the default.
#   OPENMP     links OpenMP (prepare's intervals in parallel, set_threads); without it
#              the OpenMP pragmas are ignored and the code is serial.
#   THREADS_MAX  forwarded as `--threads-max`: the integrator scratches the solver's
#              struct holds, one per thread prepare may run. Default: the generator's
#              (2) with OPENMP, 1 without (a serial build uses one; on a single-core
#              microcontroller the others are RAM for nothing).
function(rtigen_add_solver target)
  cmake_parse_arguments(S "OPENMP" "MODEL;PRECISION;THREADS_MAX" "SOLVERS;ARGS" ${ARGN})
  if(NOT S_MODEL)
    message(FATAL_ERROR "rtigen_add_solver(${target}): MODEL is required")
  endif()
  get_filename_component(model "${S_MODEL}" ABSOLUTE)
  if(NOT EXISTS "${model}")
    message(FATAL_ERROR "rtigen_add_solver(${target}): no model file ${model}")
  endif()
  if(NOT S_SOLVERS)
    file(STRINGS "${model}" blocks REGEX "^[ \t]*(ocp|mhe)[ \t]+[A-Za-z_][A-Za-z0-9_]*[ \t]+of")
    foreach(b ${blocks})
      string(REGEX REPLACE "^[ \t]*(ocp|mhe)[ \t]+([A-Za-z_][A-Za-z0-9_]*).*" "\\2" name "${b}")
      list(APPEND S_SOLVERS ${name})
    endforeach()
    if(NOT S_SOLVERS)
      message(FATAL_ERROR "rtigen_add_solver(${target}): ${S_MODEL} has no ocp/mhe block; "
                          "name the solvers with SOLVERS")
    endif()
  endif()
  set(args ${S_ARGS})
  set(defs)
  if(S_PRECISION)
    if(NOT S_PRECISION MATCHES "^(single|double)$")
      message(FATAL_ERROR "rtigen_add_solver(${target}): PRECISION is single or double")
    endif()
    if(RTIGEN_GENERATOR_HAS_PRECISION)
      list(APPEND args --precision ${S_PRECISION})
    elseif(S_PRECISION STREQUAL "single")
      foreach(s ${S_SOLVERS})
        string(TOUPPER "${s}" S)
        list(APPEND defs ${S}_SINGLE)
      endforeach()
    endif()
  endif()
  if(S_THREADS_MAX)
    if(NOT S_THREADS_MAX MATCHES "^[1-9][0-9]*$")
      message(FATAL_ERROR "rtigen_add_solver(${target}): THREADS_MAX is a positive integer")
    endif()
    list(APPEND args --threads-max ${S_THREADS_MAX})
  elseif(NOT S_OPENMP AND RTIGEN_GENERATOR_HAS_THREADS_MAX)
    list(APPEND args --threads-max 1)
  endif()
  get_filename_component(model_dir "${model}" DIRECTORY)
  file(GLOB siblings "${model_dir}/*.rti" "${model_dir}/*/*.rti")
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/${target}")
  set(outs "${dir}/report.json")
  set(csrcs)
  foreach(s ${S_SOLVERS})
    list(APPEND outs "${dir}/${s}.c" "${dir}/${s}.h" "${dir}/${s}_internal.h")
    list(APPEND csrcs "${dir}/${s}.c")
  endforeach()
  get_target_property(gen_imported rtigen::rtigen IMPORTED)
  if(gen_imported)
    set(gen_dep "$<TARGET_FILE:rtigen::rtigen>")
  else()
    get_target_property(gen_dep rtigen::rtigen ALIASED_TARGET)
  endif()
  add_custom_command(OUTPUT ${outs}
    COMMAND "$<TARGET_FILE:rtigen::rtigen>" "${model}" -q -o "${dir}" ${args}
    DEPENDS ${gen_dep} "${model}" ${siblings}
    COMMENT "rtigen ${S_MODEL} -> ${target}" VERBATIM)
  add_library(${target} STATIC ${csrcs})
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${dir}>")
  target_compile_definitions(${target} PUBLIC ${defs})
  set_target_properties(${target} PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF
    POSITION_INDEPENDENT_CODE ON RTIGEN_OUTPUT_DIR "${dir}")
  find_library(RTIGEN_LIBM m)
  if(RTIGEN_LIBM)
    target_link_libraries(${target} PUBLIC ${RTIGEN_LIBM})
  endif()
  if(S_OPENMP)
    find_package(OpenMP REQUIRED COMPONENTS C)
    target_link_libraries(${target} PUBLIC OpenMP::OpenMP_C)
  endif()
endfunction()
