# cairn_store: the team database (SPEC §5, issue 3) — schema and migrations, the batched
# writer thread, queries, dataset importers and CSV export. QtCore + QtSql only.
find_package(ZLIB REQUIRED)
add_library(cairn_store STATIC
  store_settings.cpp store_settings.h
  store_connection.cpp store_connection.h
  schema.cpp schema.h
  report_rows.h
  report_batch.cpp report_batch.h
  float_blob.cpp float_blob.h
  import_summary.h
  batch_inserter.cpp batch_inserter.h
  catalog.cpp catalog.h
  writer_queue.cpp writer_queue.h
  report_writer_worker.cpp report_writer_worker.h
  report_writer.cpp report_writer.h
  report_queries.cpp report_queries.h
  replay_reader.cpp replay_reader.h
  store_check.cpp store_check.h
  csv_exporter.cpp csv_exporter.h
  dataset_import.cpp dataset_import.h
  mrclam_importer.cpp mrclam_importer.h
  carmen_importer.cpp carmen_importer.h)
target_include_directories(cairn_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_store PUBLIC cairn_protocol Qt6::Core Qt6::Sql PRIVATE ZLIB::ZLIB)
# The layouts the dataset importers encode raw packets by (dataset_import.h).
qt_add_resources(cairn_store "cairn_store_layouts"
  PREFIX "/cairn/protocol"
  BASE ${CMAKE_SOURCE_DIR}/resources/protocol
  FILES ${CMAKE_SOURCE_DIR}/resources/protocol/mrclam-robot.json ${CMAKE_SOURCE_DIR}/resources/protocol/carmen-robot.json)

# cairn_recorder: maps the coordinator's stream onto the store. A target of its own because
# it needs cairn_team, and cairn_links (below cairn_team) links cairn_store for replay.
add_library(cairn_recorder STATIC session_recorder.cpp session_recorder.h)
target_include_directories(cairn_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_recorder PUBLIC cairn_store cairn_team Qt6::Core)

# cairn_robot_catalog: the team robots the robot wizard describes (issue 6) — definition and
# checks, model file probe, layout table, storage. Its own target: the link check needs
# cairn_links, which sits above cairn_store.
add_library(cairn_robot_catalog STATIC
  robot_definition.cpp robot_definition.h
  model_file_probe.cpp model_file_probe.h
  layout_table.cpp layout_table.h
  robot_catalog.cpp robot_catalog.h)
target_include_directories(cairn_robot_catalog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(cairn_robot_catalog PUBLIC cairn_store cairn_links cairn_protocol Qt6::Core Qt6::Sql)
