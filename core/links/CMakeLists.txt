# cairn_links: serial, UDP and TCP links, each run by a worker on its own thread.
add_library(cairn_links STATIC
  link.cpp link.h
  link_worker.cpp link_worker.h
  serial_link_worker.cpp serial_link_worker.h
  udp_link_worker.cpp udp_link_worker.h
  tcp_link_worker.cpp tcp_link_worker.h)
target_include_directories(cairn_links PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_links PUBLIC cairn_protocol Qt6::Core Qt6::Network Qt6::SerialPort)
