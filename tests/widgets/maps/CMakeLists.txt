# The grid editor driven with mouse events (offscreen).
cairn_add_test(test_grid_editor SOURCES test_grid_editor.cpp LIBS cairn_map_widgets LABELS unit gui)
