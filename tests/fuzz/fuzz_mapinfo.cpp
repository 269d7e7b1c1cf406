// libFuzzer target: the MAPINFO grid reader (core/maps/mapinfo_format), properties in
// map_formats_fuzz.cpp. Seeds: tests/fuzz/corpus/mapinfo. Build and run: docs/fuzzing.md.
#include "fuzz/map_formats_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return cairnFuzzMapInfo(data, size); }
