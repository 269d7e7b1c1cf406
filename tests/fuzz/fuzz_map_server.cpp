// libFuzzer target: the map_server YAML + image reader (core/maps/map_server_format),
// properties in map_formats_fuzz.cpp. Seeds: tests/fuzz/corpus/map_server (YAML, a line
// "---- image", PGM bytes). Build and run: docs/fuzzing.md.
#include "fuzz/map_formats_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return cairnFuzzMapServer(data, size); }
