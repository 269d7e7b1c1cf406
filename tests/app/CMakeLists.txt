# Tests of the console window and its widgets (offscreen platform).
cairn_add_test(test_module_settings_widget SOURCES test_module_settings_widget.cpp
  LIBS cairn_widgets LABELS unit gui)
cairn_add_test(test_packet_log_widget SOURCES test_packet_log_widget.cpp
  LIBS cairn_widgets LABELS unit gui)
cairn_add_test(test_console_widgets SOURCES test_console_widgets.cpp
  LIBS cairn_widgets LABELS unit gui)

cairn_add_test(test_main_window
  SOURCES test_main_window.cpp fake_robot_pty.cpp fake_robot_pty.h
  LIBS cairn_console util
  LABELS integration gui TIMEOUT 60)

# Real simulated robots: need the firmware's cairn-robot in the build tree (skip otherwise).
cairn_add_test(test_simulated_team SOURCES test_simulated_team.cpp
  LIBS cairn_console LABELS integration gui slow TIMEOUT 90)
cairn_add_test(test_teleop SOURCES test_teleop.cpp
  LIBS cairn_console LABELS integration gui slow TIMEOUT 120)
cairn_add_test(test_console_tabs SOURCES test_console_tabs.cpp
  LIBS cairn_console LABELS integration gui slow TIMEOUT 120)
if(TARGET cairn-robot)
  foreach(t test_simulated_team test_teleop test_console_tabs)
    add_dependencies(${t} cairn-robot)
  endforeach()
endif()

# The console's SLAM worker on its own thread.
cairn_add_test(test_slam_worker
  SOURCES test_slam_worker.cpp ${CMAKE_SOURCE_DIR}/tests/slam/LaserTestHelpers.h
  LIBS cairn_console LABELS integration TIMEOUT 60)
target_include_directories(test_slam_worker PRIVATE ${CMAKE_SOURCE_DIR}/tests/slam)

# The Map, 3D Map and Map Editor tabs (offscreen: the 3D view must stay off).
cairn_add_test(test_map_tabs SOURCES test_map_tabs.cpp LIBS cairn_console LABELS integration gui TIMEOUT 60)
# A recorded session in the 3D tab (chooser, time slider) from a real SQLite file; needs OpenGL: under xvfb-run.
cairn_add_test(test_session_3d SOURCES test_session_3d.cpp LIBS cairn_console LABELS integration gui GUI TIMEOUT 120)

# The team runtime headless: the thesis scenario's real cairn-robot processes → links →
# recorder (SQLite) → SLAM for 25 s, and the scenario parser on broken files.
cairn_add_test(test_team_runtime SOURCES test_team_runtime.cpp
  LIBS cairn_team_runtime Qt6::Sql LABELS integration slow TIMEOUT 90)
if(TARGET cairn-robot)
  add_dependencies(test_team_runtime cairn-robot)
endif()

# The depth camera end to end: a real cairn-robot --sensors laser,depth on a pty → the
# Coordinator's clouds → point_clouds (SQLite) and SLAM planes on a true wall of the office.
cairn_add_test(test_depth_pipeline SOURCES test_depth_pipeline.cpp
  LIBS cairn_team_runtime Qt6::Sql LABELS integration slow TIMEOUT 90)
if(TARGET cairn-robot)
  add_dependencies(test_depth_pipeline cairn-robot)
endif()

# The landmark sensor end to end: a real cairn-robot --sensors laser,landmarks on a pty → the
# Coordinator's sightings against the simulator's truth → range_bearing rows and SLAM points
# on the true tags; a short scenario run's landmark error (issue 5).
cairn_add_test(test_landmark_pipeline SOURCES test_landmark_pipeline.cpp
  LIBS cairn_team_runtime Qt6::Sql LABELS integration slow TIMEOUT 120)
if(TARGET cairn-robot)
  add_dependencies(test_landmark_pipeline cairn-robot)
endif()

# The robot wizard (issue 6): the pages against a real SQLite file; then live, a robot added
# by the wizard decoded by a real cairn-robot's reports without restart.
cairn_add_test(test_robot_wizard SOURCES test_robot_wizard.cpp
  LIBS cairn_robot_wizard LABELS unit gui TIMEOUT 60)

# The Links tab's connection manager: forms, a replay from a recorded SQLite file, pause,
# seek, remove (offscreen).
cairn_add_test(test_connection_manager SOURCES test_connection_manager.cpp
  LIBS cairn_console cairn_recording LABELS integration gui TIMEOUT 90)
cairn_add_test(test_robot_wizard_live SOURCES test_robot_wizard_live.cpp
  LIBS cairn_console LABELS integration gui slow TIMEOUT 90)
if(TARGET cairn-robot)
  add_dependencies(test_robot_wizard_live cairn-robot)
endif()

# Navigation on the SLAM-corrected pose: a real cairn-robot with a large wheel error through
# a door with and without the map→odometry correction (issue 5).
cairn_add_test(test_pose_corrected_tour SOURCES test_pose_corrected_tour.cpp
  LIBS cairn_team_runtime LABELS integration slow TIMEOUT 240)
if(TARGET cairn-robot)
  add_dependencies(test_pose_corrected_tour cairn-robot)
endif()
# Localization mode: a real cairn-robot localized against the office line map (walls fixed).
cairn_add_test(test_localization_run SOURCES test_localization_run.cpp
  LIBS cairn_team_runtime LABELS integration slow TIMEOUT 180)
if(TARGET cairn-robot)
  add_dependencies(test_localization_run cairn-robot)
endif()
