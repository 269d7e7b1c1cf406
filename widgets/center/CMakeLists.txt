# cairn_center_widgets: the control-center window's tables (issue 17). They show rows the
# window builds from the ControlCenter and emit what the operator picked; no center logic.
add_library(cairn_center_widgets STATIC
  status_table.cpp status_table.h
  coordinator_table_widget.cpp coordinator_table_widget.h
  map_pair_table_widget.cpp map_pair_table_widget.h
  command_table_widget.cpp command_table_widget.h)
target_include_directories(cairn_center_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(cairn_center_widgets PUBLIC Qt6::Widgets)
