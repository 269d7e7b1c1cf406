# The headless team runtime (core/runtime): real cairn-robot processes on pseudo-terminals →
# links → coordinator → recorder (SQLite) → SLAM thread, without a window.
function(cairn_add_runtime_test NAME)
  cmake_parse_arguments(R "" "TIMEOUT" "LIBS" ${ARGN})
  cairn_add_test(${NAME} SOURCES ${NAME}.cpp LIBS cairn_runtime cairn_test_support Qt6::Sql ${R_LIBS}
    LABELS integration slow TIMEOUT ${R_TIMEOUT})
  if(TARGET cairn-robot)
    add_dependencies(${NAME} cairn-robot)
  endif()
endfunction()

# The scenario reader on the seeds of fuzz_scenario, through its properties.
cairn_add_test(test_scenario SOURCES test_scenario.cpp ${CMAKE_SOURCE_DIR}/tests/fuzz/scenario_fuzz.cpp LIBS cairn_runtime)
# The online grid re-inserting scans when SLAM's correction jumps (issue 15).
cairn_add_test(test_team_grid SOURCES test_team_grid.cpp LIBS cairn_runtime)
# The SLAM worker on its own thread, fed synthetic scans.
cairn_add_test(test_slam_worker SOURCES test_slam_worker.cpp LIBS cairn_runtime LABELS integration TIMEOUT 60)
# The SLAM feed on a replayed MRCLAM import: velocity-only odometry on the dataset's clock (issue 20).
cairn_add_test(test_slam_feed SOURCES test_slam_feed.cpp LIBS cairn_runtime cairn_store cairn_fleet LABELS integration TIMEOUT 120)
# The thesis scenario's real robots → recorder → SLAM for 25 s, and the scenario parser on broken files.
cairn_add_runtime_test(test_team_runtime TIMEOUT 90)
# SLAM's estimates recorded live: decimated poses into estimated_poses, map snapshots (features
# and the online grid) into map_snapshots, and their CSV export (issue 15); SQLite.
cairn_add_runtime_test(test_estimate_recording TIMEOUT 120)
# The depth camera end to end: clouds → point_clouds (SQLite) and SLAM planes on a true wall.
cairn_add_runtime_test(test_depth_pipeline TIMEOUT 90)
# The landmark sensor end to end: sightings against the simulator's truth → range_bearing rows
# and SLAM points on the true tags; a short scenario run's landmark error (issue 5).
cairn_add_runtime_test(test_landmark_pipeline TIMEOUT 120)
# Tours for robots without a waypoint module: a usarsim robot against the built-in Gamebots
# server steered by the coordinator with the firmware's controller (issue 18).
cairn_add_test(test_coordinator_navigation SOURCES test_coordinator_navigation.cpp LIBS cairn_runtime cairn_links cairn_gamebots
  LABELS integration TIMEOUT 120)
# Navigation on the SLAM-corrected pose: a large wheel error through a door with and without
# the map→odometry correction (issue 5).
cairn_add_runtime_test(test_pose_corrected_tour TIMEOUT 240)
# Localization mode: a real cairn-robot localized against the office line map (walls fixed).
cairn_add_runtime_test(test_localization_run TIMEOUT 180)
# SLAM's motion input (issue 16's wiring): a short fused run of the thesis-office scenario fuses
# the robot with an IMU, leaves the one without on its wheels, and reports which; the default is wheels.
cairn_add_runtime_test(test_fused_motion TIMEOUT 120)
# The thesis-office scenario's published figures, 120 s of real time (structure issue's golden run).
cairn_add_runtime_test(test_scenario_golden TIMEOUT 300)
# Localization against the office's line map with the simulator (issue 7).
cairn_add_test(test_slam_prior_map SOURCES test_slam_prior_map.cpp LIBS cairn_runtime TIMEOUT 120)
# A recording into a "full disk" (a failing trigger): the rows it could not write are counted as lost (issue 20).
cairn_add_test(test_recording_loss SOURCES test_recording_loss.cpp LIBS cairn_runtime Qt6::Sql LABELS integration TIMEOUT 60)
# Stuck robots, robots blocking each other and silent links, in plain words (issue 21).
cairn_add_test(test_team_alerts SOURCES test_team_alerts.cpp LIBS cairn_runtime)
# Tours against a scripted robot on a pseudo-terminal and the real cairn-robot: a robot that
# restarts mid-tour or falls silent has its tour interrupted and is told to stop, nothing
# re-sent (issue 20).
cairn_add_test(test_tour_controller SOURCES test_tour_controller.cpp LIBS cairn_runtime cairn_test_support LABELS integration TIMEOUT 60)
if(TARGET cairn-robot)
  add_dependencies(test_tour_controller cairn-robot)
endif()
# Faster-than-real-time runs (issue 19): the clock file, the console's stepped clock, a real
# cairn-robot ticking on it, and the door scenario as fast as possible.
cairn_add_runtime_test(test_stepped_clock TIMEOUT 180)
# PoseFusionFeed's vision heading (issue 16): the firmware on a core/sim robot with IMU and
# vision, decoded by the built-in layout; late headings keep the fused heading on the truth
# where the feed without them drifts; headings before the start, repeated or too old are counted;
# the heading trace the console's Pose Fusion tab draws.
cairn_add_test(test_pose_fusion_feed SOURCES test_pose_fusion_feed.cpp LIBS cairn_runtime cairn_firmware_world cairn_test_support
  LABELS integration TIMEOUT 60)
