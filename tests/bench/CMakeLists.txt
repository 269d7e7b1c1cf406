# Benchmark executables (Google Benchmark). Built with CAIRN_BUILD_BENCHMARKS; run by hand
# or by .ci/run, which prints their figures. Never registered as tests.
find_package(benchmark REQUIRED)
add_executable(bench_packet_framer bench_packet_framer.cpp)
target_link_libraries(bench_packet_framer PRIVATE cairn_protocol benchmark::benchmark)

# Team database ingest and query (issues 3, 17): SQLite, and PostgreSQL on a server it
# starts itself with the tests' fixture (or CAIRN_BENCH_PG_URL's), three coordinators at once.
add_executable(bench_store bench_store.cpp)
target_link_libraries(bench_store PRIVATE cairn_store_testing benchmark::benchmark)
target_compile_definitions(bench_store PRIVATE CAIRN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(bench_maps bench_maps.cpp)
target_link_libraries(bench_maps PRIVATE cairn_maps benchmark::benchmark)
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE cairn_maps benchmark::benchmark)
# The online occupancy grid (issue 15): per laser scan, ring and re-inserted scan; target ≤ 1 ms per scan.
add_executable(bench_online_grid bench_online_grid.cpp)
target_link_libraries(bench_online_grid PRIVATE cairn_maps benchmark::benchmark)
# Pose fusion (issue 16): the thesis's straight run and gyro + stereo run over 20 seeds,
# NEES, then the filter's cost per step and per late heading.
add_executable(bench_pose_fusion bench_pose_fusion.cpp)
target_link_libraries(bench_pose_fusion PRIVATE cairn_fusion cairn_sim cairn_slam benchmark::benchmark)
target_include_directories(bench_pose_fusion PRIVATE ${CMAKE_SOURCE_DIR}/tests)
# The grid editor's repaint on a 2000 × 2000-cell grid over a 4000 × 4000 px plan (issue 7),
# offscreen; target under 16 ms per frame.
if(CAIRN_GUI)
  add_executable(bench_grid_editor bench_grid_editor.cpp)
  target_link_libraries(bench_grid_editor PRIVATE cairn_map_widgets benchmark::benchmark)
endif()

# The live 3D view under load (issue 8): needs OpenGL, run it under xvfb-run.
if(TARGET cairn_view3d_testing)
  find_package(VTK 9.1 REQUIRED COMPONENTS ${CAIRN_VIEW3D_VTK_MODULES})
  add_executable(bench_view3d bench_view3d.cpp)
  target_link_libraries(bench_view3d PRIVATE cairn_view3d_testing)
  vtk_module_autoinit(TARGETS bench_view3d MODULES ${VTK_LIBRARIES})
endif()
# Simulator speed, 4 robots with all sensors (issue 5); target ≥ 50 simulated s per s.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE cairn_sim benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE CAIRN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The console window's UI-thread latency with 4 robots streaming over UDP (issue 6); target
# no event-loop tick later than 50 ms. The window holds an OpenGL view: run under xvfb-run.
if(CAIRN_GUI)
  add_executable(bench_console_latency bench_console_latency.cpp)
  target_link_libraries(bench_console_latency PRIVATE cairn_console)
endif()
# The control center (issue 17): the shipped deployment four ways side by side (known and
# unknown frames, a faulty relay with an attacker, restarts), as separate processes.
add_executable(bench_center bench_center.cpp)
target_link_libraries(bench_center PRIVATE cairn_center)
target_compile_definitions(bench_center PRIVATE CAIRN_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(bench_center cairn cairn-robot)
# Global map fusion (issue 17): three coordinators' maps of the building world over seeds
# 11–40: transform errors, aligned/ambiguous/refused shares, fused-map RMSE and duplicates,
# CPU per GlobalMap::update(). Prints figures only (no Google Benchmark loops: one update is
# hundreds of ms).
add_executable(bench_map_alignment bench_map_alignment.cpp)
target_link_libraries(bench_map_alignment PRIVATE cairn_globalmap cairn_maps cairn_eval)
target_include_directories(bench_map_alignment PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(bench_map_alignment PRIVATE CAIRN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Frontier exploration of the building (issue 17): three coordinators' six robots against
# one coordinator's two, nearest-frontier and market assignment, over seeds 11….
add_executable(bench_explore bench_explore.cpp ${CMAKE_SOURCE_DIR}/tests/core/globalmap/explore_sim.cpp)
target_link_libraries(bench_explore PRIVATE cairn_globalmap cairn_maps cairn_eval cairn_sim Qt6::Core)
target_include_directories(bench_explore PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(bench_explore PRIVATE CAIRN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The aerial–ground experiment (issue 18, thesis Figs. 5.19–5.20): a quad-rotor tracking a
# ground robot in the office over seeds 11–30. Prints figures only.
add_executable(bench_aerial_tracking bench_aerial_tracking.cpp)
target_link_libraries(bench_aerial_tracking PRIVATE cairn_eval)
target_include_directories(bench_aerial_tracking PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(bench_aerial_tracking PRIVATE CAIRN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# MRCLAM dataset 6 through the live path (issue 18): import, replay at full speed into the
# coordinator and the SLAM feed with robot sightings on, against the offline runner.
add_executable(bench_mrclam_live bench_mrclam_live.cpp)
target_link_libraries(bench_mrclam_live PRIVATE cairn_runtime cairn_eval cairn_store Qt6::Core)
target_include_directories(bench_mrclam_live PRIVATE ${CMAKE_SOURCE_DIR}/tests)
# `cairn run --speed` (issue 19): a scenario over seeds in real time and on the stepped clock,
# wall time and figures side by side. Prints figures only.
add_executable(bench_run_speed bench_run_speed.cpp)
target_link_libraries(bench_run_speed PRIVATE cairn_runtime)
target_include_directories(bench_run_speed PRIVATE ${CMAKE_SOURCE_DIR}/tests)
add_dependencies(bench_run_speed cairn-robot)
