#pragma once
// Shared helpers for the map tests: temporary folders and the golden-data path.

#include <QString>
#include <QTemporaryDir>

#include <string>

namespace cairn::maps::testing {

inline std::string dataPath(const char *name) { return std::string(CAIRN_TESTS_DIR) + "/core/maps/data/" + name; }

inline std::string tempPath(const QTemporaryDir &dir, const char *name) {
  return dir.filePath(QString::fromUtf8(name)).toStdString();
}

}  // namespace cairn::maps::testing
