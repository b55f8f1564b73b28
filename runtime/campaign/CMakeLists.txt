# rtigen-campaign (README.md): plans, runs (GNU parallel, Slurm job arrays) and reports
# campaigns of rtigen-sim runs. Python 3.11 (tomllib) with Debian's python3-matplotlib;
# copied into the build tree beside ../sim/rtigen-sim, which it runs by default.
set(RTIGEN_CAMPAIGN_MODULES campaign_plan.py campaign_report.py campaign_plots.py campaign_slurm.py)
foreach(f ${RTIGEN_CAMPAIGN_MODULES})
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPYONLY)
endforeach()
configure_file(rtigen_campaign.py ${CMAKE_CURRENT_BINARY_DIR}/rtigen-campaign COPYONLY
  USE_SOURCE_PERMISSIONS)
