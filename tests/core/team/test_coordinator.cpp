// Coordinator against a scripted robot on a pseudo-terminal: discovery, decoding by
// layout, decode failures, request retries and time-outs, read-back mismatches.
#include "support/team_harness.h"
#include "protocol/layout_loader.h"
#include "team/coordinator.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSignalSpy>
#include <QtTest>

#include <cmath>

using namespace cairn;

class TestCoordinator : public QObject {
  Q_OBJECT
  ProtocolLayoutPtr layout_ = builtinRobotLayout();
  std::unique_ptr<cairn::testing::ScriptedTeam> team_;
  cairn::testing::FakeRobotPty *pty_ = nullptr;
  Link *link_ = nullptr;
  Coordinator *coordinator_ = nullptr;

  std::vector<uint8_t> report(uint8_t src, const char *name, const FieldInputs &values, uint8_t dst = 254) {
    const auto *pl = layout_->findByName(name);
    Q_ASSERT(pl);
    const auto enc = encodePayload(*pl, values);
    Q_ASSERT_X(enc.ok(), name, enc.error.c_str());
    return buildFrame(PacketKind::Report, dst, src, pl->type, enc.bytes);
  }
  FieldInputs compassSettings(double interval) {
    return {{"enable", {1}},           {"scan_interval", {5}}, {"auto_report", {1}}, {"report_interval", {interval}},
            {"field_threshold", {20}}, {"declination", {2.5}}};
  }
  RequestResult await(quint64 id) {
    QSignalSpy spy(coordinator_, &Coordinator::requestFinished);
    for (int i = 0; i < 100; ++i) {
      for (const auto &a : spy)
        if (a.at(0).value<RequestResult>().id == id) return a.at(0).value<RequestResult>();
      spy.wait(50);
    }
    return {};
  }

 private slots:
  void init() {
    CoordinatorOptions o;
    o.replyTimeoutMs = 150;
    team_ = std::make_unique<cairn::testing::ScriptedTeam>();
    QCOMPARE(team_->start(layout_, o), QString());
    pty_ = &team_->pty;
    link_ = team_->link.get();
    coordinator_ = team_->coordinator.get();
  }
  void cleanup() { team_.reset(); }

  void discoversRobotsAndDecodesTheirReports() {
    QSignalSpy discovered(coordinator_, &Coordinator::robotDiscovered);
    QSignalSpy reports(coordinator_, &Coordinator::reportReceived);
    pty_->write(report(3, "BootUp",
                       {{"firmware_version", {0x0102}},
                        {"robot_class", {0}},
                        {"module_mask", {0x7FFE}},
                        {"tick_ms", {20}},
                        {"boot_count", {9}}}));
    pty_->write(
        report(4, "CompassData", {{"heading", {90}}, {"mx", {1}}, {"my", {2}}, {"mz", {3}}, {"field", {45}}, {"accepted", {1}}}));
    QTRY_COMPARE(reports.count(), 2);
    QCOMPARE(discovered.count(), 2);
    const auto r3 = coordinator_->robot(3);
    QVERIFY(r3);
    QCOMPARE(r3->firmwareVersion, 0x0102);
    QCOMPARE(r3->bootCount, 9);
    QCOMPARE(coordinator_->robot(4)->bootCount, -1);  // heard, but no boot-up yet
    const auto compass = reports.at(1).at(0).value<DecodedReport>();
    QCOMPARE(compass.packetLayout->name, std::string("CompassData"));
    QCOMPARE(compass.values.value("heading"), 90.0);
    QCOMPARE(coordinator_->robots().size(), 2);
  }

