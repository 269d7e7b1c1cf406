#pragma once
// A link to a USARSim (or `cairn sim --gamebots`) server: one TCP connection per robot,
// as USARSim has it. On connect each robot is spawned with INIT; Cairn's Velocity
// commands become DRIVE {Left}{Right} wheel spins; SEN and STA messages become the very
// report frames the Cairn firmware sends (built from the robot layout with core/protocol's
// codec and frame builder), so the coordinator cannot tell a USARSim robot from a real one:
//   SEN Odometry (+ Encoder ticks) → dead_reckoning data, SEN RangeScanner → laser
//   fragments, SEN Sonar → ultrasonic echo times (343 m/s), SEN Touch → bumpers,
//   SEN GPS → gps, SEN IR → infrared (0 = no return), SEN INS → compass (its heading) and
//   imu (rates and path accelerations by differencing), STA → battery (its remaining
//   seconds as charge), SEN RFIDTag → range_bearing (tag ID as barcode and subject, range
//   and bearing from its robot-frame Location), and a BootUp report per robot when it is
//   spawned.
// Any connection lost (or INIT refused) fails the whole link: it is reported Lost with
// the reason and reopened with back-off; the server stops a robot whose connection drops.

#include "links/link_worker.h"

#include "protocol/payload_codec.h"
#include "protocol/protocol_layout.h"
#include "gamebots/message.h"

#include <QTimer>

#include <memory>
#include <vector>

class QTcpSocket;

namespace cairn {

class UsarsimLinkWorker final : public LinkWorker {
  Q_OBJECT
 public:
  explicit UsarsimLinkWorker(LinkSettings settings);
  ~UsarsimLinkWorker() override;

 protected:
  void openTransport() override;
  void closeTransport() override;
  qint64 writeTransport(const QByteArray &bytes) override;

 private:
  struct Robot;
  void connected(Robot *robot);
  void received(Robot *robot);
  void handle(Robot *robot, const gamebots::Message &message);
  // One per SEN type: the message's readings → the firmware's report of that sensor.
  void onEncoder(Robot *robot, const gamebots::Message &message, double time);
  void onOdometry(Robot *robot, const gamebots::Message &message, double time);
  void onRangeScanner(Robot *robot, const gamebots::Message &message, double time);
  void onSonar(Robot *robot, const gamebots::Message &message, double time);
  void onInfrared(Robot *robot, const gamebots::Message &message, double time);
  void onIns(Robot *robot, const gamebots::Message &message, double time);
  void onRfidTag(Robot *robot, const gamebots::Message &message, double time);
  void onTouch(Robot *robot, const gamebots::Message &message, double time);
  void onGps(Robot *robot, const gamebots::Message &message, double time);
  void drive(Robot *robot, double v, double w);
  void report(Robot *robot, uint8_t type, const FieldInputs &values);
  void lost(const QString &why);

  std::vector<std::unique_ptr<Robot>> robots_;
  ProtocolLayoutPtr layout_;
  PacketFramer commandFramer_;  ///< the console's command frames going out
  int connectedCount_ = 0;
  quint16 bootCount_ = 0;
};

}  // namespace cairn
