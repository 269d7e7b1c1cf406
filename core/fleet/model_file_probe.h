#pragma once
// Checks a robot's 3D model file (OBJ, STL, PLY) before it is stored: the whole file is
// read and counted (OBJ, STL, ASCII PLY) or its header checked against its size (binary
// PLY), so a broken or truncated model is refused with the line or byte that is wrong
// instead of showing up later as an empty map view. No rendering: core/ has no VTK.

#include <QString>

namespace cairn {

struct ModelProbe {
  QString format;  ///< "OBJ", "STL (binary)", "STL (ASCII)", "PLY (ascii)", …
  qint64 vertices = 0;
  qint64 faces = 0;
  QString error;  ///< empty when the model is usable
  bool ok() const { return error.isEmpty(); }
  /// "OBJ: 652 vertices, 1200 faces" or the error.
  QString summary() const;
};

ModelProbe probeModelFile(const QString &path);

}  // namespace cairn
