// libFuzzer target: the Gamebots message parser (core/gamebots/message), properties in
// gamebots_message_fuzz.cpp. Seeds: tests/fuzz/corpus/gamebots_message. Build and run:
// docs/fuzzing.md.
#include "fuzz/gamebots_message_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return cairnFuzzGamebotsMessage(data, size); }
