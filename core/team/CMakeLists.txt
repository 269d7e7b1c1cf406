# cairn_team: the coordinator core — robots, decoding by layout, module commands.
add_library(cairn_team STATIC coordinator.cpp coordinator.h depth_cloud_assembler.cpp depth_cloud_assembler.h
  device_clock.cpp device_clock.h)
target_include_directories(cairn_team PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_team PUBLIC cairn_links cairn_protocol Qt6::Core)
