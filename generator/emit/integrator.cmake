# The shooting integrator's emitter (generator/emit/integrator_*.cpp), added to
# rtigen_core. Included from generator/emit/CMakeLists.txt; tests/integrator includes it
# too when that has not happened yet (the global property guards double inclusion).
get_property(_rtigen_integrator_done GLOBAL PROPERTY RTIGEN_INTEGRATOR_EMITTER)
if(NOT _rtigen_integrator_done)
  set_property(GLOBAL PROPERTY RTIGEN_INTEGRATOR_EMITTER ON)
  target_sources(rtigen_core PRIVATE
    "${CMAKE_CURRENT_LIST_DIR}/integrator_options.cpp"
    "${CMAKE_CURRENT_LIST_DIR}/integrator_emitter.cpp"
    "${CMAKE_CURRENT_LIST_DIR}/lu_fixed_size.cpp"
    "${CMAKE_CURRENT_LIST_DIR}/sensitivity_products.cpp")
endif()
