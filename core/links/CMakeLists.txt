# cairn_links: serial, UDP and TCP links, replay of a recorded session, and USARSim (Gamebots), each run by a
# worker on its own thread. Replay reads the team database through cairn_store (which
# depends only on cairn_protocol, so there is no cycle).
add_library(cairn_links STATIC
  link.cpp link.h
  link_worker.cpp link_worker.h
  serial_link_worker.cpp serial_link_worker.h
  udp_link_worker.cpp udp_link_worker.h
  tcp_link_worker.cpp tcp_link_worker.h
  replay_link_worker.cpp replay_link_worker.h
  usarsim_settings.cpp usarsim_settings.h
  usarsim_link_worker.cpp usarsim_link_worker.h)
target_include_directories(cairn_links PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_links PUBLIC cairn_common cairn_protocol cairn_store cairn_gamebots Qt6::Core Qt6::Network Qt6::SerialPort)
