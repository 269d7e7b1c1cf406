#pragma once
// The ground coordinator's core (SPEC §1, §3): finds robots by their reports, decodes
// every packet by the sending robot's layout, and runs the module commands with
// replies, retries and read-back. No widgets: the console and the tests drive it.
// Thread affinity: the thread that created it (the links deliver by queued signals).

#include "team/depth_cloud_assembler.h"
#include "links/link.h"
#include "protocol/laser_scan_assembler.h"
#include "protocol/payload_codec.h"
#include "protocol/protocol_layout.h"
#include "protocol/range_bearing_report.h"

#include <QHash>
#include <QList>
#include <QObject>
#include <QPointer>
#include <QTimer>

namespace cairn {

struct RobotInfo {
  uint8_t id = 0;
  QString name;  ///< from the team database (setRobotName); empty for a robot only heard
  QString linkName;
  ProtocolLayoutPtr layout;
  int firmwareVersion = -1;  ///< from the boot-up report; -1 until one arrived
  int robotClass = -1;
  quint32 moduleMask = 0;
  int bootCount = -1;
  qint64 lastSeenMs = 0;   ///< the last report's time (a replay's is the dataset's clock)
  qint64 lastHeardMs = 0;  ///< wall clock when it arrived: what "silent" is measured on
  bool silent = false;     ///< nothing heard for CoordinatorOptions::silentAfterMs (robotSilent); its next report clears it
  quint64 packets = 0;
  quint64 decodeErrors = 0;
};

/// A report decoded by its robot's layout; holds the layout so the field specs stay valid.
struct DecodedReport {
  uint8_t robot = 0;
  qint64 receivedAtMs = 0;
  Packet packet;
  ProtocolLayoutPtr layout;
  const PacketLayout *packetLayout = nullptr;
  DecodedPayload values;
};

/// The landmarks one RangeBearingData report saw (either layout, range_bearing_report.h).
struct RangeBearingSightings {
  uint8_t robot = 0;
  double receivedAt = 0;                                         ///< seconds, the report's arrival
  double deviceTime = std::numeric_limits<double>::quiet_NaN();  ///< robot clock [s] of the scan (layout version 2)
  /// When it was taken on the consumer's clock (SlamFeed: deviceTime through the robot's
  /// DeviceClock); NaN: unknown, placed as of its arrival.
  double takenAt = std::numeric_limits<double>::quiet_NaN();
  std::vector<RangeBearingReading> readings;  ///< empty: nothing in view
};

/// What a finished request reports.
struct RequestResult {
  quint64 id = 0;
  uint8_t robot = 0;
  uint8_t module = 0;
  bool ok = false;
  QString message;          ///< for people: what happened, what to do
  DecodedPayload settings;  ///< read-back settings (Get, Update, Default)
  QStringList mismatches;   ///< Update: fields the robot holds differently from what was sent
};

struct CoordinatorOptions {
  uint8_t consoleId = frame::kConsoleId;
  int replyTimeoutMs = 400;  ///< per attempt
  int attempts = 3;
  /// A robot heard nothing from this long [ms, arrival clock] is silent: robotSilent once,
  /// robotHeardAgain with its next report. 0: never.
  int silentAfterMs = 3000;
};

class Coordinator : public QObject {
  Q_OBJECT
 public:
  explicit Coordinator(ProtocolLayoutPtr defaultLayout, CoordinatorOptions options = {}, QObject *parent = nullptr);

  void addLink(Link *link);
  /// Registers or replaces the layout robot `robot` is decoded by, from its next packet on
  /// (a robot described in the wizard: no restart). Emits robotLayoutChanged.
  void setRobotLayout(uint8_t robot, ProtocolLayoutPtr layout);
  /// The name shown for the robot (kept for a robot not heard yet).
  void setRobotName(uint8_t robot, const QString &name);
  ProtocolLayoutPtr layoutOf(uint8_t robot) const;

  QList<RobotInfo> robots() const;
  std::optional<RobotInfo> robot(uint8_t id) const;

  /// Encodes and sends any command packet of the robot's layout. Returns an error
  /// message, empty when the packet went out.
  QString sendCommand(uint8_t robot, const QString &packetName, const FieldInputs &values);
  QString sendVelocity(uint8_t robot, double v, double w);

  /// Reports refused on a link before any robot was admitted for their source: not a
  /// well-formed report of the layout, or a source ID no robot can have.
  quint64 refusedReports(const QString &linkName) const;

