# Tests of the console window and its widgets (offscreen platform).
cairn_add_test(test_module_settings_widget SOURCES test_module_settings_widget.cpp
  LIBS cairn_widgets LABELS unit gui)
cairn_add_test(test_packet_log_widget SOURCES test_packet_log_widget.cpp
  LIBS cairn_widgets LABELS unit gui)
cairn_add_test(test_console_widgets SOURCES test_console_widgets.cpp
  LIBS cairn_widgets LABELS unit gui)

# The window's sources are compiled once into a library for the tests: app/ builds only
# the executable, and the tests must not be part of it.
find_package(SDL2 REQUIRED)
set(console_dir ${CMAKE_SOURCE_DIR}/app/console)
add_library(cairn_console_for_tests STATIC
  ${console_dir}/main_window.cpp ${console_dir}/main_window.h
  ${console_dir}/simulated_team.cpp ${console_dir}/simulated_team.h
  ${console_dir}/console_options.cpp ${console_dir}/console_options.h
  ${console_dir}/gamepad_source.cpp ${console_dir}/gamepad_source.h
  ${console_dir}/teleop_controller.cpp ${console_dir}/teleop_controller.h
  ${console_dir}/waypoint_commands.cpp ${console_dir}/waypoint_commands.h)
target_include_directories(cairn_console_for_tests PUBLIC ${CMAKE_SOURCE_DIR}/app ${console_dir})
target_link_libraries(cairn_console_for_tests PUBLIC cairn_widgets cairn_team Qt6::Widgets SDL2::SDL2)

cairn_add_test(test_main_window
  SOURCES test_main_window.cpp fake_robot_pty.cpp fake_robot_pty.h
  LIBS cairn_console_for_tests util
  LABELS integration gui TIMEOUT 60)

# Real simulated robots: need the firmware's cairn-robot in the build tree (skip otherwise).
cairn_add_test(test_simulated_team SOURCES test_simulated_team.cpp
  LIBS cairn_console_for_tests LABELS integration gui slow TIMEOUT 90)
cairn_add_test(test_teleop SOURCES test_teleop.cpp
  LIBS cairn_console_for_tests LABELS integration gui slow TIMEOUT 120)
cairn_add_test(test_console_tabs SOURCES test_console_tabs.cpp
  LIBS cairn_console_for_tests LABELS integration gui slow TIMEOUT 120)
if(TARGET cairn-robot)
  foreach(t test_simulated_team test_teleop test_console_tabs)
    add_dependencies(${t} cairn-robot)
  endforeach()
endif()
