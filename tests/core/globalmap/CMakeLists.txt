# Tests of the global map (core/globalmap): the transform's Jacobians against numeric ones,
# alignment of local maps cut from the building world's true walls (any heading, ambiguous
# and refused cases with their reasons), and the incremental global map against the walls.
cairn_add_test(test_map_transform SOURCES test_map_transform.cpp LIBS cairn_globalmap)
# About 45 s on one core (30 building pairs at ~1 s each): a timeout with room for a loaded machine.
cairn_add_test(test_map_alignment SOURCES test_map_alignment.cpp building_local_maps.h LIBS cairn_globalmap cairn_maps cairn_eval TIMEOUT 400)
cairn_add_test(test_global_map SOURCES test_global_map.cpp building_local_maps.h LIBS cairn_globalmap cairn_maps cairn_eval TIMEOUT 300)
# The frontier explorer on hand-made grids, and a short exploration of the office world in
# the simulator (explore_sim, which bench_explore shares).
cairn_add_test(test_frontier_explorer SOURCES test_frontier_explorer.cpp explore_sim.cpp explore_sim.h
  LIBS cairn_globalmap cairn_maps cairn_eval cairn_sim Qt6::Core TIMEOUT 300)
# The center's fused occupancy grid from placed coordinator grids.
cairn_add_test(test_grid_fusion SOURCES test_grid_fusion.cpp LIBS cairn_globalmap)
