# cairn_store: the team database (SPEC §5, issue 3) — schema and migrations, the batched
# writer thread, queries, dataset importers and CSV export. QtCore + QtSql only, and
# cairn_protocol (layouts, payload decoding): nothing above it (README.md).
find_package(ZLIB REQUIRED)
# libpq itself, under Qt's QPSQL driver: binary COPY for the PostgreSQL ingest (postgres_copy.h).
find_package(PostgreSQL REQUIRED)
add_library(cairn_store STATIC
  store_settings.cpp store_settings.h
  store_connection.cpp store_connection.h
  schema.cpp schema.h
  report_rows.h
  sensor_tables.cpp sensor_tables.h
  report_batch.cpp report_batch.h
  float_blob.cpp float_blob.h
  import_summary.h
  batch_inserter.cpp batch_inserter.h
  postgres_copy.cpp postgres_copy.h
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
target_link_libraries(cairn_store PUBLIC cairn_protocol Qt6::Core Qt6::Sql PRIVATE ZLIB::ZLIB PostgreSQL::PostgreSQL)
# The layouts the dataset importers encode raw packets by (dataset_import.h).
qt_add_resources(cairn_store "cairn_store_layouts"
  PREFIX "/cairn/protocol"
  BASE ${CMAKE_SOURCE_DIR}/resources/protocol
  FILES ${CMAKE_SOURCE_DIR}/resources/protocol/mrclam-robot.json ${CMAKE_SOURCE_DIR}/resources/protocol/carmen-robot.json)

