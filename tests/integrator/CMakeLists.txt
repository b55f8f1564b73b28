# Tests of the shooting integrator (generator/kernels/irk_*.c, generator/emit/integrator_*).
# irk_testgen writes integrator units for the hand-written models in models/ (stand-ins
# for generated model units until the DSL pipeline produces models/pendulum.rti and
# models/vehicle.rti); every unit is compiled into irk_generated and driven through the
# table variants.inc.
include("${PROJECT_SOURCE_DIR}/generator/emit/integrator.cmake")

add_executable(irk_testgen irk_testgen.cpp)
target_link_libraries(irk_testgen PRIVATE rtigen_core)

set(gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(specs)
# Convergence orders: every method, 1..64 steps per interval, converged Newton.
foreach(model pend car)
  if(model STREQUAL "pend")
    set(dims 4,1,1)
    set(H 0.5)
  else()
    set(dims 15,8,1)
    set(H 1.0)
  endif()
  foreach(method gl1 gl2 radau3 rk4)
    set(steplist 1 2 4 8 16 32 64)
    if(method STREQUAL "rk4" AND model STREQUAL "car")
      list(APPEND steplist 128 256)
    endif()
    foreach(steps ${steplist})
      list(APPEND specs "${model}_${method}_s${steps},${model},${dims},${method},${steps},8,${H},1,0")
    endforeach()
  endforeach()
endforeach()
# The paper's setting: N = 20 intervals of 1 m (at 10 m/s), each method with the steps
# and Newton iterations we choose for it (README of this folder), OpenMP.
list(APPEND specs
  "carms_gl1,car,15,8,1,gl1,4,2,1.0,20,1"
  "carms_gl2,car,15,8,1,gl2,2,2,1.0,20,1"
  "carms_radau3,car,15,8,1,radau3,2,2,1.0,20,1"
  "carms_rk4,car,15,8,1,rk4,16,0,1.0,20,1"
  "pendms_gl2,pend,4,1,1,gl2,2,3,0.05,20,1"
  "pendms_gl1,pend,4,1,1,gl1,1,2,0.05,20,0"
  "scal_gl1,scal,1,0,2,gl1,1,3,0.125,1,0"
  "scal_rk4,scal,1,0,2,rk4,1,0,0.125,1,0")
set(outs "${gen}/variants.inc" "${gen}/variants.json")
set(csrcs)
foreach(s ${specs})
  string(REPLACE "," ";" f "${s}")
  list(GET f 0 pre)
  list(APPEND outs "${gen}/${pre}_integrator.h" "${gen}/${pre}_integrator.c")
  list(APPEND csrcs "${gen}/${pre}_integrator.c")
endforeach()
add_custom_command(OUTPUT ${outs}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${gen}"
  COMMAND irk_testgen "${gen}" ${specs}
  DEPENDS irk_testgen COMMENT "irk_testgen: integrator variants" VERBATIM)

set(models models/pend_model.c models/car_model.c models/scal_model.c)
add_library(irk_generated STATIC ${csrcs} ${models})
target_include_directories(irk_generated PUBLIC "${gen}" "${CMAKE_CURRENT_SOURCE_DIR}/models")
set_target_properties(irk_generated PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
target_compile_options(irk_generated PRIVATE -Wall -Wextra)
target_link_libraries(irk_generated PUBLIC OpenMP::OpenMP_C m)

rtigen_add_gtest(test_integrator LABEL unit
  SOURCES test_integrator.cpp reference.cpp variant.cpp
  LIBS irk_generated rtigen_core OpenMP::OpenMP_CXX)
target_include_directories(test_integrator PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(test_integrator PRIVATE IRK_GENERATED_DIR="${gen}")
