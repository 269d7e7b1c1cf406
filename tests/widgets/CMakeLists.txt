# Tests of the reusable widgets (offscreen platform; view3d under xvfb-run).
cairn_add_test(test_module_settings_widget SOURCES test_module_settings_widget.cpp
  LIBS cairn_widgets cairn_test_support LABELS unit gui)
cairn_add_test(test_packet_log_widget SOURCES test_packet_log_widget.cpp
  LIBS cairn_widgets cairn_test_support LABELS unit gui)
cairn_add_test(test_robot_list_widget SOURCES test_robot_list_widget.cpp
  LIBS cairn_widgets LABELS unit gui)
cairn_add_test(test_console_widgets SOURCES test_console_widgets.cpp
  LIBS cairn_widgets LABELS unit gui)
cairn_add_test(test_pose_fusion_widget SOURCES test_pose_fusion_widget.cpp
  LIBS cairn_widgets LABELS unit gui)
add_subdirectory(maps)
add_subdirectory(robot_wizard)
add_subdirectory(view3d)
