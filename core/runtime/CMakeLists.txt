# cairn_runtime: the team's headless runtime (namespace cairn::runtime) — the SLAM thread fed
# from the coordinator's reports, the tour controller, the recording session, scenarios and
# the simulated team's processes. No widgets: the console window, `cairn run` and the
# control center all drive a team through it.
add_library(cairn_runtime STATIC
  team_runtime.cpp team_runtime.h
  slam_feed.cpp slam_feed.h
  pose_fusion_feed.cpp pose_fusion_feed.h
  team_alerts.cpp team_alerts.h
  team_grid.cpp team_grid.h
  slam_recording.cpp slam_recording.h
  map_snapshot_format.cpp map_snapshot_format.h
  map_frame.cpp map_frame.h
  tour_controller.cpp tour_controller.h
  coordinator_navigation.cpp coordinator_navigation.h
  recording_session.cpp recording_session.h
  waypoint_commands.cpp waypoint_commands.h
  scenario.cpp scenario.h
  scenario_run.cpp scenario_run.h
  simulated_team.cpp simulated_team.h
  slam_worker.cpp slam_worker.h
  stepped_clock.cpp stepped_clock.h
  prior_map_file.cpp prior_map_file.h)
target_include_directories(cairn_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(cairn_runtime PRIVATE CAIRN_SOURCE_RESOURCES="${CMAKE_SOURCE_DIR}/resources")
target_link_libraries(cairn_runtime PUBLIC cairn_protocol cairn_team cairn_slam cairn_eval cairn_store cairn_fleet
  cairn_recording cairn_sim cairn_fusion cairn_maps Qt6::Core
  cairn_sim_clock  # the clock file a faster-than-real-time run shares with its robots (stepped_clock)
  cairn_firmware)  # the firmware's waypoint controller, run for robots without one (coordinator_navigation)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/resources/scenarios ${CMAKE_SOURCE_DIR}/resources/maps
  DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn)