  // Depth fragments (docs/protocol.md "Depth clouds"): a whole cloud comes out in order;
  // a cloud missing a fragment is dropped and counted when the next one starts; a
  // duplicate is ignored; none of it reaches the laser reassembler.
  void depthCloudsAreReassembledAndALostFragmentDropsThem() {
    QSignalSpy clouds(coordinator_, &Coordinator::depthCloudReceived);
    QSignalSpy scans(coordinator_, &Coordinator::laserScanReceived);
    auto fragment = [&](int cloudId, int index, int count, int first, int n) {
      FieldInputs v{{"time", {7.5}},
                    {"cloud_id", {double(cloudId)}},
                    {"fragment", {double(index)}},
                    {"fragment_count", {double(count)}},
                    {"first_index", {double(first)}},
                    {"point.x", {}},
                    {"point.y", {}},
                    {"point.z", {}}};
      for (int k = 0; k < n; ++k) {
        v["point.x"].push_back(2.0);
        v["point.y"].push_back((first + k) * 0.001);  // the point's index, in mm
        v["point.z"].push_back(-0.3 + 0.002 * k);
      }
      pty_->write(report(6, "DepthCameraData", v));
    };
    fragment(1, 0, 3, 0, 40);
    fragment(1, 2, 3, 80, 10);  // out of order is fine
    fragment(1, 2, 3, 80, 10);  // a duplicate
    fragment(1, 1, 3, 40, 40);
    QTRY_COMPARE(clouds.count(), 1);
    const auto cloud = clouds.at(0).at(0).value<DepthCloud>();
    QCOMPARE(int(cloud.robot), 6);
    QCOMPARE(int(cloud.cloudId), 1);
    QCOMPARE(int(cloud.pointCount()), 90);
    QCOMPARE(cloud.deviceTime, 7.5);
    for (std::size_t i = 0; i < cloud.pointCount(); ++i) QCOMPARE(qRound(cloud.xyz[3 * i + 1] * 1000), int(i));
    QCOMPARE(cloud.xyz[0], 2.0f);

    fragment(2, 0, 3, 0, 40);  // fragment 1 of cloud 2 is lost
    fragment(2, 2, 3, 80, 10);
    fragment(3, 0, 2, 0, 40);
    fragment(3, 1, 2, 40, 5);
    QTRY_COMPARE(clouds.count(), 2);
    QCOMPARE(int(clouds.at(1).at(0).value<DepthCloud>().cloudId), 3);
    QCOMPARE(int(clouds.at(1).at(0).value<DepthCloud>().pointCount()), 45);
    const DepthAssemblerStats &s = coordinator_->depthStats();
    QCOMPARE(s.fragments, uint64_t(8));
    QCOMPARE(s.duplicates, uint64_t(1));
    QCOMPARE(s.cloudsComplete, uint64_t(2));
    QCOMPARE(s.cloudsDropped, uint64_t(1));
    QCOMPARE(s.cloudsInconsistent, uint64_t(0));
    // A cloud left incomplete is dropped after the timeout, never delivered.
    fragment(4, 0, 2, 0, 40);
    QTRY_VERIFY_WITH_TIMEOUT(coordinator_->depthStats().cloudsDropped == 2, 4000);
    QCOMPARE(clouds.count(), 2);
    QCOMPARE(scans.count(), 0);
    QCOMPARE(coordinator_->laserStats().fragments, uint64_t(0));
  }

