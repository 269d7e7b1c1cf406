#pragma once
// Reads and writes protocol layout files (JSON, format in docs/protocol.md and
// resources/protocol/cairn-robot.json). Errors name the file, the place and the problem.

#include "protocol/protocol_layout.h"

#include <QByteArray>
#include <QString>

namespace cairn {

struct LayoutLoadResult {
  ProtocolLayoutPtr layout;  ///< null on failure
  QString error;             ///< "file: line 12, column 3: …" or "file: modules[2].settings[0].type: …"
  bool ok() const { return layout != nullptr; }
};

LayoutLoadResult parseLayout(const QByteArray &json, const QString &sourceName = QStringLiteral("layout"));
LayoutLoadResult loadLayoutFile(const QString &path);

/// The layout shipped with the Cairn firmware: a copy of resources/protocol/cairn-robot.json
/// compiled into the library, so the console works without its resource folder.
ProtocolLayoutPtr builtinRobotLayout();
/// The first firmware (1.2) whose reports follow layout version 2: acquisition times.
inline constexpr int kTimedFirmwareVersion = 0x0102;
/// The shipped layout a robot of this firmware version (BootUp's major * 256 + minor) sends
/// by: up to 1.1 cairn-robot-v1.json (no acquisition times), from 1.2 builtinRobotLayout().
ProtocolLayoutPtr builtinRobotLayoutForFirmware(int firmwareVersion);
/// Whether `layout` is one of the shipped Cairn firmware layouts (either version).
bool isBuiltinRobotLayout(const ProtocolLayoutPtr &layout);

/// Writes a layout in the same JSON format parseLayout() reads (modules stay modules).
QByteArray layoutToJson(const ProtocolLayout &layout);

}  // namespace cairn
