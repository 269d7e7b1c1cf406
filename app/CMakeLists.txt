# The `cairn` executable: the console window and the command-line subcommands.
add_executable(cairn
  main.cpp
  cli/subcommands.cpp cli/subcommands.h
  cli/decode_command.cpp
  cli/slam_command.cpp
  cli/store_commands.cpp cli/store_commands.h
  cli/map_commands.cpp cli/map_commands.h
  console/console_main.cpp console/console_main.h
  console/console_options.cpp console/console_options.h
  console/simulated_team.cpp console/simulated_team.h
  console/main_window.cpp console/main_window.h)
target_include_directories(cairn PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/core)
target_link_libraries(cairn PRIVATE cairn_protocol cairn_team cairn_slam cairn_store cairn_maps cairn_widgets Qt6::Widgets)
install(TARGETS cairn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
