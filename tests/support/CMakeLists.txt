# What the integration tests share: the one fake robot on a pseudo-terminal and the report
# builder (see README.md). Include as "support/…".
add_library(cairn_test_support STATIC fake_robot_pty.cpp fake_robot_pty.h report_builder.h)
target_include_directories(cairn_test_support PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(cairn_test_support PUBLIC cairn_team Qt6::Test util)
