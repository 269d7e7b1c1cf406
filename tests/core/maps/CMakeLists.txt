# Map tests: grid formats against golden files in data/, the plan tools, the planner.
# The grid formats; the seeds of fuzz_mapinfo and fuzz_map_server through their properties.
cairn_add_test(test_grid_formats SOURCES test_grid_formats.cpp test_helpers.h ${CMAKE_SOURCE_DIR}/tests/fuzz/map_formats_fuzz.cpp LIBS cairn_maps)
cairn_add_test(test_image_header SOURCES test_image_header.cpp LIBS cairn_maps)
cairn_add_test(test_automatic_grid SOURCES test_automatic_grid.cpp LIBS cairn_maps)
cairn_add_test(test_line_extraction SOURCES test_line_extraction.cpp LIBS cairn_maps)
cairn_add_test(test_grid_planner SOURCES test_grid_planner.cpp LIBS cairn_maps)
cairn_add_test(test_sample_worlds SOURCES test_sample_worlds.cpp LIBS cairn_maps)
# The online log-odds grid (issue 15); the simulator's sensors for one agreement test.
cairn_add_test(test_online_grid SOURCES test_online_grid.cpp LIBS cairn_maps cairn_sim)
