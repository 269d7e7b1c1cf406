// libFuzzer target: the scenario reader (core/runtime/scenario), properties in
// scenario_fuzz.cpp. Seeds: tests/fuzz/corpus/scenario. Build and run: docs/fuzzing.md.
#include "fuzz/scenario_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return cairnFuzzScenario(data, size); }
