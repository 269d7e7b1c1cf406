# Tests of the console window and its widgets (offscreen platform).
cairn_add_test(test_module_settings_widget SOURCES test_module_settings_widget.cpp
  LIBS cairn_widgets LABELS unit gui)
cairn_add_test(test_packet_log_widget SOURCES test_packet_log_widget.cpp
  LIBS cairn_widgets LABELS unit gui)

# The window's sources are compiled in: app/ builds only the executable, and the test
# must not be part of it.
set(console_dir ${CMAKE_SOURCE_DIR}/app/console)
cairn_add_test(test_main_window
  SOURCES test_main_window.cpp fake_robot_pty.cpp fake_robot_pty.h
    ${console_dir}/main_window.cpp ${console_dir}/main_window.h
    ${console_dir}/simulated_team.cpp ${console_dir}/simulated_team.h
    ${console_dir}/console_options.cpp ${console_dir}/console_options.h
  LIBS cairn_widgets cairn_team util
  LABELS integration gui TIMEOUT 60)
target_include_directories(test_main_window PRIVATE ${CMAKE_SOURCE_DIR}/app)

# Real simulated robots: needs the firmware's cairn-robot in the build tree (skips otherwise).
cairn_add_test(test_simulated_team
  SOURCES test_simulated_team.cpp
    ${console_dir}/main_window.cpp ${console_dir}/main_window.h
    ${console_dir}/simulated_team.cpp ${console_dir}/simulated_team.h
    ${console_dir}/console_options.cpp ${console_dir}/console_options.h
  LIBS cairn_widgets cairn_team
  LABELS integration gui slow TIMEOUT 90)
target_include_directories(test_simulated_team PRIVATE ${CMAKE_SOURCE_DIR}/app)
if(TARGET cairn-robot)
  add_dependencies(test_simulated_team cairn-robot)
endif()
