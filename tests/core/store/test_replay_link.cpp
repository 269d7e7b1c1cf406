// Replay as a link (issue 3): a session recorded from a live UDP link into a real
// database is replayed through a second coordinator, which must decode the same reports
// in the same order with the same times; speed, pause and seek, damaged rows, and the
// errors of a missing database or session; no operator action recorded for a replayed
// robot. Runs on SQLite, and on PostgreSQL with CAIRN_TEST_STORE_ENGINE=postgres (the
// CTest fixture).

#include "core/store/test_database.h"
#include "support/report_builder.h"

#include "links/link.h"
#include "links/replay_link_worker.h"
#include "protocol/layout_loader.h"
#include "protocol/payload_codec.h"
#include "store/replay_reader.h"
#include "store/report_writer.h"
#include "store/schema.h"
#include "recording/session_recorder.h"
#include "team/coordinator.h"

#include <QElapsedTimer>
#include <QFile>
#include <QSignalSpy>
#include <QSqlError>
#include <QSqlQuery>
#include <QUdpSocket>
#include <QtTest>

using namespace cairn;

namespace {

struct Seen {
  uint8_t robot = 0;
  uint8_t type = 0;
  QByteArray payload;
  qint64 receivedAtMs = 0;
  qint64 wallMs = 0;  ///< when the test saw it, from the replay's start
  bool operator==(const Seen &o) const {
    return robot == o.robot && type == o.type && payload == o.payload && receivedAtMs == o.receivedAtMs;
  }
};

Seen seen(const DecodedReport &r, qint64 wallMs = 0) {
  return {
      r.robot, r.packet.type,
      QByteArray(reinterpret_cast<const char *>(r.packet.payload().data()), static_cast<qsizetype>(r.packet.payload().size())),
      r.receivedAtMs, wallMs};
}

using testing::reportPacket;

// The i-th packet of a synthetic session: two robots, odometry and compass.
Packet syntheticPacket(const ProtocolLayoutPtr &layout, int i) {
  const uint8_t robot = i % 2 ? 5 : 3;
  if (i % 3 == 2)
    return reportPacket(
        layout, robot, "CompassData",
        {{"heading", {double(i % 360)}}, {"mx", {1}}, {"my", {2}}, {"mz", {3}}, {"field", {50}}, {"accepted", {1}}});
  return reportPacket(layout, robot, "DeadReckoningData",
                      {{"time", {i * 0.02}},
                       {"x", {i * 0.01}},
                       {"y", {-0.5}},
                       {"theta", {0.1}},
                       {"v", {0.2}},
                       {"w", {-0.1}},
                       {"left_ticks", {double(i * 10)}},
                       {"right_ticks", {double(-i)}}});
}

QString replayDatabaseUri(const StoreSettings &s) {
  if (s.engine == StoreEngine::Sqlite) return s.sqlitePath;
  return QStringLiteral("postgresql://%1%2@%3:%4/%5")
      .arg(s.user, s.password.isEmpty() ? QString() : QStringLiteral(":") + s.password, s.host)
      .arg(s.port)
      .arg(s.database);
}

// Replays through its own coordinator and collects what it decodes.
struct Replay {
  explicit Replay(const QString &uri) {
    auto settings = LinkSettings::fromUri(uri, &error);
    if (!settings) return;
    link = std::make_unique<Link>(*settings);
    coordinator = std::make_unique<Coordinator>(builtinRobotLayout());
    coordinator->addLink(link.get());
    QObject::connect(coordinator.get(), &Coordinator::reportReceived, coordinator.get(),
                     [this](const DecodedReport &r) { reports.append(seen(r, clock.elapsed())); });
    QObject::connect(link.get(), &Link::stateChanged, link.get(), [this](LinkState s, const QString &why) {
      if (s == LinkState::Closed && why.startsWith(QLatin1String("end of session"))) {
        ended = true;
        endReason = why;
        endWallMs = clock.elapsed();
      }
      if (s == LinkState::Lost) lostReason = why;
    });
    clock.start();
    link->start();
  }
  QString error;
  std::unique_ptr<Link> link;
  std::unique_ptr<Coordinator> coordinator;
  QList<Seen> reports;
  QElapsedTimer clock;
  bool ended = false;
  QString endReason;
  QString lostReason;
  qint64 endWallMs = 0;
};

}  // namespace

class TestReplayLink : public test::DatabaseTest {
  Q_OBJECT
  ProtocolLayoutPtr layout_ = builtinRobotLayout();

