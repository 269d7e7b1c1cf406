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
  grid_transfer.cpp grid_transfer.h
  fault_relay.cpp fault_relay.h)
target_include_directories(cairn_center_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_center_link PUBLIC cairn_protocol cairn_slam cairn_maps Qt6::Core Qt6::Network PRIVATE PkgConfig::SODIUM)
qt_add_resources(cairn_center_link "cairn_center_link"
  PREFIX "/cairn/center"
  BASE ${CMAKE_SOURCE_DIR}/resources/protocol
  FILES ${CMAKE_SOURCE_DIR}/resources/protocol/cairn-center.json)

# cairn_center: the control center's runtime (ControlCenter), a coordinator's uplink to it
# (CoordinatorUplink, on the team runtime), the datagram plumbing both share, and the
# deployments (`cairn run --deployment`, `cairn center`).
add_library(cairn_center STATIC
  message_socket.cpp message_socket.h
  control_center.cpp control_center.h
  coordinator_uplink.cpp coordinator_uplink.h
  deployment.cpp deployment.h
  deployment_run.cpp deployment_run.h
  center_recording.cpp center_recording.h)
target_include_directories(cairn_center PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_center PUBLIC cairn_center_link cairn_globalmap cairn_runtime cairn_eval cairn_maps
  Qt6::Core Qt6::Network PRIVATE Qt6::Concurrent)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/resources/deployments DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn)
