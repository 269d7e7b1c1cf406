# Tests of core/eval: the dataset runners end to end on the shared datasets (CAIRN_DATA;
# skipped, and reported as skipped, without them).
# ATE alignment and the NEES consistency test (95 % bounds, shares outside them; issue 19).
cairn_add_test(test_trajectory_metrics SOURCES test_trajectory_metrics.cpp LIBS cairn_eval LABELS unit)
# The true grid of a wall world that online grids are judged against.
cairn_add_test(test_grid_truth SOURCES test_grid_truth.cpp LIBS cairn_eval LABELS unit)
cairn_add_test(test_slam_carmen SOURCES test_slam_carmen.cpp LIBS cairn_eval LABELS integration TIMEOUT 120)
cairn_add_test(test_slam_mrclam SOURCES test_slam_mrclam.cpp LIBS cairn_eval LABELS slow TIMEOUT 600)
# MRCLAM dataset 6 ATE of every robot in the three association modes, pinned to 1e-6 m.
cairn_add_test(test_slam_golden SOURCES test_slam_golden.cpp LIBS cairn_eval LABELS slow TIMEOUT 600)

# The dataset runs of the README's figures (printed, not asserted).
if(CAIRN_BUILD_BENCHMARKS)
  add_executable(carmen_seeds bench/carmen_seeds.cpp)
  target_link_libraries(carmen_seeds PRIVATE cairn_eval)
  add_executable(mrclam_runs bench/mrclam_runs.cpp)
  target_link_libraries(mrclam_runs PRIVATE cairn_eval)
endif()
# The aerial–ground experiment (issue 18) on one seed of the office.
cairn_add_test(test_aerial_tracking SOURCES test_aerial_tracking.cpp LIBS cairn_eval LABELS integration TIMEOUT 120)
target_compile_definitions(test_aerial_tracking PRIVATE CAIRN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