  const LaserAssemblerStats &laserStats() const { return laser_.stats(); }
  /// Depth fragments and clouds: complete, dropped for a lost fragment, inconsistent.
  const DepthAssemblerStats &depthStats() const { return depth_.stats(); }

  // Asynchronous module commands; each ends with requestFinished(result).
  quint64 requestModuleSettings(uint8_t robot, uint8_t module);
  quint64 requestModuleData(uint8_t robot, uint8_t module);
  /// Sends new settings, waits for the Ack (when the robot sends one), reads them back.
  quint64 updateModuleSettings(uint8_t robot, uint8_t module, const FieldInputs &settings);
  quint64 restoreModuleDefaults(uint8_t robot, uint8_t module);

 signals:
  void robotDiscovered(uint8_t robot);
  void robotRebooted(uint8_t robot, int bootCount);
  /// Nothing heard from the robot for `silentMs` (≥ CoordinatorOptions::silentAfterMs): a
  /// stalled robot or a dead radio, whatever the link's state says.
  void robotSilent(uint8_t robot, qint64 silentMs);
  /// A silent robot was heard again.
  void robotHeardAgain(uint8_t robot);
  /// setRobotLayout() changed what the robot is decoded by: views holding its layout refresh.
  void robotLayoutChanged(uint8_t robot);
  void reportReceived(const cairn::DecodedReport &report);
  void laserScanReceived(const cairn::LaserScan &scan);
  /// A depth cloud with every fragment in (camera frame; docs/protocol.md "Depth clouds").
  void depthCloudReceived(const cairn::DepthCloud &cloud);
  /// A RangeBearingData report as sightings (also an empty one: nothing in view).
  void rangeBearingReceived(const cairn::RangeBearingSightings &sightings);
  void ackReceived(uint8_t robot, int command, int module, int status);
  void decodeFailed(uint8_t robot, const cairn::ReceivedPacket &packet, const QString &error);
  void requestFinished(const cairn::RequestResult &result);
  void linkStateChanged(const QString &linkName, cairn::LinkState state, const QString &reason);
  /// A command frame went out to a robot's link (also a retry), so logs show both directions.
  void commandSent(uint8_t robot, const cairn::Packet &packet);

 private:
  enum class Step { AwaitSettings, AwaitData, AwaitAck };
  struct Request {
    quint64 id = 0;
    uint8_t robot = 0;
    uint8_t module = 0;
    Step step = Step::AwaitSettings;
    uint8_t commandType = 0;  ///< packet type sent; an Ack names it
    QByteArray frame;         ///< resent on timeout
    int attemptsLeft = 0;
    qint64 deadlineMs = 0;
    bool readBackAfterAck = false;
    FieldInputs sent;    ///< Update: what was asked for
    QString ackOutcome;  ///< Update/Default: what the Ack said
  };

  void onPackets(Link *link, const QList<ReceivedPacket> &packets);
  void handleReport(Link *link, const ReceivedPacket &rp);
  /// Decodes by the robot's layout; returns why it cannot, empty when it did.
  QString decode(const ReceivedPacket &rp, DecodedReport &report) const;
  void onTick();
  quint64 startRequest(Request request, const QString &packetName, const FieldInputs &values);
  QString transmit(uint8_t robot, const QByteArray &frame);
  void announceSent(uint8_t robot, const QByteArray &frame);
  QByteArray encodeCommand(uint8_t robot, const QString &packetName, const FieldInputs &values, QString *error) const;
  void finish(Request &request, bool ok, const QString &message, DecodedPayload settings = {});
  void readBack(Request &request);
  void matchReply(const DecodedReport &report);

  ProtocolLayoutPtr defaultLayout_;
  CoordinatorOptions options_;
  QList<QPointer<Link>> links_;
  QHash<uint8_t, RobotInfo> robots_;
  QHash<uint8_t, ProtocolLayoutPtr> layouts_;
  QHash<uint8_t, QString> names_;
  QHash<uint8_t, QPointer<Link>> robotLinks_;  ///< where each robot was last heard
  QHash<QString, quint64> refused_;            ///< per link name: see refusedReports()
  QList<Request> requests_;
  quint64 nextRequestId_ = 1;
  QTimer tick_;
  qint64 lastTickMs_ = 0;  ///< when onTick last ran
  LaserScanAssembler laser_;
  DepthCloudAssembler depth_;
};

}  // namespace cairn

// The types defined here; Packet, LaserScan and DepthCloud are declared next to theirs.
Q_DECLARE_METATYPE(cairn::DecodedReport)
Q_DECLARE_METATYPE(cairn::RequestResult)
Q_DECLARE_METATYPE(cairn::RangeBearingSightings)
