# cairn_map_widgets: the 2D map views (issue 7): the console's live team map and the
# occupancy-grid editor. Drawing and mouse handling only; the edits, the automatic grid,
# the file formats and the planner are cairn_maps (core/maps).
add_library(cairn_map_widgets STATIC
  map_canvas.cpp map_canvas.h
  team_map_view.cpp team_map_view.h
  grid_editor_canvas.cpp grid_editor_canvas.h
  grid_editor_widget.cpp grid_editor_widget.h)
target_include_directories(cairn_map_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(cairn_map_widgets PUBLIC cairn_maps cairn_slam cairn_protocol cairn_widgets Qt6::Widgets)
