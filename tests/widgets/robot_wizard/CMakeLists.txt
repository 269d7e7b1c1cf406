# The robot wizard (issue 6): the pages against a real SQLite file.
cairn_add_test(test_robot_wizard SOURCES test_robot_wizard.cpp
  LIBS cairn_robot_wizard cairn_test_support LABELS unit gui TIMEOUT 60)