  // Records `count` synthetic packets `stepMs` apart as a session; returns its ID.
  qint64 recordSynthetic(int count, qint64 stepMs, QList<Packet> *packets = nullptr, qint64 *t0Ms = nullptr) {
    ReportWriter writer(db_->settings());
    if (!writer.start().isEmpty()) return 0;
    SessionRecorder recorder(db_->settings(), &writer);
    if (!recorder.begin(QStringLiteral("synthetic")).isEmpty()) return 0;
    const qint64 start = 1700000000000;
    for (int i = 0; i < count; ++i) {
      const Packet p = syntheticPacket(layout_, i);
      recorder.recordPackets(QStringLiteral("synthetic"), {ReceivedPacket{p, start + i * stepMs}});
      if (packets) packets->append(p);
    }
    if (!writer.flush(20000)) return 0;
    recorder.end();
    if (t0Ms) *t0Ms = start;
    return recorder.sessionId();
  }

 private slots:
  void uriNamesDatabaseSessionAndSpeed() {
    QString error;
    auto s = LinkSettings::fromUri(QStringLiteral("replay:/tmp/run.db#3@4x"), &error);
    QVERIFY2(s, qPrintable(error));
    QVERIFY(s->kind == LinkKind::Replay);
    QCOMPARE(s->replayDatabase, QStringLiteral("/tmp/run.db"));
    QCOMPARE(s->replaySession, 3);
    QCOMPARE(s->replaySpeed, 4.0);
    QCOMPARE(LinkSettings::fromUri(s->uri())->uri(), s->uri());
    s = LinkSettings::fromUri(QStringLiteral("replay:run.db@max"));
    QVERIFY(s && s->replaySpeed == 0 && s->replaySession == 0 && s->replayDatabase == QStringLiteral("run.db"));
    s = LinkSettings::fromUri(QStringLiteral("replay:run.db"));
    QVERIFY(s && s->replaySpeed == 1.0);
    s = LinkSettings::fromUri(QStringLiteral("replay:postgresql://cairn@db.lan:5433/team#7@0.5"));
    QVERIFY(s && s->replayDatabase == QStringLiteral("postgresql://cairn@db.lan:5433/team") && s->replaySession == 7 &&
            s->replaySpeed == 0.5);
    s = LinkSettings::fromUri(QStringLiteral("replay:postgresql://cairn@db.lan/team"));
    QVERIFY(s && s->replayDatabase == QStringLiteral("postgresql://cairn@db.lan/team") && s->replaySpeed == 1.0);
    QVERIFY(!LinkSettings::fromUri(QStringLiteral("replay:run.db@fast"), &error));
    QVERIFY2(error.contains(QLatin1String("not a replay speed")), qPrintable(error));
    QVERIFY(!LinkSettings::fromUri(QStringLiteral("replay:run.db@-2"), &error));
    QVERIFY(!LinkSettings::fromUri(QStringLiteral("replay:run.db#x"), &error));
    QVERIFY2(error.contains(QLatin1String("not a session number")), qPrintable(error));
    QVERIFY(!LinkSettings::fromUri(QStringLiteral("replay:"), &error));
  }

  void wholeFrameCheck() {
    const std::vector<uint8_t> bytes = buildFrame(syntheticPacket(layout_, 0));
    const QByteArray frame(reinterpret_cast<const char *>(bytes.data()), static_cast<qsizetype>(bytes.size()));
    QVERIFY(ReplayLinkWorker::isWholeFrame(frame));
    QVERIFY(!ReplayLinkWorker::isWholeFrame(frame.left(frame.size() - 1)));
    QVERIFY(!ReplayLinkWorker::isWholeFrame(frame + '\0'));
    QByteArray bad = frame;
    bad[bad.size() - 1] = static_cast<char>(bad[bad.size() - 1] ^ 0x5a);
    QVERIFY(!ReplayLinkWorker::isWholeFrame(bad));
    QVERIFY(!ReplayLinkWorker::isWholeFrame(frame + frame));
    QVERIFY(!ReplayLinkWorker::isWholeFrame({}));
  }

