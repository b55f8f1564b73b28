# rtigen_add_generated(<target> MODEL <file.rti> SOURCES <a.c> ... [ARGS ...] [DEPENDS ...])
#
# Runs the generator at build time on MODEL into ${CMAKE_CURRENT_BINARY_DIR}/<target>/
# and compiles the listed generated C files (names relative to that folder) into the
# static C library <target>, whose include directory is that folder. Every .rti file
# beside MODEL is a dependency, so `include`d files trigger regeneration too. The stamp
# leaves the commit out and the generator rewrites only changed files: a new commit
# relinks rtigen and reruns it, but recompiles none of the generated C.
function(rtigen_add_generated target)
  cmake_parse_arguments(G "" "MODEL" "SOURCES;ARGS;DEPENDS" ${ARGN})
  get_filename_component(model "${G_MODEL}" ABSOLUTE)
  get_filename_component(model_dir "${model}" DIRECTORY)
  file(GLOB siblings "${model_dir}/*.rti")
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/${target}")
  set(outs "${dir}/report.json")
  set(csrcs)
  foreach(s ${G_SOURCES})
    list(APPEND outs "${dir}/${s}")
    if(s MATCHES "\\.c$")
      list(APPEND csrcs "${dir}/${s}")
    endif()
  endforeach()
  add_custom_command(OUTPUT ${outs}
    COMMAND rtigen "${model}" -o "${dir}" --stamp-without-commit ${G_ARGS}
    DEPENDS rtigen "${model}" ${siblings} ${G_DEPENDS}
    COMMENT "rtigen ${G_MODEL} -> ${target}" VERBATIM)
  add_library(${target} STATIC ${csrcs})
  target_include_directories(${target} PUBLIC "${dir}")
  set_target_properties(${target} PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF
    POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(${target} PUBLIC m)
  set_property(TARGET ${target} PROPERTY RTIGEN_OUTPUT_DIR "${dir}")
endfunction()
