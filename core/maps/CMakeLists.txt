# cairn_maps: occupancy grids, their file formats, plan-image tools (automatic grid,
# line extraction) and the grid planner (SPEC §6, §9). Plain C++20 + OpenCV; QtCore only
# for the XML formats (QXmlStreamReader). No widgets.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(cairn_maps STATIC
  map_result.h
  text_numbers.cpp text_numbers.h
  occupancy_grid.cpp occupancy_grid.h
  online_grid.cpp online_grid.h
  mapinfo_format.cpp mapinfo_format.h
  map_server_format.cpp map_server_format.h
  grid_image.cpp grid_image.h
  plan_image.cpp plan_image.h
  image_header.cpp image_header.h
  automatic_grid.cpp automatic_grid.h
  line_map_segment.cpp line_map_segment.h
  line_map.cpp line_map.h
  line_map_format.cpp line_map_format.h
  segment_merger.cpp segment_merger.h
  line_extractor.cpp line_extractor.h
  planning_grid.cpp planning_grid.h
  grid_planner.cpp grid_planner.h
  world_path_planner.cpp world_path_planner.h
  grid_edit.cpp grid_edit.h
  line_map_edit.cpp line_map_edit.h
)
target_include_directories(cairn_maps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(cairn_maps SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(cairn_maps PUBLIC ${OpenCV_LIBS} PRIVATE cairn_common Qt6::Core)
set_target_properties(cairn_maps PROPERTIES POSITION_INDEPENDENT_CODE ON)
