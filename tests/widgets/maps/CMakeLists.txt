# The grid editor driven with mouse events (offscreen).
cairn_add_test(test_grid_editor SOURCES test_grid_editor.cpp LIBS cairn_map_widgets LABELS unit gui)
# The Map tab's view: the online grid's frontiers drawn (offscreen).
cairn_add_test(test_team_map_view SOURCES test_team_map_view.cpp LIBS cairn_map_widgets LABELS unit gui)
