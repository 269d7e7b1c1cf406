# The `cairn` executable: the console window and the command-line subcommands.
# Both halves are static libraries so the tests link the same code the executable runs.
# SDL2's game-controller API reads joysticks and gamepads for teleop.
find_package(SDL2 REQUIRED)

# The team's headless back end (SLAM thread, session recorder, scenarios, the simulated
# team's processes): no widgets, so both the window and `cairn run` use it.
add_library(cairn_team_runtime STATIC
  console/team_runtime.cpp console/team_runtime.h
  console/waypoint_commands.cpp console/waypoint_commands.h
  console/scenario.cpp console/scenario.h
  console/scenario_run.cpp console/scenario_run.h
  console/simulated_team.cpp console/simulated_team.h
  console/slam_worker.cpp console/slam_worker.h)
target_include_directories(cairn_team_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/console
  ${CMAKE_SOURCE_DIR}/core)
target_compile_definitions(cairn_team_runtime PRIVATE CAIRN_SOURCE_RESOURCES="${CMAKE_SOURCE_DIR}/resources")
target_link_libraries(cairn_team_runtime PUBLIC cairn_protocol cairn_team cairn_slam cairn_slam_prior cairn_store cairn_recording cairn_sim cairn_maps
  Qt6::Core)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/resources/scenarios ${CMAKE_SOURCE_DIR}/resources/maps
  DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn)

add_library(cairn_cli STATIC
  cli/subcommands.cpp cli/subcommands.h
  cli/decode_command.cpp
  cli/slam_command.cpp
  cli/store_commands.cpp cli/store_commands.h
  cli/map_commands.cpp cli/map_commands.h
  cli/run_command.cpp
  cli/sim_command.cpp)
target_include_directories(cairn_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/core)
target_link_libraries(cairn_cli PUBLIC cairn_common cairn_protocol cairn_team cairn_slam cairn_store cairn_maps cairn_team_runtime cairn_gamebots Qt6::Core)

add_library(cairn_console STATIC
  console/console_main.cpp console/console_main.h
  console/console_options.cpp console/console_options.h
  console/main_window.cpp console/main_window.h
  console/connection_manager_wiring.cpp console/connection_manager_wiring.h
  console/gamepad_source.cpp console/gamepad_source.h
  console/teleop_controller.cpp console/teleop_controller.h
  console/robot_wizard_wiring.cpp console/robot_wizard_wiring.h
  console/map_tabs.cpp console/map_tabs.h
  console/session_3d_source.cpp console/session_3d_source.h
  console/session_3d_panel.cpp console/session_3d_panel.h)
target_include_directories(cairn_console PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/console
  ${CMAKE_SOURCE_DIR}/core)
target_link_libraries(cairn_console PUBLIC cairn_cli cairn_team_runtime cairn_protocol cairn_team cairn_slam cairn_store cairn_maps cairn_widgets
  Qt6::Widgets SDL2::SDL2)
# Robot → Add/Edit robot (issue 6): the wizard and the team robots in the database.
target_link_libraries(cairn_console PUBLIC cairn_robot_wizard)
# The map tabs (issues 7, 8): the VTK 3D view and the 2D map widgets; the default world.
target_link_libraries(cairn_console PUBLIC cairn_view3d cairn_map_widgets)
target_compile_definitions(cairn_console PRIVATE
  CAIRN_MAPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}/resources/maps"
  CAIRN_MAPS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/cairn/maps")

add_executable(cairn main.cpp)
target_link_libraries(cairn PRIVATE cairn_cli cairn_console)
install(TARGETS cairn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
