# Map tests: grid formats against golden files in data/, the plan tools, the planner.
cairn_add_test(test_grid_formats SOURCES test_grid_formats.cpp test_helpers.h LIBS cairn_maps)
cairn_add_test(test_automatic_grid SOURCES test_automatic_grid.cpp LIBS cairn_maps)
cairn_add_test(test_line_extraction SOURCES test_line_extraction.cpp LIBS cairn_maps)
cairn_add_test(test_grid_planner SOURCES test_grid_planner.cpp LIBS cairn_maps)
# The test calls the subcommands without starting the cairn binary.
cairn_add_test(test_map_commands
  SOURCES test_map_commands.cpp
  LIBS cairn_cli LABELS integration)
cairn_add_test(test_sample_worlds SOURCES test_sample_worlds.cpp LIBS cairn_maps)
# The grid editor driven with mouse events (offscreen).
cairn_add_test(test_grid_editor SOURCES test_grid_editor.cpp LIBS cairn_map_widgets LABELS unit gui)
