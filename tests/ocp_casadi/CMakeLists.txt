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
set(track_solvers track_cubic track_linear)
set(srcs)
foreach(p ${track_solvers})
  list(APPEND srcs ${p}.c ${p}.h)
endforeach()
rtigen_add_generated(ocp_casadi_track_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/track.rti"
  SOURCES ${srcs} ARGS -q)
foreach(p ${track_solvers})
  string(TOUPPER ${p} PU)
  add_executable(converge_${p} converge.c)
  target_compile_definitions(converge_${p} PRIVATE SOLVER=${p} SOLVER_UC=${PU})
  target_link_libraries(converge_${p} PRIVATE ocp_casadi_track_gen)
endforeach()
crosscheck_tests(crosscheck_track.py)

# The input rates (rates.rti, crosscheck_rates.py): penalties and bounds on u_k - u_{k-1}
# with u_{-1} set, against IPOPT; and a closed loop on the rate bound
# (closed_loop_rates.c).
set(rate_solvers pend_rate pend_rate_bound pend_rate_both)
set(srcs)
foreach(p ${rate_solvers})
  list(APPEND srcs ${p}.c ${p}.h)
endforeach()
rtigen_add_generated(ocp_casadi_rates_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/rates.rti"
  SOURCES ${srcs} ARGS -q)
foreach(p ${rate_solvers})
  string(TOUPPER ${p} PU)
  add_executable(converge_${p} converge.c)
  target_compile_definitions(converge_${p} PRIVATE SOLVER=${p} SOLVER_UC=${PU} WITH_PREVIOUS_CONTROL)
  target_link_libraries(converge_${p} PRIVATE ocp_casadi_rates_gen)
endforeach()
crosscheck_tests(crosscheck_rates.py)
foreach(p pend_rate_bound pend_rate_both)
  string(TOUPPER ${p} PU)
  add_executable(closed_loop_${p} closed_loop_rates.c)
  target_compile_definitions(closed_loop_${p} PRIVATE SOLVER=${p} SOLVER_UC=${PU}
    RATE_LO=-3.0 RATE_HI=2.5)
  target_link_libraries(closed_loop_${p} PRIVATE ocp_casadi_rates_gen m)
  add_test(NAME ocp_casadi.rates_closed_loop_${p} COMMAND closed_loop_${p})
endforeach()

if(casadi_missing)  # configure says so; the tests then fail, never pass silently
  message(WARNING "ocp_casadi: Python3 (${Python3_EXECUTABLE}) has no casadi: "
                  "run scripts/install-deps.sh")
endif()
