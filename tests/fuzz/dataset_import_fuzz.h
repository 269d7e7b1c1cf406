#pragma once
// The dataset importers' fuzz entries (core/store): MRCLAM and CARMEN. Neither has a
// parsing layer below the database (each line goes straight into the import's batch), so
// the whole import runs, into an in-memory SQLite database. libFuzzer calls them from
// fuzz_mrclam_import.cpp and fuzz_carmen_import.cpp; test_store_import replays the seed
// corpora through them on every build. Abort on a broken property, return 0 otherwise.
#include <cstddef>
#include <cstdint>

/// The input is the dataset's five files in the order Barcodes.dat, Landmark_Groundtruth.dat,
/// Robot1_Odometry.dat, Robot1_Measurement.dat, Robot1_Groundtruth.dat, separated by lines
/// "====" (missing ones are empty).
int cairnFuzzMrclamImport(const uint8_t *data, size_t size);
/// The input is a CARMEN log (plain text).
int cairnFuzzCarmenImport(const uint8_t *data, size_t size);