  // Layout versions (issue 16): a robot that boots with firmware 1.1 is decoded by the
  // shipped version-1 layout (its laser fragments have no time); one of 1.2 by the current
  // one, and its scans carry the time they were taken.
  void eachFirmwareIsDecodedByItsLayoutVersion() {
    const ProtocolLayoutPtr v1 = builtinRobotLayoutForFirmware(0x0101);
    QVERIFY(v1 && v1 != layout_);
    QCOMPARE(v1->version, 1);
    QCOMPARE(layout_->version, 2);
    QCOMPARE(builtinRobotLayoutForFirmware(kTimedFirmwareVersion), layout_);
    QSignalSpy scans(coordinator_, &Coordinator::laserScanReceived);
    QSignalSpy changed(coordinator_, &Coordinator::robotLayoutChanged);
    QSignalSpy failed(coordinator_, &Coordinator::decodeFailed);
    FieldInputs boot{{"robot_class", {0}}, {"module_mask", {0x7FFE}}, {"tick_ms", {20}}, {"boot_count", {1}}};
    boot["firmware_version"] = {0x0101};
    pty_->write(report(5, "BootUp", boot));
    boot["firmware_version"] = {double(kTimedFirmwareVersion)};
    pty_->write(report(6, "BootUp", boot));
    FieldInputs scan{{"scan_id", {4}},     {"fragment", {0}},   {"fragment_count", {1}},   {"first_index", {0}},
                     {"angle_min", {-90}}, {"angle_step", {1}}, {"range", {1.0, 2.0, 3.0}}};
    const auto *oldLaser = v1->findByName("LaserData");
    QVERIFY(oldLaser && !oldLaser->fields.empty() && oldLaser->fields.front().name == "scan_id");
    const auto oldBytes = encodePayload(*oldLaser, scan);
    QVERIFY2(oldBytes.ok(), oldBytes.error.c_str());
    pty_->write(buildFrame(PacketKind::Report, 254, 5, oldLaser->type, oldBytes.bytes));
    scan["time"] = {12.34};
    pty_->write(report(6, "LaserData", scan));
    QTRY_COMPARE(scans.count(), 2);
    QCOMPARE(failed.count(), 0);
    QCOMPARE(changed.count(), 1);  // robot 5 left the default
    QCOMPARE(coordinator_->robot(5)->layout, v1);
    QCOMPARE(coordinator_->robot(6)->layout, layout_);
    const auto old = scans.at(0).at(0).value<LaserScan>();
    const auto timed = scans.at(1).at(0).value<LaserScan>();
    QCOMPARE(int(old.robot), 5);
    QCOMPARE(old.ranges.size(), std::size_t(3));
    QCOMPARE(old.ranges[2], 3.0);
    QVERIFY(std::isnan(old.deviceTime));
    QCOMPARE(int(timed.robot), 6);
    QCOMPARE(timed.ranges.size(), std::size_t(3));
    QCOMPARE(timed.deviceTime, 12.34);
  }

  void aBootUpFromAKnownRobotIsARestart() {
    QSignalSpy rebooted(coordinator_, &Coordinator::robotRebooted);
    const FieldInputs boot{
        {"firmware_version", {1}}, {"robot_class", {0}}, {"module_mask", {2}}, {"tick_ms", {20}}, {"boot_count", {1}}};
    pty_->write(report(5, "BootUp", boot));
    QTRY_VERIFY(coordinator_->robot(5).has_value());
    FieldInputs again = boot;
    again["boot_count"] = {2};
    pty_->write(report(5, "BootUp", again));
    QTRY_COMPARE(rebooted.count(), 1);
    QCOMPARE(rebooted.at(0).at(1).toInt(), 2);
    // The same boot heard again is no restart: the console must not query the sender anew.
    pty_->write(report(5, "BootUp", again));
    pty_->write(report(5, "Ack", {{"command", {0}}, {"module", {0}}, {"status", {0}}}));
    QTRY_COMPARE(coordinator_->robot(5)->packets, quint64{4});
    QCOMPARE(rebooted.count(), 1);
  }

  void undecodablePacketsAreReportedNotDropped() {
    QSignalSpy failed(coordinator_, &Coordinator::decodeFailed);
    pty_->write(report(6, "Ack", {{"command", {0}}, {"module", {0}}, {"status", {0}}}));
    QTRY_VERIFY(coordinator_->robot(6).has_value());
    pty_->write(buildFrame(PacketKind::Report, 254, 6, 0xEE, std::vector<uint8_t>{1, 2}));
    pty_->write(buildFrame(PacketKind::Report, 254, 6, layout_->findByName("CompassData")->type, std::vector<uint8_t>{1, 2}));
    QTRY_COMPARE(failed.count(), 2);
    QVERIFY(failed.at(0).at(2).toString().contains("not in robot 6's layout"));
    QVERIFY(failed.at(1).at(2).toString().contains("ends inside field"));
    QCOMPARE(coordinator_->robot(6)->decodeErrors, quint64{2});
  }

