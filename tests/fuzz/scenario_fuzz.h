#pragma once
// The scenario reader's fuzz entry (core/runtime/scenario): libFuzzer calls it from
// fuzz_scenario.cpp; test_scenario replays the seed corpus through it on every build.
// Aborts on a broken property, returns 0 otherwise.
#include <cstddef>
#include <cstdint>

/// The input is written to SCRATCH/scenarios/fuzz.json and read by loadScenario;
/// SCRATCH/maps is the source tree's resources/maps, so "../maps/office_lines.xml" opens.
int cairnFuzzScenario(const uint8_t *data, size_t size);
