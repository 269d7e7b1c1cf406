#pragma once
// The protocol layout loader's fuzz entry (core/protocol/layout_loader): libFuzzer calls it
// from fuzz_layout_loader.cpp; test_protocol_layout replays the seed corpus through it on
// every build. Aborts on a broken property, returns 0 otherwise.
#include <cstddef>
#include <cstdint>

int cairnFuzzLayoutLoader(const uint8_t *data, size_t size);
