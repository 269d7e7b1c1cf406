#pragma once
// What the dataset importers (MRCLAM, CARMEN) share, written once: the all-or-nothing
// transaction, the session, the dataset's robots with their sensors and protocol layout,
// the rows in batches, the session's time span — and the raw packet log. Every robot
// report of a dataset is also encoded by its robot's layout (encodePayload + buildFrame,
// laser scans split into the layout's fragments) and stored in raw_packets, so that
// `replay:DB#SESSION@SPEED` plays an imported session through the framer → decoder →
// recorder path exactly like a recorded live one.
//
// The layouts are resources/protocol/mrclam-robot.json and carmen-robot.json: the packets
// these robots would send, in the Cairn numbering (dead_reckoning data at 0x32, laser data
// fragments at 0x3E as the firmware sends them, MRCLAM's camera as a range_bearing module
// 15 at 0x3F — the cairn-robot layout has no range-bearing packet and is mirrored by the
// firmware's tables, so it is not extended). Each layout is stored in protocol_layouts and
// set as its robots' layout; a replay consumer decodes by it (ReplayReader::robotLayouts).
// Reference data (ground truth, landmarks, CARMEN's corrected laser pose) is no robot
// report and gets no packet. Thread affinity: the thread of its connection.

#include "store/batch_inserter.h"
#include "store/catalog.h"
#include "store/import_summary.h"
#include "store/report_batch.h"
#include "store/store_connection.h"

#include "protocol/payload_codec.h"
#include "protocol/protocol_layout.h"

#include <QHash>
#include <QList>
#include <QPair>
#include <QString>

#include <functional>
#include <string_view>
#include <vector>

namespace cairn {

/// One of the dataset layouts shipped in resources/protocol ("mrclam-robot", "carmen-robot").
ProtocolLayoutPtr datasetLayout(const QString &name);

/// A robot of the dataset: its rows, its radio ID in the raw packets and its layout.
struct DatasetRobot {
  qint64 id = 0;
  int networkId = 0;
  ProtocolLayoutPtr layout;
  QHash<QString, qint64> sensors;  ///< sensor type → sensors.id
  quint16 nextScanId = 0;
  qint64 sensor(const QString &type) const { return sensors.value(type); }
};

/// The times of one stream of records (a MRCLAM file, CARMEN's FLASER lines), checked line
/// by line: a time that is not finite or not plausible (|t| ≥ kMaxPlausibleTimeS, after
/// the year 2286) is a bad line; with `ordered`, so is one more than kOutOfOrderToleranceS
/// before the previous, or more than kMaxGapS after it (one stray line such as "1.0"
/// among 2009 times would otherwise make a session of 39 years that replays as a stall).
class TimeOrder {
 public:
  static constexpr double kMaxPlausibleTimeS = 1e10;
  static constexpr double kOutOfOrderToleranceS = 2.0;
  static constexpr double kMaxGapS = 86400.0;

  explicit TimeOrder(bool ordered = true) : ordered_(ordered) {}
  /// An error message without the line's location (the caller adds FILE:LINE), or nothing.
  QString check(double timeS);

 private:
  bool ordered_;
  bool any_ = false;
  double last_ = 0;
};

class DatasetImport {
 public:
  /// Runs `body` and then finish() in one transaction; on the first error everything is
  /// rolled back and the summary holds only the message. `link` names the raw packets' link.
  static ImportSummary run(StoreConnection &connection, const QString &link, const std::function<QString(DatasetImport &)> &body);

  QString beginSession(const QString &name, const QString &source, const QString &notes = {});
  qint64 sessionId() const { return sessionId_; }
  /// Creates (or finds) the robot and its sensors, `sensors` as (type, name) pairs, and
  /// stores `layout` as the robot's protocol layout.
  QString addRobot(const RobotRecord &record, const ProtocolLayoutPtr &layout, const QList<QPair<QString, QString>> &sensors,
                   DatasetRobot *robot);

  /// Rows go here; count them with counted() and call flushIfFull() after each record.
  ReportBatch &batch() { return batch_; }
  void counted(const QString &table, qint64 rows = 1) { summary_->rows[table] += rows; }
  /// Widens the session's time span.
  void span(double timeS);
  ImportSummary &summary() { return *summary_; }

  /// Encodes report `packet` of the robot's layout and logs it as received at `timeS`.
  QString logReport(const DatasetRobot &robot, std::string_view packet, const FieldInputs &values, double timeS);
  /// A scan as the laser data fragments of the robot's layout (ranges in metres; no
  /// return, a NaN or a range beyond the wire's reach goes as 0 = no return).
  QString logLaserScan(DatasetRobot &robot, double timeS, double angleMinRad, double angleStepRad,
                       const std::vector<float> &ranges);
  QString flushIfFull();

 private:
  DatasetImport(StoreConnection &connection, ImportSummary *summary, QString link);
  QString finish();
  QString logPacket(const DatasetRobot &robot, const PacketLayout &layout, const FieldInputs &values, double timeS);

  StoreConnection &connection_;
  ImportSummary *summary_;
  const QString link_;
  Catalog catalog_;
  BatchInserter inserter_;
  ReportBatch batch_;
  qint64 sessionId_ = 0;
  QHash<QString, qint64> layoutIds_;  ///< layout name → protocol_layouts.id
  double first_, last_;
};

}  // namespace cairn
