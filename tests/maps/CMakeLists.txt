# Map tests: grid formats against golden files in data/, the plan tools, the planner.
cairn_add_test(test_grid_formats SOURCES test_grid_formats.cpp test_helpers.h LIBS cairn_maps)
cairn_add_test(test_automatic_grid SOURCES test_automatic_grid.cpp LIBS cairn_maps)
cairn_add_test(test_line_extraction SOURCES test_line_extraction.cpp LIBS cairn_maps)
cairn_add_test(test_grid_planner SOURCES test_grid_planner.cpp LIBS cairn_maps)
# The subcommands are compiled in: the test calls them without starting the cairn binary.
cairn_add_test(test_map_commands
  SOURCES test_map_commands.cpp ${CMAKE_SOURCE_DIR}/app/cli/map_commands.cpp ${CMAKE_SOURCE_DIR}/app/cli/map_commands.h
  LIBS cairn_maps Qt6::Core LABELS integration)
target_include_directories(test_map_commands PRIVATE ${CMAKE_SOURCE_DIR}/app)
cairn_add_test(test_sample_worlds SOURCES test_sample_worlds.cpp LIBS cairn_maps)
