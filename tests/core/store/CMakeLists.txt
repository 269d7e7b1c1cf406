# Store tests (issue 3). The integration suite runs twice: on SQLite, and on a real
# PostgreSQL server that the store_postgres fixture starts on a spare loopback port.
set(CAIRN_TEST_PG_DIR ${CMAKE_CURRENT_BINARY_DIR}/postgres)
add_test(NAME store_postgres_start COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/postgres_fixture.sh start ${CAIRN_TEST_PG_DIR})
add_test(NAME store_postgres_stop COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/postgres_fixture.sh stop ${CAIRN_TEST_PG_DIR})
set_tests_properties(store_postgres_start PROPERTIES FIXTURES_SETUP cairn_postgres LABELS integration TIMEOUT 60)
set_tests_properties(store_postgres_stop PROPERTIES FIXTURES_CLEANUP cairn_postgres LABELS integration TIMEOUT 60)

add_library(cairn_store_testing STATIC test_database.cpp test_database.h coordinator_team.cpp coordinator_team.h)
target_include_directories(cairn_store_testing PUBLIC ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(cairn_store_testing PUBLIC cairn_store Qt6::Sql Qt6::Test)

cairn_add_test(test_store_suite SOURCES test_store_suite.cpp LIBS cairn_store_testing cairn_recording LABELS integration TIMEOUT 180)
add_test(NAME test_store_suite_postgres COMMAND test_store_suite)
set_tests_properties(test_store_suite_postgres PROPERTIES
  FIXTURES_REQUIRED cairn_postgres LABELS integration TIMEOUT 180
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XDG_RUNTIME_DIR=${CAIRN_TEST_RUNTIME_DIR};CAIRN_TEST_STORE_ENGINE=postgres;CAIRN_TEST_PG_DIR=${CAIRN_TEST_PG_DIR}")

# Several coordinators in one central database (issue 17): sessions tagged with their
# coordinator, three writing at once, batch sizes around the statement limits, a bad row
# in the middle of a batch (SQLite and PostgreSQL).
cairn_add_test(test_store_coordinators SOURCES test_store_coordinators.cpp LIBS cairn_store_testing LABELS integration TIMEOUT 180)
add_test(NAME test_store_coordinators_postgres COMMAND test_store_coordinators)
set_tests_properties(test_store_coordinators_postgres PROPERTIES
  FIXTURES_REQUIRED cairn_postgres LABELS integration TIMEOUT 180
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XDG_RUNTIME_DIR=${CAIRN_TEST_RUNTIME_DIR};CAIRN_TEST_STORE_ENGINE=postgres;CAIRN_TEST_PG_DIR=${CAIRN_TEST_PG_DIR}")

add_executable(store_crash_writer store_crash_writer.cpp)
target_link_libraries(store_crash_writer PRIVATE cairn_store)
cairn_add_test(test_store_crash SOURCES test_store_crash.cpp LIBS cairn_store LABELS integration TIMEOUT 60)
add_dependencies(test_store_crash store_crash_writer)

cairn_add_test(test_store_import
  SOURCES test_store_import.cpp ${CMAKE_SOURCE_DIR}/tests/fuzz/dataset_import_fuzz.cpp
  LIBS cairn_cli cairn_store_testing LABELS integration)
cairn_add_test(test_store_datasets SOURCES test_store_datasets.cpp LIBS cairn_store_testing LABELS slow TIMEOUT 300)

# Imported datasets (a MRCLAM slice at 20x, a CARMEN log) replay to the same reports; needs the data folder.
cairn_add_test(test_dataset_replay SOURCES test_dataset_replay.cpp LIBS cairn_recording cairn_fleet LABELS integration TIMEOUT 180)

# Replay as a link: record a live UDP session, replay it through a coordinator (SQLite and PostgreSQL).
cairn_add_test(test_replay_link SOURCES test_replay_link.cpp LIBS cairn_store_testing cairn_recording LABELS integration TIMEOUT 120)
add_test(NAME test_replay_link_postgres COMMAND test_replay_link)
set_tests_properties(test_replay_link_postgres PROPERTIES
  FIXTURES_REQUIRED cairn_postgres LABELS integration TIMEOUT 120
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XDG_RUNTIME_DIR=${CAIRN_TEST_RUNTIME_DIR};CAIRN_TEST_STORE_ENGINE=postgres;CAIRN_TEST_PG_DIR=${CAIRN_TEST_PG_DIR}")

# Reports no sensor table knows (a made-up module, data/anemometer-robot.json) land in
# generic_reports through the real recorder and export as CSV (SQLite and PostgreSQL).
cairn_add_test(test_generic_reports SOURCES test_generic_reports.cpp LIBS cairn_store_testing cairn_recording LABELS integration TIMEOUT 120)
add_test(NAME test_generic_reports_postgres COMMAND test_generic_reports)
set_tests_properties(test_generic_reports_postgres PROPERTIES
  FIXTURES_REQUIRED cairn_postgres LABELS integration TIMEOUT 120
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;XDG_RUNTIME_DIR=${CAIRN_TEST_RUNTIME_DIR};CAIRN_TEST_STORE_ENGINE=postgres;CAIRN_TEST_PG_DIR=${CAIRN_TEST_PG_DIR}")

# A PostgreSQL server that goes away mid-recording and comes back (issue 20): a server of
# its own from postgres_fixture.sh (start, halt, resume, stop), so the shared fixture's
# server stays up for the tests beside it; skipped where no server can run.
cairn_add_test(test_store_server_outage SOURCES test_store_server_outage.cpp
  LIBS cairn_store_testing cairn_recording cairn_test_support LABELS integration TIMEOUT 120)
