# The DAE integrator (algebraic states, emit/algebraic.hpp) with each implicit method:
# dae_models.rti's units generated per method, test_dae_integrator.c against the ODE
# form and central differences. The generated C is compiled as C89 with warnings as
# errors.
foreach(method gl1 gl2 radau3)
  rtigen_add_generated(dae_${method} MODEL "${CMAKE_CURRENT_SOURCE_DIR}/dae_models.rti"
    SOURCES pend_dae_model.c pend_dae_integrator.c pend_ode_model.c pend_ode_integrator.c
            cubic_model.c cubic_integrator.c sing_model.c sing_integrator.c
    ARGS -q --integrator ${method} --steps 2 --newton 20 --interval 0.05)
  target_compile_options(dae_${method} PRIVATE -pedantic-errors -Wall -Wextra -Werror)
  add_executable(test_dae_${method} test_dae_integrator.c)
  target_link_libraries(test_dae_${method} PRIVATE dae_${method} m)
  add_test(NAME integrator.dae_${method} COMMAND test_dae_${method})
  set_tests_properties(integrator.dae_${method} PROPERTIES LABELS unit TIMEOUT 60)
endforeach()
