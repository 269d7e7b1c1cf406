#pragma once
// The Gamebots message parser's fuzz entry (core/gamebots/message): libFuzzer calls it from
// fuzz_gamebots_message.cpp; test_gamebots replays the seed corpus through it on every
// build. Aborts on a broken property, returns 0 otherwise.
#include <cstddef>
#include <cstdint>

int cairnFuzzGamebotsMessage(const uint8_t *data, size_t size);
