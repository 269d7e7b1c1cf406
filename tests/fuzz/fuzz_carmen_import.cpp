// libFuzzer target: the CARMEN importer (core/store/carmen_importer) into an in-memory
// SQLite database, properties in dataset_import_fuzz.cpp. Seeds: tests/fuzz/corpus/carmen_import.
// Build and run: docs/fuzzing.md.
#include "fuzz/dataset_import_fuzz.h"

#include <QCoreApplication>

// Qt Sql finds its SQLite driver through the application's plugin paths.
extern "C" int LLVMFuzzerInitialize(int *argc, char ***argv) {
  static QCoreApplication app(*argc, *argv);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return cairnFuzzCarmenImport(data, size); }
