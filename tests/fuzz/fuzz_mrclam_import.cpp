// libFuzzer target: the MRCLAM importer (core/store/mrclam_importer) into an in-memory
// SQLite database, properties in dataset_import_fuzz.cpp. Seeds: tests/fuzz/corpus/mrclam_import
// (five files separated by "====" lines). Build and run: docs/fuzzing.md.
#include "fuzz/dataset_import_fuzz.h"

#include <QCoreApplication>

// Qt Sql finds its SQLite driver through the application's plugin paths.
extern "C" int LLVMFuzzerInitialize(int *argc, char ***argv) {
  static QCoreApplication app(*argc, *argv);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return cairnFuzzMrclamImport(data, size); }