  // Live: datagrams → UDP link → coordinator, recorded. Replay: the recording → replay
  // link → another coordinator. Both coordinators must decode the same reports.
  void liveUdpSessionReplaysToTheSameReports() {
    QUdpSocket probe;
    QVERIFY(probe.bind(QHostAddress::LocalHost, 0));
    const quint16 port = probe.localPort();
    probe.close();

    QList<Seen> live;
    qint64 sessionId = 0;
    const int count = 300;
    {
      ReportWriter writer(db_->settings());
      QCOMPARE(writer.start(), QString());
      SessionRecorder recorder(db_->settings(), &writer);
      QCOMPARE(recorder.begin(QStringLiteral("live udp")), QString());
      sessionId = recorder.sessionId();
      Link link(*LinkSettings::fromUri(QStringLiteral("udp:%1").arg(port)));
      Coordinator coordinator(layout_);
      coordinator.addLink(&link);
      recorder.attachLink(&link);
      recorder.attachCoordinator(&coordinator);
      connect(&coordinator, &Coordinator::reportReceived, this, [&](const DecodedReport &r) { live.append(seen(r)); });
      link.start();
      QTRY_VERIFY(link.state() == LinkState::Up);
      QUdpSocket robot;
      for (int i = 0; i < count; ++i) {
        const std::vector<uint8_t> f = buildFrame(syntheticPacket(layout_, i));
        robot.writeDatagram(reinterpret_cast<const char *>(f.data()), static_cast<qint64>(f.size()), QHostAddress::LocalHost,
                            port);
        if (i % 20 == 19) QTest::qWait(15);  // spread over time, and let no datagram be dropped
      }
      QTRY_COMPARE_WITH_TIMEOUT(live.size(), count, 10000);
      QVERIFY(writer.flush(20000));
      recorder.end();
    }
    {
      std::vector<RecordedSession> sessions;
      QCOMPARE(ReplayReader::listSessions(db_->settings(), &sessions), QString());
      QCOMPARE(sessions.size(), 1u);
      QCOMPARE(sessions[0].id, sessionId);
      QCOMPARE(sessions[0].packets, count);
      QVERIFY(sessions[0].durationS() > 0);
    }
    Replay replay(QStringLiteral("replay:%1#%2@max").arg(replayDatabaseUri(db_->settings())).arg(sessionId));
    QVERIFY2(replay.link, qPrintable(replay.error));
    QTRY_VERIFY_WITH_TIMEOUT(replay.ended, 20000);
    QTRY_COMPARE(replay.link->replayProgress().finished, true);
    QCOMPARE(replay.reports.size(), live.size());
    QVERIFY(replay.reports == live);  // robot, type, payload bytes and time, in order
    QCOMPARE(replay.link->replayProgress().packetsSent, quint64(count));
    QCOMPARE(replay.link->replayProgress().corruptRows, 0u);
    QCOMPARE(replay.coordinator->robots().size(), 2);
    // A console watching the replay records no operator action for its robots either: their
    // session is in the database already.
    ReportWriter writer(db_->settings());
    QCOMPARE(writer.start(), QString());
    SessionRecorder watcher(db_->settings(), &writer);
    QCOMPARE(watcher.begin(QStringLiteral("watching the replay")), QString());
    watcher.attachLink(replay.link.get());
    watcher.attachCoordinator(replay.coordinator.get());
    const int replayed = replay.coordinator->robots().first().id;
    QVERIFY(!watcher.recordsRobot(replayed));
    QVERIFY(!watcher.recordOperatorAction({replayed, 1700000000.0, QStringLiteral("ada"), QStringLiteral("Mode"),
                                           QStringLiteral("cancels the tour"), QStringLiteral("sent")}));
    QVERIFY(writer.flush());
    StoreConnection c(db_->settings());
    QCOMPARE(c.open(), QString());
    QCOMPARE(test::countRows(c, QStringLiteral("operator_actions")), 0);
    watcher.end();
  }

  // At N×, a packet recorded t after the first cannot arrive before t/N; and the whole
  // run ends well before the session's own length.
  void speedScalesTheOriginalTiming() {
    qint64 t0 = 0;
    const int count = 200;
    const qint64 stepMs = 20;  // a 4 s session
    const qint64 id = recordSynthetic(count, stepMs, nullptr, &t0);
    QVERIFY(id);
    const double speed = 8.0;
    Replay replay(QStringLiteral("replay:%1#%2@%3x").arg(replayDatabaseUri(db_->settings())).arg(id).arg(speed));
    QVERIFY2(replay.link, qPrintable(replay.error));
    QTRY_VERIFY_WITH_TIMEOUT(replay.ended, 20000);
    QCOMPARE(replay.reports.size(), count);
    // Wall times count from before the link started, so they bound the replay clock from above.
    for (const Seen &s : replay.reports) {
      const double dueMs = (s.receivedAtMs - t0) / speed;
      QVERIFY2(s.wallMs >= dueMs - 2, qPrintable(QStringLiteral("packet of %1 ms arrived at %2 ms, due at %3 ms")
                                                     .arg(s.receivedAtMs - t0)
                                                     .arg(s.wallMs)
                                                     .arg(dueMs)));
    }
    const qint64 spanMs = (count - 1) * stepMs;
    const qint64 took = replay.reports.back().wallMs;
    qInfo("replay of a %lld ms session at %gx took %lld ms (ideal %lld ms)", spanMs, speed, took, qint64(spanMs / speed));
    QVERIFY2(took < spanMs, "an 8x replay took as long as the session itself");
  }

