# cairn_sim: the built-in multi-robot simulator (issue 5, SPEC §10): worlds loaded from
# occupancy grids, line maps or floor plans, differential-drive robots with per-robot
# sensor sets, seeded noise. Plain C++20; cairn_maps loads the world files. No Qt here.
add_library(cairn_sim STATIC
  random.h
  world.cpp world.h
  sensors.h
  robot.cpp robot.h
  simulator.cpp simulator.h
)
target_include_directories(cairn_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_sim PUBLIC cairn_maps cairn_common)
set_target_properties(cairn_sim PROPERTIES POSITION_INDEPENDENT_CODE ON AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# The Gamebots (USARSim) text protocol: message parser/formatter, plain C++, shared by
# the server below and the USARSim client link in core/links.
add_library(cairn_gamebots_protocol STATIC gamebots_message.cpp gamebots_message.h)
target_include_directories(cairn_gamebots_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
set_target_properties(cairn_gamebots_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# The simulator served over TCP in the Gamebots protocol (`cairn sim --gamebots`): Qt
# Network for the sockets, so it is a library of its own and cairn_sim stays Qt-free.
add_library(cairn_gamebots STATIC gamebots_server.cpp gamebots_server.h)
target_link_libraries(cairn_gamebots PUBLIC cairn_sim cairn_gamebots_protocol Qt6::Core Qt6::Network)
set_target_properties(cairn_gamebots PROPERTIES AUTOMOC ON)
