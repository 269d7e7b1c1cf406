# cairn_fleet: the team's robots as the robot wizard describes them (issue 6, README.md) —
# definition and checks, model file probe, layout table, their storage in the team
# database. Above cairn_store (storage) and cairn_links (the link URI check).
add_library(cairn_fleet STATIC
  robot_definition.cpp robot_definition.h
  model_file_probe.cpp model_file_probe.h
  layout_table.cpp layout_table.h
  robot_catalog.cpp robot_catalog.h)
target_include_directories(cairn_fleet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_fleet PUBLIC cairn_store cairn_links cairn_protocol Qt6::Core Qt6::Sql)
