# The `cairn` executable. Its two halves are static libraries so the tests link the same code
# the executable runs: cairn_cli (every subcommand; no display libraries) and, with
# CAIRN_GUI, cairn_console (the window). main.cpp picks one by its first argument.

add_library(cairn_cli STATIC
  cli/subcommands.cpp cli/subcommands.h
  cli/option_parser.cpp cli/option_parser.h
  cli/decode_command.cpp
  cli/slam_command.cpp
  cli/store_commands.cpp cli/store_commands.h
  cli/map_commands.cpp cli/map_commands.h
  cli/run_command.cpp
  cli/center_command.cpp
  cli/stop_signals.cpp cli/stop_signals.h
  cli/sim_command.cpp
  cli/relay_command.cpp)
target_include_directories(cairn_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cairn_cli PUBLIC cairn_common cairn_protocol cairn_team cairn_slam cairn_eval cairn_store cairn_maps
  cairn_runtime cairn_gamebots cairn_center Qt6::Core)

if(CAIRN_GUI)
  # SDL2's game-controller API reads joysticks and gamepads for teleop.
  find_package(SDL2 REQUIRED)
  add_library(cairn_console STATIC
    console/console_main.cpp console/console_main.h
    console/console_options.cpp console/console_options.h
    console/main_window.cpp console/main_window.h
    console/center_window.cpp console/center_window.h
    console/connection_manager_wiring.cpp console/connection_manager_wiring.h
    console/gamepad_source.cpp console/gamepad_source.h
    console/teleop_controller.cpp console/teleop_controller.h
    console/robot_wizard_wiring.cpp console/robot_wizard_wiring.h
    console/map_tabs.cpp console/map_tabs.h
    console/session_3d_source.cpp console/session_3d_source.h
    console/session_3d_panel.cpp console/session_3d_panel.h)
  target_include_directories(cairn_console PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(cairn_console PUBLIC cairn_runtime cairn_protocol cairn_team cairn_slam cairn_store cairn_maps
    cairn_widgets cairn_robot_wizard cairn_view3d cairn_map_widgets cairn_center cairn_center_widgets Qt6::Widgets SDL2::SDL2)
  target_compile_definitions(cairn_console PRIVATE
    CAIRN_MAPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}/resources/maps"
    CAIRN_MAPS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/cairn/maps")
endif()

add_executable(cairn main.cpp)
target_link_libraries(cairn PRIVATE cairn_cli)
if(CAIRN_GUI)
  target_link_libraries(cairn PRIVATE cairn_console)
  target_compile_definitions(cairn PRIVATE CAIRN_WITH_GUI=1)
endif()
install(TARGETS cairn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
