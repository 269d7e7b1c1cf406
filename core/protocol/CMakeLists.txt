# cairn_protocol: framing, layouts, payload codec, laser reassembly (SPEC §2, docs/protocol.md).
# The framer and codec are plain C++; only the layout loader uses QtCore (JSON).
add_library(cairn_protocol STATIC
  packet.cpp packet.h
  packet_framer.cpp packet_framer.h
  protocol_layout.cpp protocol_layout.h
  payload_codec.cpp payload_codec.h
  layout_loader.cpp layout_loader.h
  laser_scan_assembler.cpp laser_scan_assembler.h
  range_bearing_report.cpp range_bearing_report.h
  command_hazard.cpp command_hazard.h)
target_include_directories(cairn_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_protocol PUBLIC Qt6::Core)
set_target_properties(cairn_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)
qt_add_resources(cairn_protocol "cairn_protocol"
  PREFIX "/cairn/protocol"
  BASE ${CMAKE_SOURCE_DIR}/resources/protocol
  FILES ${CMAKE_SOURCE_DIR}/resources/protocol/cairn-robot.json ${CMAKE_SOURCE_DIR}/resources/protocol/cairn-robot-v1.json)
