# cairn_sim: the built-in multi-robot simulator (issue 5, SPEC §10): worlds loaded from
# occupancy grids, line maps or floor plans, differential-drive robots with per-robot
# sensor sets, seeded noise. Plain C++20; cairn_maps loads the world files. No Qt here.
add_library(cairn_sim STATIC
  random.h
  sensor_schedule.h
  world.cpp world.h
  sensors.h
  robot.cpp robot.h
  aerial_robot.cpp aerial_robot.h
  simulator.cpp simulator.h
)
target_include_directories(cairn_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_sim PUBLIC cairn_maps cairn_common)
set_target_properties(cairn_sim PROPERTIES POSITION_INDEPENDENT_CODE ON AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)
