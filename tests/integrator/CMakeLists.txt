# Tests of the shooting integrator (generator/kernels/irk_*.c, generator/emit/integrator_*).
# The model units come from `rtigen` (models/pendulum.rti, models/vehicle.rti); irk_testgen
# writes integrator units for them (and for the hand-written scalar model in models/,
# which makes the Newton matrix singular or the model return NaN on demand); every
# unit is compiled into irk_generated and driven through the table variants.inc.
include("${PROJECT_SOURCE_DIR}/generator/emit/integrator.cmake")
rtigen_add_generated(irk_model_vehicle MODEL "${PROJECT_SOURCE_DIR}/models/vehicle.rti"
  SOURCES vehicle_model.c vehicle_model.h)
rtigen_add_generated(irk_model_pendulum MODEL "${PROJECT_SOURCE_DIR}/models/pendulum.rti"
  SOURCES pendulum_model.c pendulum_model.h)

add_executable(irk_testgen irk_testgen.cpp)
target_link_libraries(irk_testgen PRIVATE rtigen_core)

set(gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(specs)
# Convergence orders: every method, 1..64 steps per interval, converged Newton.
foreach(model pendulum vehicle)
  if(model STREQUAL "pendulum")
    set(dims 4,1,0)
    set(H 0.5)
  else()
    set(dims 15,6,2)
    set(H 1.0)
  endif()
  # the vehicle's time t (state 14) is a quadrature state: no f depends on it, so the
  # implicit methods leave it out of the Newton system (as rtigen finds from the model)
  set(quad "")
  if(model STREQUAL "vehicle")
    set(quad ",q14")
  endif()
  foreach(method gl1 gl2 radau3 rk4)
    set(steplist 1 2 4 8 16 32 64)
    if(method STREQUAL "rk4" AND model STREQUAL "vehicle")
      list(APPEND steplist 128 256)
    endif()
    foreach(steps ${steplist})
      list(APPEND specs "${model}_${method}_s${steps},${model},${dims},${method},${steps},8,${H},1,0${quad}")
    endforeach()
  endforeach()
endforeach()
# The paper's setting: N = 20 intervals of 1 m (at 10 m/s), each method with the steps
# and Newton iterations we choose for it (README of this folder), OpenMP; vehms_paper is
# the paper's own discretisation as models/vehicle_nmpc.rti and vehicle_estimator.rti use it
# (one-stage Gauss-Legendre, order 2 -- ACADO's INT_IRK_GL2 -- 2 steps, 2 Newton
# iterations).
list(APPEND specs
  "vehms_paper,vehicle,15,6,2,gl1,2,2,1.0,20,1,q14"
  "vehms_gl1,vehicle,15,6,2,gl1,4,2,1.0,20,1,q14"
  "vehms_gl2,vehicle,15,6,2,gl2,2,2,1.0,20,1,q14"
  "vehms_gl2_full,vehicle,15,6,2,gl2,2,2,1.0,20,1"
  "vehms_radau3,vehicle,15,6,2,radau3,2,2,1.0,20,1,q14"
  "vehms_rk4,vehicle,15,6,2,rk4,16,0,1.0,20,1"
  "pendms_gl2,pendulum,4,1,0,gl2,2,3,0.05,20,1"
  "scal_gl1,scal,1,0,2,gl1,1,3,0.125,1,0"
  "scal_gl2,scal,1,0,2,gl2,1,3,0.125,1,0"
  "scal_rk4,scal,1,0,2,rk4,1,0,0.125,1,0")
set(outs "${gen}/variants.inc" "${gen}/variants.json" "${gen}/embed_pemb_integrator.c")
set(csrcs)
foreach(s ${specs})
  string(REPLACE "," ";" f "${s}")
  list(GET f 0 pre)
  list(APPEND outs "${gen}/${pre}_integrator.h" "${gen}/${pre}_integrator.c")
  list(APPEND csrcs "${gen}/${pre}_integrator.c")
endforeach()
add_custom_command(OUTPUT ${outs}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${gen}"
  COMMAND irk_testgen "${gen}" --models "${PROJECT_SOURCE_DIR}/models" ${specs}
  DEPENDS irk_testgen "${PROJECT_SOURCE_DIR}/models/vehicle.rti" "${PROJECT_SOURCE_DIR}/models/pendulum.rti"
  COMMENT "irk_testgen: integrator variants" VERBATIM)

add_library(irk_generated STATIC ${csrcs} models/scal_model.c)
target_include_directories(irk_generated PUBLIC "${gen}" "${CMAKE_CURRENT_SOURCE_DIR}/models")
set_target_properties(irk_generated PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
target_compile_options(irk_generated PRIVATE -Wall -Wextra)
target_link_libraries(irk_generated PUBLIC irk_model_vehicle irk_model_pendulum OpenMP::OpenMP_C m)

rtigen_add_gtest(test_integrator LABEL unit
  SOURCES test_integrator.cpp reference.cpp variant.cpp
  LIBS irk_generated rtigen_core OpenMP::OpenMP_CXX)
target_include_directories(test_integrator PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(test_integrator PRIVATE IRK_GENERATED_DIR="${gen}")

# The generated C: strict C89 (gcc, with and without OpenMP), Cortex-M7, no heap.
add_test(NAME integrator.c89_cortex_m7_heap_free
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/check_c89.sh" "${gen}"
          "${CMAKE_CURRENT_SOURCE_DIR}/models:${CMAKE_CURRENT_BINARY_DIR}/irk_model_vehicle:${CMAKE_CURRENT_BINARY_DIR}/irk_model_pendulum"
          vehms_paper vehms_gl1 vehms_gl2 vehms_radau3 vehms_rk4 pendulum_gl2_s4 scal_gl1 scal_gl2 scal_rk4 embed_pemb)
set_tests_properties(integrator.c89_cortex_m7_heap_free PROPERTIES LABELS unit)

# ThreadSanitizer (gcc -fsanitize=thread): the OpenMP multiple-shooting call (libgomp's
# fork/join edges classified as false positives by tsan_check.sh, races inside the
# region fail), and the same intervals on two POSIX threads without OpenMP (strict).
foreach(kind omp pthreads)
  if(kind STREQUAL "omp")
    set(main tsan_ms.c)
    set(flags -fopenmp)
    set(strict "")
  else()
    set(main tsan_pthreads.c)
    set(flags -pthread)
    set(strict --strict)
  endif()
  add_executable(irk_tsan_${kind} ${main} "${gen}/vehms_gl2_integrator.c"
    "${CMAKE_CURRENT_BINARY_DIR}/irk_model_vehicle/vehicle_model.c")
  target_include_directories(irk_tsan_${kind} PRIVATE "${gen}" "${CMAKE_CURRENT_BINARY_DIR}/irk_model_vehicle")
  target_compile_options(irk_tsan_${kind} PRIVATE -O1 -g -fsanitize=thread ${flags})
  target_link_options(irk_tsan_${kind} PRIVATE -fsanitize=thread ${flags})
  target_link_libraries(irk_tsan_${kind} PRIVATE m)
  add_test(NAME integrator.tsan_${kind}
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/tsan_check.sh" ${strict} $<TARGET_FILE:irk_tsan_${kind}>)
  set_tests_properties(integrator.tsan_${kind} PROPERTIES LABELS unit)
endforeach()

rtigen_add_gtest(bench_integrator LABEL bench
  SOURCES bench_integrator.cpp reference.cpp variant.cpp
  LIBS irk_generated nlohmann_json::nlohmann_json)
target_include_directories(bench_integrator PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")

rtigen_add_gtest(test_integrator_emitter LABEL unit
  SOURCES test_integrator_emitter.cpp LIBS rtigen_core)

# The LU kernel itself against Eigen (every size, one and many right-hand sides).
add_library(linalg_lu_kernel STATIC "${PROJECT_SOURCE_DIR}/generator/kernels/linalg_lu.c")
target_include_directories(linalg_lu_kernel PUBLIC "${PROJECT_SOURCE_DIR}/generator/kernels")
set_target_properties(linalg_lu_kernel PROPERTIES C_STANDARD 90 C_EXTENSIONS OFF)
target_compile_options(linalg_lu_kernel PRIVATE -Wall -Wextra -pedantic -Werror)
# The straight-line LU the integrator emits for small Newton systems
# (emit/lu_fixed_size), every size, strict C89, against the kernel's loops bit for bit.
rtigen_add_testgen(lu_fixed_sizes GENERATOR lu_fixed_testgen SOURCE lu_fixed_testgen.cpp
  DIR "${gen}" STEM lu_fixed_sizes COMMENT "straight-line LU, sizes 1..16")
target_link_libraries(lu_fixed_sizes PUBLIC m)
rtigen_add_gtest(test_linalg_lu LABEL unit SOURCES test_linalg_lu.cpp
  LIBS linalg_lu_kernel lu_fixed_sizes Eigen3::Eigen)
