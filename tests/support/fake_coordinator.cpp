#include "support/fake_coordinator.h"

#include "globalmap/map_transform.h"
#include "runtime/map_snapshot_format.h"
#include "slam/pose_composition.h"

#include <QElapsedTimer>
#include <QFile>
#include <QTest>

namespace cairn::testing {

using namespace cairn::center;

slam::SlamSnapshot buildingLocalMap(const QString &name, const Eigen::Vector3d &frame) {
  QFile f(QStringLiteral(CAIRN_TESTS_DIR "/core/center/data/local-map-%1.json").arg(name));
  if (!f.open(QIODevice::ReadOnly)) qFatal("cannot read %s", qPrintable(f.fileName()));
  QString error;
  const auto world = runtime::map_snapshot::featuresOf(QString::fromUtf8(f.readAll()), &error);
  if (!world) qFatal("%s: %s", qPrintable(f.fileName()), qPrintable(error));
  return globalmap::transformSnapshot(*world, slam::invertPose(frame));
}

maps::OccupancyGrid halfSeenRoom() {
  maps::OccupancyGrid room(60, 40, 0.1, 0.1, {-1.0, -2.0});
  for (int r = 0; r < room.rows(); ++r)
    for (int c = 0; c < room.cols(); ++c) {
      if (room.cellCentre({c, r}).x > 3.0) continue;
      room.set(c, r, c == 0 || r == 0 || r == room.rows() - 1 ? maps::CellState::Occupied : maps::CellState::Free);
    }
  return room;
}

bool waitFor(const std::function<bool()> &done, int ms) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < ms) QTest::qWait(20);
  return done();
}

DeploymentKey testKey(uint8_t seed) {
  DeploymentKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = uint8_t(seed + 7 * i);
  return k;
}

FakeCoordinator::FakeCoordinator(int id_, uint32_t epoch_, quint16 centerPort, const DeploymentKey &key)
    : id(id_), epoch(epoch_) {
  center = {QHostAddress::LocalHost, centerPort};
  ChannelOptions o;
  o.key = key;
  o.ownId = uint8_t(id);
  o.bootEpoch = epoch;
  o.peers = {kCenterId};
  o.session = epoch;
  socket = std::make_unique<MessageSocket>(o);
  socket->setHandler([this](const ReceivedMessage &m) {
    received.push_back(m.message);
    if (const auto *ack = std::get_if<HelloAck>(&m.message)) {
      if (ack->coordinatorEpoch == epoch) session = ack->sessionNonce;
    } else if (const auto *mapAck = std::get_if<MapAck>(&m.message)) {
      sender.onAck(*mapAck);
    } else if (const auto *gridAck = std::get_if<GridAck>(&m.message)) {
      gridSender.onAck(*gridAck);
    } else if (std::holds_alternative<RequestFullMap>(m.message)) {
      sender.onFullMapRequested();
    } else if (const auto *w = std::get_if<Waypoints>(&m.message); w && ackCommands) {
      send(CommandAck{w->commandId, CommandStatus::Accepted});
    } else if (const auto *s = std::get_if<Stop>(&m.message); s && ackCommands) {
      send(CommandAck{s->commandId, CommandStatus::Accepted});
    }
  });
  if (!socket->bind(0).isEmpty()) qFatal("cannot bind");
}

void FakeCoordinator::send(const CenterMessage &m) {
  QVERIFY(socket->send(m, kCenterId, center, session).isEmpty());
  socket->flush();
}

void FakeCoordinator::hello(const std::vector<int> &robots) {
  Hello h;
  h.coordinatorId = uint8_t(id);
  h.bootEpoch = epoch;
  for (int r : robots) h.robots.push_back({uint8_t(r), RobotClass::Ground});
  send(h);
}

bool FakeCoordinator::join(const std::vector<int> &robots) {
  hello(robots);
  return waitFor([this] { return session != 0; });
}

void FakeCoordinator::sendPose(int robot, const Eigen::Vector3d &pose) {
  RobotPoses p;
  p.robots.push_back({uint8_t(robot), pose, {1e-4f, 0, 0, 1e-4f, 0, 1e-5f}});
  send(p);
}

bool FakeCoordinator::sendMap(const slam::SlamSnapshot &map) {
  sender.setMap(map);
  QElapsedTimer t;
  t.start();
  while (!sender.idle() && t.elapsed() < 8000) {
    for (const auto &f : sender.packetsToSend(t.elapsed() / 1000.0))
      if (!socket->send(f, kCenterId, center, session).isEmpty()) return false;
    socket->flush();
    QTest::qWait(20);
  }
  return sender.idle();
}

bool FakeCoordinator::sendGrid(const maps::OccupancyGrid &grid) {
  QElapsedTimer t;
  t.start();
  gridSender.setGrid(grid, Eigen::Vector3d::Zero(), 0.0);
  while (gridSender.pendingTiles() > 0 && t.elapsed() < 8000) {
    for (const auto &tile : gridSender.packetsToSend(t.elapsed() / 1000.0))
      if (!socket->send(tile, kCenterId, center, session).isEmpty()) return false;
    socket->flush();
    QTest::qWait(20);
  }
  return gridSender.pendingTiles() == 0;
}

}  // namespace cairn::testing
