# cairn_recording: a live session into the team database (README.md) — the coordinator's
# decoded reports, laser scans and depth clouds onto the store's tables, every link's raw
# packets into the packet log. Above cairn_team and cairn_store; nothing in core links it.
add_library(cairn_recording STATIC session_recorder.cpp session_recorder.h)
target_include_directories(cairn_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_recording PUBLIC cairn_store cairn_team cairn_links cairn_protocol Qt6::Core Qt6::Sql)
