# Tests of the SLAM core (tests/slam). Dataset tests read CAIRN_DATA and skip without it.
cairn_add_test(test_slam_models SOURCES test_slam_models.cpp SlamTestHelpers.h LIBS cairn_slam)
target_include_directories(test_slam_models PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
cairn_add_test(test_slam_filter SOURCES test_slam_filter.cpp SlamTestHelpers.h LIBS cairn_slam)
target_include_directories(test_slam_filter PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
cairn_add_test(test_slam_association SOURCES test_slam_association.cpp SlamTestHelpers.h LIBS cairn_slam)
target_include_directories(test_slam_association PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
cairn_add_test(test_slam_consistency SOURCES test_slam_consistency.cpp LIBS cairn_slam TIMEOUT 300)
cairn_add_test(test_slam_bad_data SOURCES test_slam_bad_data.cpp LIBS cairn_slam)
cairn_add_test(test_slam_lines SOURCES test_slam_lines.cpp LaserTestHelpers.h LIBS cairn_slam)
target_include_directories(test_slam_lines PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The console's SLAM worker (app/console/slam_worker.*) on its own thread; its sources are
# compiled in because app/ builds only the executable.
if(TARGET cairn_protocol)
  cairn_add_test(test_slam_worker
    SOURCES ${CMAKE_SOURCE_DIR}/tests/app/test_slam_worker.cpp
      ${CMAKE_SOURCE_DIR}/app/console/slam_worker.cpp ${CMAKE_SOURCE_DIR}/app/console/slam_worker.h
      LaserTestHelpers.h
    LIBS cairn_slam cairn_protocol LABELS integration TIMEOUT 60)
  target_include_directories(test_slam_worker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/app)
endif()
cairn_add_test(test_slam_carmen SOURCES test_slam_carmen.cpp LIBS cairn_slam LABELS integration TIMEOUT 120)
cairn_add_test(test_slam_mrclam SOURCES test_slam_mrclam.cpp LIBS cairn_slam LABELS slow TIMEOUT 600)

if(CAIRN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_slam_step bench/bench_slam_step.cpp)
  target_link_libraries(bench_slam_step PRIVATE cairn_slam benchmark::benchmark)
  add_executable(bench_line_extraction bench/bench_line_extraction.cpp LaserTestHelpers.h)
  target_link_libraries(bench_line_extraction PRIVATE cairn_slam benchmark::benchmark)
  target_include_directories(bench_line_extraction PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
