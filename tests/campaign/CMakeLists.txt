# rtigen-campaign (runtime/campaign), label `campaign`: the planner's rules (fast), and a
# 64-run campaign run serially, on GNU parallel, killed and resumed, and as a Slurm job
# array on a local single-node cluster, each checked against the serial run.
find_program(RTIGEN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(campaign_env "RTIGEN_SIM=$<TARGET_FILE:rtigen-sim>"
    "RTIGEN_CAMPAIGN=${PROJECT_BINARY_DIR}/runtime/campaign/rtigen-campaign")
add_test(NAME campaign.plan
  COMMAND ${RTIGEN_PYTHON3} -m unittest -v test_campaign_plan
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
set_tests_properties(campaign.plan PROPERTIES LABELS campaign TIMEOUT 120
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/runtime/campaign;${campaign_env}")
foreach(mode serial parallel resume slurm)
  add_test(NAME campaign.${mode}
    COMMAND ${RTIGEN_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/check_campaign.py" ${mode}
            --campaign "${CMAKE_CURRENT_SOURCE_DIR}/short_icy.toml"
            --work "${PROJECT_BINARY_DIR}/campaign-test")
  # one campaign at a time (each keeps both cores busy); the serial run is the reference
  set_tests_properties(campaign.${mode} PROPERTIES LABELS campaign TIMEOUT 900
    ENVIRONMENT "${campaign_env}" RESOURCE_LOCK campaign_cores SKIP_RETURN_CODE 77)
  if(mode STREQUAL "serial")
    set_tests_properties(campaign.${mode} PROPERTIES FIXTURES_SETUP campaign_serial)
  else()
    set_tests_properties(campaign.${mode} PROPERTIES FIXTURES_REQUIRED campaign_serial)
  endif()
endforeach()
