# The whole OCP against an independent optimiser: each feature's converged real-time
# iteration (converge.c, one executable per solver of features.rti) against IPOPT through
# CasADi on the same discretised problem, written independently in crosscheck.py.
# CasADi is a test-only Python dependency (scripts/install-deps.sh installs it).
find_package(Python3 COMPONENTS Interpreter)
set(solvers pend_l1 pend_l2 pend_soft pend_predicted pend_implicit pend_path pend_terminal pend_tbound pend_piecewise)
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

# The generated library `gen` of the solvers of `model` (a file of this folder) and a
# converge_<solver> driver for each.
function(converge_drivers gen model)
  set(srcs)
  foreach(p ${ARGN})
    list(APPEND srcs ${p}.c ${p}.h)
  endforeach()
  rtigen_add_generated(${gen} MODEL "${CMAKE_CURRENT_SOURCE_DIR}/${model}"
    SOURCES ${srcs} ARGS -q)
  foreach(p ${ARGN})
    string(TOUPPER ${p} PU)
    add_executable(converge_${p} converge.c)
    target_compile_definitions(converge_${p} PRIVATE SOLVER=${p} SOLVER_UC=${PU})
    target_link_libraries(converge_${p} PRIVATE ${gen})
  endforeach()
endfunction()

# The race car on a curvature table (track.rti, crosscheck_track.py): tables, the
# independent variable in expressions.
converge_drivers(ocp_casadi_track_gen track.rti track_cubic track_linear)
crosscheck_tests(crosscheck_track.py)

# The costs beyond least squares (costs.rti, crosscheck_costs.py): linear costs on the
# states, a minimum-time race, general smooth costs.
converge_drivers(ocp_casadi_costs_gen costs.rti pend_linear pend_general pend_clipped race_time
  pend_econ)
if(OpenMP_C_FOUND)  # 2 threads run 2 threads
  target_link_libraries(ocp_casadi_costs_gen PUBLIC OpenMP::OpenMP_C)
endif()
crosscheck_tests(crosscheck_costs.py)
# the Hessian clipping on matrices of known eigendecomposition: the test includes a
# generated unit (pend_clipped.c) to reach its static function
add_executable(test_cost_project cost_project.c)
target_include_directories(test_cost_project PRIVATE
  "${CMAKE_CURRENT_BINARY_DIR}/ocp_casadi_costs_gen")
add_dependencies(test_cost_project ocp_casadi_costs_gen)
target_link_libraries(test_cost_project PRIVATE m)
set_target_properties(test_cost_project PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
add_test(NAME ocp_costs.hessian_clipping COMMAND test_cost_project)
set_tests_properties(ocp_costs.hessian_clipping PROPERTIES LABELS unit)
# the costs in single precision: float only, on the host and the Cortex-M4F (the clipping's
# Jacobi rotations included; tests/precision/check_single.sh)
set(dir "${CMAKE_CURRENT_BINARY_DIR}/costs_single")
add_custom_command(OUTPUT "${dir}/report.json"
  COMMAND rtigen "${CMAKE_CURRENT_SOURCE_DIR}/costs.rti" -o "${dir}" --precision single -q
  DEPENDS rtigen costs.rti racecar_body.rti
  COMMENT "rtigen --precision single costs.rti" VERBATIM)
add_custom_target(ocp_costs_single ALL DEPENDS "${dir}/report.json")
add_test(NAME ocp_costs.single_float_only
  COMMAND sh "${PROJECT_SOURCE_DIR}/tests/precision/check_single.sh" "${dir}")
set_tests_properties(ocp_costs.single_float_only PROPERTIES LABELS unit TIMEOUT 600)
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

# Per-stage data (perstage.rti, crosscheck_perstage.py, test_perstage.cpp): a weight per
# stage, bounds given by parameters, references and parameters moved by the shift.
set(ps_solvers ps_weights ps_shift)
rtigen_add_generated(ocp_casadi_perstage_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/perstage.rti"
  SOURCES ps_weights.c ps_weights.h ps_shift.c ps_shift.h ARGS -q)
foreach(p ${ps_solvers})
  string(TOUPPER ${p} PU)
  add_executable(converge_${p} converge.c)
  target_compile_definitions(converge_${p} PRIVATE SOLVER=${p} SOLVER_UC=${PU})
  target_link_libraries(converge_${p} PRIVATE ocp_casadi_perstage_gen)
endforeach()
crosscheck_tests(crosscheck_perstage.py)
rtigen_add_gtest(test_ocp_perstage LABEL unit SOURCES test_perstage.cpp
  LIBS ocp_casadi_perstage_gen)

# An external C function (external.rti, pend_accel.c, test_external.cpp): the user's file
# compiled beside the generated code, the OCP on it against the same OCP without it.
rtigen_add_generated(ocp_casadi_external_gen MODEL "${CMAKE_CURRENT_SOURCE_DIR}/external.rti"
  SOURCES pend_ext_model.c pend_sym_model.c ext_nmpc.c sym_nmpc.c pend_accel.c
          pend_ext_model.h pend_sym_model.h ext_nmpc.h sym_nmpc.h ARGS -q
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/pend_accel.c")
rtigen_add_gtest(test_ocp_external LABEL unit SOURCES test_external.cpp
  LIBS ocp_casadi_external_gen)
# Algebraic states (dae.rti, crosscheck_dae.py): the pendulum as an index-1 DAE against
# IPOPT on the DAE's own collocation equations, and against its ODE form.
converge_drivers(ocp_casadi_dae_gen dae.rti dae_pend ode_pend dae_sing)
crosscheck_tests(crosscheck_dae.py)
# The engine-speed bounds of an integer control (gears.rti, crosscheck_gears.py): the
# vanishing constraints, hard and soft, against IPOPT.
converge_drivers(ocp_casadi_gears_gen gears.rti gear_speed gear_speed_soft)
if(OpenMP_C_FOUND)  # 2 threads run 2 threads
  target_link_libraries(ocp_casadi_gears_gen PUBLIC OpenMP::OpenMP_C)
endif()
crosscheck_tests(crosscheck_gears.py)