  void pauseHoldsAndSeekJumps() {
    qint64 t0 = 0;
    const int count = 200;
    const qint64 stepMs = 20;
    const qint64 id = recordSynthetic(count, stepMs, nullptr, &t0);
    QVERIFY(id);
    Replay replay(QStringLiteral("replay:%1#%2@1").arg(replayDatabaseUri(db_->settings())).arg(id));
    QVERIFY2(replay.link, qPrintable(replay.error));
    QTRY_VERIFY_WITH_TIMEOUT(replay.reports.size() >= 5, 10000);
    replay.link->setReplayPaused(true);
    QTRY_VERIFY(replay.link->replayProgress().paused);
    QTest::qWait(100);  // batches already queued before the pause arrive
    const qsizetype held = replay.reports.size();
    QVERIFY(held < count);
    QTest::qWait(400);  // 20 packets' worth at 1×
    QCOMPARE(replay.reports.size(), held);
    QVERIFY(!replay.ended);
    // Seek to 3 s, as fast as possible from there: exactly the packets from 3 s on follow.
    replay.link->setReplaySpeed(0);
    replay.link->seekReplay(3.0);
    replay.link->setReplayPaused(false);
    QTRY_VERIFY_WITH_TIMEOUT(replay.ended, 10000);
    const QList<Seen> after = replay.reports.mid(held);
    const int from = int(3000 / stepMs);
    QCOMPARE(after.size(), count - from);
    QCOMPARE(after.front().receivedAtMs, t0 + from * stepMs);
    QCOMPARE(after.back().receivedAtMs, t0 + (count - 1) * stepMs);
    // Seeking back after the end brings the link up again.
    replay.ended = false;
    replay.link->seekReplay(3.5);
    QTRY_VERIFY_WITH_TIMEOUT(replay.ended, 10000);
    QCOMPARE(replay.reports.size(), held + (count - from) + (count - int(3500 / stepMs)));
  }

  void corruptRowsAreCountedAndSkipped() {
    QList<Packet> packets;
    const int count = 60;
    const qint64 id = recordSynthetic(count, 10, &packets);
    QVERIFY(id);
    int damaged = 0;
    {
      StoreConnection c(db_->settings());
      QCOMPARE(c.open(), QString());
      QSqlQuery rows(c.database());
      QVERIFY(rows.exec(QStringLiteral("SELECT id, frame FROM raw_packets ORDER BY time_s, id")));
      QList<QPair<qint64, QByteArray>> all;
      while (rows.next()) all.append({rows.value(0).toLongLong(), rows.value(1).toByteArray()});
      QCOMPARE(all.size(), count);
      auto update = [&](int index, const QByteArray &frame) {
        QSqlQuery u(c.database());
        u.prepare(QStringLiteral("UPDATE raw_packets SET frame = ? WHERE id = ?"));
        u.addBindValue(frame);
        u.addBindValue(all[index].first);
        QVERIFY2(u.exec(), qPrintable(u.lastError().text()));
        ++damaged;
      };
      QByteArray flipped = all[5].second;
      flipped[flipped.size() - 1] = static_cast<char>(flipped[flipped.size() - 1] ^ 0x01);
      update(5, flipped);                            // bad checksum
      update(17, all[17].second.left(4));            // truncated
      update(30, all[30].second + all[31].second);   // two frames in one row
      update(44, QByteArray("not a frame at all"));  // garbage
      if (!db_->isPostgres()) {
        // SQLite keeps whatever it is given: a row whose time is text.
        QSqlQuery u(c.database());
        QVERIFY(u.exec(QStringLiteral("UPDATE raw_packets SET time_s = 'yesterday' WHERE id = %1").arg(all[50].first)));
        ++damaged;
      }
    }
    Replay replay(QStringLiteral("replay:%1#%2@max").arg(replayDatabaseUri(db_->settings())).arg(id));
    QVERIFY2(replay.link, qPrintable(replay.error));
    QTRY_VERIFY_WITH_TIMEOUT(replay.ended, 10000);
    QTRY_COMPARE(replay.link->replayProgress().corruptRows, quint64(damaged));
    QCOMPARE(replay.reports.size(), count - damaged);
    QCOMPARE(replay.link->replayProgress().packetsSent, quint64(count - damaged));
    QVERIFY2(replay.endReason.contains(QStringLiteral("%1 corrupt rows skipped").arg(damaged)), qPrintable(replay.endReason));
    // The good rows arrive whole and in order.
    QList<int> kept;
    for (int i = 0; i < count; ++i)
      if (i != 5 && i != 17 && i != 30 && i != 44 && (db_->isPostgres() || i != 50)) kept.append(i);
    for (int k = 0; k < kept.size(); ++k) {
      const Packet &p = packets[kept[k]];
      QCOMPARE(replay.reports[k].robot, p.src);
      QCOMPARE(replay.reports[k].payload,
               QByteArray(reinterpret_cast<const char *>(p.payload().data()), static_cast<qsizetype>(p.payload().size())));
    }
  }

