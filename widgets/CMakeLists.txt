# cairn_widgets: reusable widgets of the console. They show and edit values handed to
# them (core types as snapshots) and emit what the user asked for; app/ wires them.
add_library(cairn_widgets STATIC
  robot_list_widget.cpp robot_list_widget.h
  packet_log_entry.cpp packet_log_entry.h
  packet_log_model.cpp packet_log_model.h
  packet_log_widget.cpp packet_log_widget.h
  packet_detail_widget.cpp packet_detail_widget.h
  settings_field_editor.cpp settings_field_editor.h
  module_settings_widget.cpp module_settings_widget.h
  link_status_widget.cpp link_status_widget.h
  connection_manager_widget.cpp connection_manager_widget.h
  coordinator_settings.cpp coordinator_settings.h
  coordinator_settings_dialog.cpp coordinator_settings_dialog.h
  teleop_widget.cpp teleop_widget.h
  waypoint_list_widget.cpp waypoint_list_widget.h
  time_plot_widget.cpp time_plot_widget.h
  sensor_data_widget.cpp sensor_data_widget.h
  pose_fusion_widget.cpp pose_fusion_widget.h
  packet_debugger_tree.cpp packet_debugger_tree.h
  command_composer_widget.cpp command_composer_widget.h
  confirm_guard.cpp confirm_guard.h
  fleet_settings_widget.cpp fleet_settings_widget.h)
target_include_directories(cairn_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_widgets PUBLIC cairn_team cairn_fusion Qt6::Widgets)
add_subdirectory(view3d)
add_subdirectory(robot_wizard)
add_subdirectory(maps)
add_subdirectory(center)
