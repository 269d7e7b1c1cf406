// libFuzzer target: the protocol layout loader (core/protocol/layout_loader), properties
// in layout_loader_fuzz.cpp. Seeds: tests/fuzz/corpus/layout_loader. Build and run:
// docs/fuzzing.md.
#include "fuzz/layout_loader_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return cairnFuzzLayoutLoader(data, size); }
