# core/center: the control center. cairn_center_link is the wire between the center and its
# coordinators (messages by resources/protocol/cairn-center.json, authenticated datagrams,
# versioned map transfer, a fault-injecting relay for tests); the center runtime builds on it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

add_library(cairn_center_link STATIC
  center_messages.cpp center_messages.h
  secure_datagram.cpp secure_datagram.h
  center_channel.cpp center_channel.h
  map_transfer.cpp map_transfer.h
  fault_relay.cpp fault_relay.h)
target_include_directories(cairn_center_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_center_link PUBLIC cairn_protocol cairn_slam Qt6::Core Qt6::Network PRIVATE PkgConfig::SODIUM)
qt_add_resources(cairn_center_link "cairn_center_link"
  PREFIX "/cairn/center"
  BASE ${CMAKE_SOURCE_DIR}/resources/protocol
  FILES ${CMAKE_SOURCE_DIR}/resources/protocol/cairn-center.json)
