# cairn_robot_wizard: the robot wizard's pages (issue 6). The checks and the storage are
# in core (cairn_fleet); these widgets only edit a RobotDefinition and show the
# checks' messages.
add_library(cairn_robot_wizard STATIC
  robot_wizard.cpp robot_wizard.h
  robot_wizard_pages.cpp robot_wizard_pages.h
  layout_editor_widget.cpp layout_editor_widget.h
  sensor_mount_preview.cpp sensor_mount_preview.h)
target_include_directories(cairn_robot_wizard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(cairn_robot_wizard PUBLIC cairn_fleet Qt6::Widgets)
