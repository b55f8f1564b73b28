# The whole OCP against an independent optimiser: each feature's converged real-time
# iteration (converge.c, one executable per solver of features.rti) against IPOPT through
# CasADi on the same discretised problem, written independently in crosscheck.py.
# CasADi is a test-only Python dependency (scripts/install-deps.sh installs it).
find_package(Python3 COMPONENTS Interpreter)
set(solvers pend_l1 pend_l2 pend_soft pend_predicted pend_path pend_terminal pend_tbound pend_piecewise)
set(srcs)
foreach(p ${solvers})
  list(APPEND srcs ${p}.c ${p}.h)
endforeach()
rtigen_add_generated(ocp_casadi_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/features.rti"
  SOURCES ${srcs} ARGS -q)
find_package(OpenMP COMPONENTS C)
foreach(p ${solvers})
  string(TOUPPER ${p} PU)
  add_executable(converge_${p} converge.c)
  target_compile_definitions(converge_${p} PRIVATE SOLVER=${p} SOLVER_UC=${PU})
  target_link_libraries(converge_${p} PRIVATE ocp_casadi_gen)
  if(OpenMP_C_FOUND)
    target_link_libraries(converge_${p} PRIVATE OpenMP::OpenMP_C)
  endif()
endforeach()
# the generated solvers compiled with OpenMP, so 2 threads run 2 threads
if(OpenMP_C_FOUND)
  target_link_libraries(ocp_casadi_gen PUBLIC OpenMP::OpenMP_C)
endif()

execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import casadi"
  RESULT_VARIABLE casadi_missing OUTPUT_QUIET ERROR_QUIET)
# one test per case that a cross-check script lists
function(crosscheck_tests script)
  execute_process(COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/${script}" --list
    OUTPUT_VARIABLE cases OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REPLACE "\n" ";" cases "${cases}")
  foreach(c ${cases})
    add_test(NAME ocp_casadi.${c}
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/${script}"
              --drivers "${CMAKE_CURRENT_BINARY_DIR}" --case ${c})
    set_tests_properties(ocp_casadi.${c} PROPERTIES LABELS integration TIMEOUT 300)
  endforeach()
endfunction()
crosscheck_tests(crosscheck.py)

# The race car on a curvature table (track.rti, crosscheck_track.py): tables, the
# independent variable in expressions.
# The solvers named after MODEL generated into the library TARGET, each with its
# converge_<solver> driver.
function(converge_drivers target model)
  set(srcs)
  foreach(p ${ARGN})
    list(APPEND srcs ${p}.c ${p}.h)
  endforeach()
  rtigen_add_generated(${target} MODEL "${CMAKE_CURRENT_SOURCE_DIR}/${model}" SOURCES ${srcs} ARGS -q)
  foreach(p ${ARGN})
    string(TOUPPER ${p} PU)
    add_executable(converge_${p} converge.c)
    target_compile_definitions(converge_${p} PRIVATE SOLVER=${p} SOLVER_UC=${PU})
    target_link_libraries(converge_${p} PRIVATE ${target})
  endforeach()
endfunction()
converge_drivers(ocp_casadi_track_gen track.rti track_cubic track_linear)
crosscheck_tests(crosscheck_track.py)

if(casadi_missing)  # configure says so; the tests then fail, never pass silently
  message(WARNING "ocp_casadi: Python3 (${Python3_EXECUTABLE}) has no casadi: "
                  "run scripts/install-deps.sh")
endif()

# Algebraic states (dae.rti, crosscheck_dae.py): the pendulum as an index-1 DAE against
# IPOPT on the DAE's own collocation equations, and against its ODE form.
converge_drivers(ocp_casadi_dae_gen dae.rti dae_pend ode_pend dae_sing)
crosscheck_tests(crosscheck_dae.py)