  // Issue 20: a row stamped 1.0 among 2023 times stalled a 4x replay after one packet, and
  // rows at ±1e300 made the session 1e300 s long. Absurd times are damaged rows now, and a
  // silence of years is skipped.
  void absurdAndStrayTimesNeitherStallNorStretchTheReplay() {
    const int count = 60;
    const qint64 id = recordSynthetic(count, 10);
    QVERIFY(id);
    {
      StoreConnection c(db_->settings());
      QCOMPARE(c.open(), QString());
      QSqlQuery rows(c.database());
      QVERIFY(rows.exec(QStringLiteral("SELECT id FROM raw_packets ORDER BY time_s, id")));
      QList<qint64> all;
      while (rows.next()) all.append(rows.value(0).toLongLong());
      QCOMPARE(all.size(), count);
      auto setTime = [&](int index, double t) {
        QSqlQuery u(c.database());
        u.prepare(QStringLiteral("UPDATE raw_packets SET time_s = ? WHERE id = ?"));
        u.addBindValue(t);
        u.addBindValue(all[index]);
        QVERIFY2(u.exec(), qPrintable(u.lastError().text()));
      };
      setTime(10, 1e300);
      setTime(20, -1e300);
      setTime(30, 1.0);  // 1970, a stray row: played first, then on to the others at once
    }
    std::vector<RecordedSession> sessions;
    QCOMPARE(ReplayReader::listSessions(db_->settings(), &sessions), QString());
    QCOMPARE(sessions.size(), std::size_t{1});
    QVERIFY2(sessions[0].lastS < 2e9 && sessions[0].firstS == 1.0, qPrintable(QString::number(sessions[0].lastS)));
    Replay replay(QStringLiteral("replay:%1#%2@4x").arg(replayDatabaseUri(db_->settings())).arg(id));
    QVERIFY2(replay.link, qPrintable(replay.error));
    QTRY_VERIFY_WITH_TIMEOUT(replay.ended, 10000);
    QCOMPARE(replay.link->replayProgress().corruptRows, quint64(2));
    QCOMPARE(replay.reports.size(), count - 2);
    QVERIFY2(replay.endWallMs < 5000, qPrintable(QString::number(replay.endWallMs)));
  }

  void missingDatabaseOrSessionLosesTheLinkWithTheReason() {
    {
      Replay replay(QStringLiteral("replay:%1/nothing-here.db").arg(QDir::tempPath()));
      QVERIFY2(replay.link, qPrintable(replay.error));
      QTRY_VERIFY(!replay.lostReason.isEmpty());
      QVERIFY(replay.link->state() == LinkState::Lost);
      QVERIFY2(replay.lostReason.contains(QLatin1String("no such database file")), qPrintable(replay.lostReason));
    }
    const qint64 id = recordSynthetic(5, 10);
    QVERIFY(id);
    {
      Replay replay(QStringLiteral("replay:%1#%2").arg(replayDatabaseUri(db_->settings())).arg(id + 40));
      QTRY_VERIFY(!replay.lostReason.isEmpty());
      QVERIFY2(replay.lostReason.contains(QStringLiteral("session %1 does not exist").arg(id + 40)),
               qPrintable(replay.lostReason));
      QVERIFY2(replay.lostReason.contains(QStringLiteral("sessions with raw packets: %1").arg(id)),
               qPrintable(replay.lostReason));
    }
    if (!db_->isPostgres()) {
      const QString junk = db_->folder() + QStringLiteral("/junk.db");
      QFile f(junk);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(QByteArray(4096, 'x'));
      f.close();
      Replay replay(QStringLiteral("replay:%1").arg(junk));
      QTRY_VERIFY(!replay.lostReason.isEmpty());
      QVERIFY2(replay.lostReason.contains(QLatin1String("not an SQLite database")), qPrintable(replay.lostReason));
    }
  }
};

QTEST_GUILESS_MAIN(TestReplayLink)
#include "test_replay_link.moc"