  // Issue 20, item 11: frames that pass the 8-bit checksum by chance, or a spoofer's, made
  // phantom robots (one with the console's own ID). A robot is admitted by a well-formed
  // report of its layout; what comes before is counted against the link.
  void noiseAdmitsNoRobot() {
    QSignalSpy failed(coordinator_, &Coordinator::decodeFailed);
    const QString linkName = link_->settings().name;
    const quint64 before = coordinator_->refusedReports(linkName);
    pty_->write(buildFrame(PacketKind::Report, 254, 40, 0xEE, std::vector<uint8_t>{1, 2}));  // unknown type
    pty_->write(buildFrame(PacketKind::Report, 254, 41, layout_->findByName("CompassData")->type,
                           std::vector<uint8_t>{1, 2}));                                    // known type, malformed
    pty_->write(report(254, "Ack", {{"command", {0}}, {"module", {0}}, {"status", {0}}}));  // the console's own ID
    pty_->write(report(0, "Ack", {{"command", {0}}, {"module", {0}}, {"status", {0}}}));    // broadcast
    QTRY_COMPARE(failed.count(), 4);
    QCOMPARE(coordinator_->refusedReports(linkName), before + 4);
    for (uint8_t id : {uint8_t{40}, uint8_t{41}, uint8_t{254}, uint8_t{0}}) QVERIFY(!coordinator_->robot(id).has_value());
    QVERIFY(failed.at(2).at(2).toString().contains("no robot has it"));
    pty_->write(report(40, "Ack", {{"command", {0}}, {"module", {0}}, {"status", {0}}}));  // a real report admits it
    QTRY_VERIFY(coordinator_->robot(40).has_value());
    QCOMPARE(coordinator_->robot(40)->decodeErrors, quint64{0});
  }

  // Issue 20, fault injection: a robot that speaks an older version of the layout. Before
  // module ids went up to 31, BootUp's module_mask was a u16: the old robot's BootUp is two
  // bytes short. Not known, it admits no robot and is counted against the link with a
  // message that names the packet, the layout and its version; its layout given, the same
  // bytes decode and the robot is admitted.
  void aRobotOfAnOlderLayoutIsCountedNotInventedAndDecodedOnceItsLayoutIsKnown() {
    QJsonObject root = QJsonDocument::fromJson(layoutToJson(*layout_)).object();
    root["layout"] = QStringLiteral("cairn-robot-2025");
    root["version"] = 0;
    QJsonArray packets = root["packets"].toArray();
    for (qsizetype i = 0; i < packets.size(); ++i) {
      QJsonObject p = packets[i].toObject();
      if (p["name"].toString() != QLatin1String("BootUp")) continue;
      QJsonArray fields = p["fields"].toArray();
      for (qsizetype k = 0; k < fields.size(); ++k)
        if (QJsonObject f = fields[k].toObject(); f["name"].toString() == QLatin1String("module_mask")) {
          f["type"] = QStringLiteral("u16");
          fields[k] = f;
        }
      p["fields"] = fields;
      packets[i] = p;
    }
    root["packets"] = packets;
    const LayoutLoadResult old = parseLayout(QJsonDocument(root).toJson(), QStringLiteral("old layout"));
    QVERIFY2(old.ok(), qPrintable(old.error));
    const PacketLayout *oldBoot = old.layout->findByName("BootUp");
    const auto encoded = encodePayload(*oldBoot, {{"firmware_version", {0x0009}},
                                                  {"robot_class", {0}},
                                                  {"module_mask", {0x0FFE}},
                                                  {"tick_ms", {20}},
                                                  {"boot_count", {3}}});
    QVERIFY2(encoded.ok(), encoded.error.c_str());
    QCOMPARE(encoded.bytes.size(), std::size_t{8});
    const auto frame = buildFrame(PacketKind::Report, 254, 12, oldBoot->type, encoded.bytes);

    QSignalSpy failed(coordinator_, &Coordinator::decodeFailed);
    QSignalSpy discovered(coordinator_, &Coordinator::robotDiscovered);
    const QString linkName = link_->settings().name;
    const quint64 before = coordinator_->refusedReports(linkName);
    pty_->write(frame);
    QTRY_COMPARE(failed.count(), 1);
    const QString message = failed.at(0).at(2).toString();
    qInfo("%s", qPrintable(message));
    QVERIFY2(message.contains(QLatin1String("BootUp")) &&
                 message.contains(QStringLiteral("layout 'cairn-robot' version %1").arg(layout_->version)) &&
                 message.contains(QLatin1String("8 bytes")) && message.contains(QLatin1String("not admitted")),
             qPrintable(message));
    QCOMPARE(coordinator_->refusedReports(linkName), before + 1);
    QVERIFY(!coordinator_->robot(12).has_value());
    QCOMPARE(discovered.count(), 0);

    coordinator_->setRobotLayout(12, old.layout);
    pty_->write(frame);
    QTRY_VERIFY(coordinator_->robot(12).has_value());
    const RobotInfo r = *coordinator_->robot(12);
    QCOMPARE(r.bootCount, 3);
    QCOMPARE(r.moduleMask, quint32{0x0FFE});
    QCOMPARE(r.decodeErrors, quint64{0});
    QCOMPARE(QString::fromStdString(r.layout->name), QStringLiteral("cairn-robot-2025"));
    QCOMPARE(coordinator_->refusedReports(linkName), before + 1);
  }

