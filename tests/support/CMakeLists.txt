# What the integration tests share: the one fake robot on a pseudo-terminal, the team
# harness around a real cairn-robot, the fake coordinator of the control-center tests, the
# report builder and the screenshot helper (see README.md). Include as "support/…".
add_library(cairn_test_support STATIC fake_robot_pty.cpp fake_robot_pty.h report_builder.h screenshots.h dataset_files.h seed_spread.h
  team_harness.cpp team_harness.h fake_coordinator.cpp fake_coordinator.h)
target_include_directories(cairn_test_support PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(cairn_test_support PRIVATE CAIRN_BIN_DIR="${CMAKE_BINARY_DIR}/bin" CAIRN_TESTS_DIR="${CMAKE_SOURCE_DIR}/tests")
target_link_libraries(cairn_test_support PUBLIC cairn_team cairn_recording cairn_center Qt6::Test util)
