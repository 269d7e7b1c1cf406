# cairn_gamebots: USARSim's Gamebots text protocol (message parser and formatter, plain
# C++) and the built-in simulator served over TCP in it (`cairn sim --gamebots`; Qt
# Network). The USARSim client link in core/links speaks the same messages.
add_library(cairn_gamebots STATIC message.cpp message.h server.cpp server.h)
target_include_directories(cairn_gamebots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_gamebots PUBLIC cairn_sim cairn_common Qt6::Core Qt6::Network)