  void aSilentRobotTimesOutAfterItsAttempts() {
    pty_->write(report(8, "Ack", {{"command", {0}}, {"module", {0}}, {"status", {0}}}));
    QTRY_VERIFY(coordinator_->robot(8).has_value());
    const auto id = coordinator_->requestModuleSettings(8, 6);
    const auto r = await(id);
    QVERIFY(!r.ok);
    QVERIFY2(r.message.contains("did not answer") && r.message.contains("compass"), qPrintable(r.message));
    int gets = 0;
    pty_->pollCommands();
    for (const auto &p : pty_->commands()) gets += p.type == packet_type::kGetModuleSettings && p.dst == 8;
    QCOMPARE(gets, 3);
  }

  void anUpdateIsReadBackAndMismatchesListed() {
    pty_->write(report(9, "Ack", {{"command", {0}}, {"module", {0}}, {"status", {0}}}));
    QTRY_VERIFY(coordinator_->robot(9).has_value());
    const auto id = coordinator_->updateModuleSettings(9, 6, compassSettings(10));
    // The scripted robot acknowledges, then reports it kept interval 50.
    QTRY_COMPARE(pty_->pollCommands(), std::size_t{1});
    QCOMPARE(pty_->commands()[0].type, uint8_t{0x76});
    pty_->write(report(9, "Ack", {{"command", {0x76}}, {"module", {6}}, {"status", {0}}}));
    QTRY_COMPARE(pty_->pollCommands(), std::size_t{2});  // the read-back request
    QCOMPARE(pty_->commands()[1].type, packet_type::kGetModuleSettings);
    pty_->write(report(9, "CompassSettings", compassSettings(50)));
    const auto r = await(id);
    QVERIFY(!r.ok);
    QCOMPARE(r.mismatches.size(), 1);
    QVERIFY2(r.mismatches[0].contains("report_interval: sent 10, robot holds 50"), qPrintable(r.mismatches[0]));
  }

  void unknownCommandsAreErrorsNotPackets() {
    QVERIFY(coordinator_->sendCommand(3, "Teleport", {}).contains("has no command 'Teleport'"));
    QVERIFY(coordinator_->sendVelocity(3, 99.0, 0).contains("does not fit"));
  }
};

QTEST_GUILESS_MAIN(TestCoordinator)
#include "test_coordinator.moc"
