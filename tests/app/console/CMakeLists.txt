# Tests of the console window (app/console): the window with real links and robots
# (offscreen; the 3D session test under xvfb-run).
function(cairn_add_console_test NAME)
  cmake_parse_arguments(C "GUI;ROBOT" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  set(gui)
  if(C_GUI)
    set(gui GUI)
  endif()
  cairn_add_test(${NAME} SOURCES ${NAME}.cpp LIBS cairn_console cairn_test_support ${C_LIBS} LABELS ${C_LABELS} TIMEOUT ${C_TIMEOUT} ${gui})
  if(C_ROBOT AND TARGET cairn-robot)
    add_dependencies(${NAME} cairn-robot)
  endif()
endfunction()

cairn_add_console_test(test_main_window LABELS integration gui TIMEOUT 60)
# Real simulated robots: need the firmware's cairn-robot in the build tree (skip otherwise).
cairn_add_console_test(test_simulated_team ROBOT LABELS integration gui slow TIMEOUT 90)
cairn_add_console_test(test_teleop ROBOT LABELS integration gui slow TIMEOUT 120)
cairn_add_console_test(test_console_tabs ROBOT LABELS integration gui slow TIMEOUT 120)
cairn_add_console_test(test_robot_wizard_live ROBOT LABELS integration gui slow TIMEOUT 90)
# The Map, 3D Map and Map Editor tabs (offscreen: the 3D view must stay off).
cairn_add_console_test(test_map_tabs LABELS integration gui TIMEOUT 60)
# Tours per robot placed on the Map tab, checked against the world map, on a real serial link.
cairn_add_console_test(test_tour_tool LABELS integration gui TIMEOUT 60)
# One module across three real robots: compared, pushed, confirmed by each read-back.
cairn_add_console_test(test_fleet_settings ROBOT LABELS integration gui slow TIMEOUT 90)
# A recorded session in the 3D tab (chooser, time slider) from a real SQLite file; needs OpenGL.
cairn_add_console_test(test_session_3d GUI LABELS integration gui TIMEOUT 120)
# The Links tab's connection manager: forms, a replay from a recorded SQLite file, pause, seek, remove.
cairn_add_console_test(test_connection_manager LIBS cairn_recording LABELS integration gui TIMEOUT 90)
# The control-center window against coordinators played by the test over loopback UDP.
cairn_add_console_test(test_center_window LABELS integration gui TIMEOUT 60)
