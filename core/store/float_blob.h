#pragma once
// Arrays in report rows (laser ranges, echo times, point clouds, covariances) are stored
// as blobs of little-endian IEEE-754 float32, 4 bytes per value, no header: 361 ranges
// are 1444 bytes, the same bytes in SQLite and PostgreSQL. NaN marks a missing value.

#include <QByteArray>
#include <QString>

#include <vector>

namespace cairn {

QByteArray encodeFloatBlob(const std::vector<float> &values);
/// Fails (returns false) when the blob's size is not a multiple of 4.
bool decodeFloatBlob(const QByteArray &blob, std::vector<float> *values);
/// The documented text form used by CSV export: values separated by spaces, "nan" for NaN.
QString floatBlobToText(const QByteArray &blob);

}  // namespace cairn
