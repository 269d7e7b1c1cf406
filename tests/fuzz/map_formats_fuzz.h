#pragma once
// The grid readers' fuzz entries (core/maps): MAPINFO XML (mapinfo_format) and map_server
// YAML + image (map_server_format). libFuzzer calls them from fuzz_mapinfo.cpp and
// fuzz_map_server.cpp; test_grid_formats replays the seed corpora through them on every
// build. Abort on a broken property, return 0 otherwise.
#include <cstddef>
#include <cstdint>

int cairnFuzzMapInfo(const uint8_t *data, size_t size);
/// The input is the YAML, a line "---- image" and the image bytes (written as "map.pgm"
/// beside the YAML; the YAML may name any image, only that one exists).
int cairnFuzzMapServer(const uint8_t *data, size_t size);
