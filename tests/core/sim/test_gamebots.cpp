// The Gamebots protocol (SPEC §10, thesis App. D): the message parser and formatter, and
// the built-in server driven by a raw TCP client as USARSim's would be — INIT spawns a
// robot, DRIVE moves it, STA and SEN arrive field by field, bad input gets an ERR line
// and leaves the connection up, a dropped connection stops the robot.
#include <QtTest>

#include <QTcpSocket>

#include <cmath>

#include "gamebots/message.h"
#include "gamebots/server.h"

using namespace cairn;
using namespace cairn::gamebots;

namespace {

sim::World officeWorld() {
  auto loaded = sim::World::load(CAIRN_SOURCE_DIR "/resources/maps/office.xml");
  if (!loaded) qFatal("%s", loaded.error().c_str());
  return std::move(loaded).value();
}

// A line-based client on the server's event loop.
struct Client {
  QTcpSocket socket;
  LineSplitter splitter;
  std::vector<Message> received;
  std::vector<std::string> raw;

  bool connectTo(quint16 port) {
    socket.connectToHost(QHostAddress::LocalHost, port);
    return socket.waitForConnected(3000);
  }
  void send(const std::string &line) {
    socket.write(line.data(), static_cast<qint64>(line.size()));
    socket.flush();
  }
  void pump(int ms) {
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms) {
      QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
      const QByteArray bytes = socket.readAll();
      for (const std::string &line : splitter.feed(std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())))) {
        raw.push_back(line);
        const ParseResult r = parseMessage(line);
        if (!r.ok()) qFatal("server sent a malformed line: %s (%s)", line.c_str(), r.error.c_str());
        received.push_back(r.message);
      }
    }
  }
  /// Pumps until a message of this type (and SEN Type) arrives; returns the latest one.
  const Message *waitFor(const std::string &type, const std::string &senType = {}, int ms = 3000) {
    QElapsedTimer t;
    t.start();
    const std::size_t from = received.size();
    while (t.elapsed() < ms) {
      pump(20);
      for (std::size_t i = received.size(); i-- > from;)
        if (received[i].type == type && (senType.empty() || received[i].value("Type") == senType)) return &received[i];
    }
    return nullptr;
  }
};

}  // namespace

class TestGamebots : public QObject {
  Q_OBJECT
 private slots:
  void parsesSegmentsAndPairs() {
    const auto r = parseMessage("SEN {Time 1.5} {Type Sonar} {Name F1 Range 1.250} {Name F2 Range 3.000}\r\n");
    QVERIFY2(r.ok(), r.error.c_str());
    QCOMPARE(r.message.type, std::string("SEN"));
    QCOMPARE(r.message.segments.size(), std::size_t(4));
    QCOMPARE(r.message.value("Type").value(), std::string("Sonar"));
    const auto names = r.message.all("Name");
    QCOMPARE(names.size(), std::size_t(2));
    QCOMPARE(names[1]->field("Name").value(), std::string("F2"));
    QCOMPARE(names[1]->field("Range").value(), std::string("3.000"));
    // Spaces inside a list value, as the thesis writes "Location 1.0 2.0 3.0" with commas or not.
    const auto init = parseMessage("INIT {ClassName USARBot.P2AT} {Location 1.0, 2.0, 0.0}");
    QVERIFY(init.ok());
    QCOMPARE(parseNumbers(init.message.value("Location").value(), 3)->at(1), 2.0);
    // Round trip.
    Message m;
    m.type = "DRIVE";
    m.add("Left", "1.5").add("Right", "-2.0").add("Normalized", "False");
    QCOMPARE(formatMessage(m), std::string("DRIVE {Left 1.5} {Right -2.0} {Normalized False}\r\n"));
    const auto back = parseMessage(formatMessage(m));
    QVERIFY(back.ok());
    QCOMPARE(back.message.value("Right").value(), std::string("-2.0"));
    QCOMPARE(parseBool("TRUE").value(), true);
    QCOMPARE(parseBool("false").value(), false);
    QVERIFY(!parseBool("yes"));
    QCOMPARE(formatNumber(-0.00001, 3), std::string("0.000"));
  }

  void malformedLinesNameTheProblem() {
    struct Case {
      const char *line, *expect;
    } cases[] = {
        {"", "empty message"},
        {"   \r\n", "empty message"},
        {"{Left 1}", "expected a message type"},
        {"DRIVE {Left 1", "not closed"},
        {"DRIVE {Left {1}}", "inside a segment"},
        {"DRIVE Left 1", "expected '{'"},
        {"DRIVE {}", "empty segment"},
        {"DR-IVE {Left 1}", "not a message type"},
    };
    for (const Case &c : cases) {
      const auto r = parseMessage(c.line);
      QVERIFY2(!r.ok(), c.line);
      QVERIFY2(r.error.find(c.expect) != std::string::npos, (std::string(c.line) + " → " + r.error).c_str());
      QVERIFY(r.error.rfind("column ", 0) == 0);
    }
    QVERIFY(!parseNumbers("1,2", 3));
    QVERIFY(!parseNumbers("1,x,3"));
    QVERIFY(!parseNumbers(""));
    QVERIFY(!parseNumber("nan"));
    // Overlong lines are dropped whole, the next line survives.
    LineSplitter s(16);
    auto lines = s.feed(std::string(40, 'x') + "\nSTA {Time 1}\r\n");
    QCOMPARE(lines.size(), std::size_t(1));
    QCOMPARE(lines[0], std::string("STA {Time 1}"));
    QCOMPARE(s.overlongLines(), std::size_t(1));
  }

  void robotClassesFileErrorsNameTheField() {
    QString error;
    QVERIFY(loadRobotClasses(CAIRN_SOURCE_DIR "/resources/sim/gamebots-robots.json", &error).has_value());
    const auto shipped = loadRobotClasses(CAIRN_SOURCE_DIR "/resources/sim/gamebots-robots.json", &error);
    QCOMPARE(shipped->size(), std::size_t(2));
    QVERIFY(!(*shipped)[1].robot.sensors.laser.enabled);  // P2DX: no laser listed
    QTemporaryDir dir;
    auto write = [&](const char *text) {
      const QString path = dir.filePath("robots.json");
      QFile f(path);
      f.open(QIODevice::WriteOnly | QIODevice::Truncate);
      f.write(text);
      return path;
    };
    QVERIFY(!loadRobotClasses(write("{\"robots\": [ {\"class\": \"A\", \"wheel_base\": -1} ]}"), &error));
    QVERIFY2(error.contains("robots[0].wheel_base"), qPrintable(error));
    QVERIFY(!loadRobotClasses(write("{\"robots\": [ {\"wheel_base\": 0.3} ]}"), &error));
    QVERIFY2(error.contains("robots[0].class: missing"), qPrintable(error));
    QVERIFY(!loadRobotClasses(write("{\"robots\": ["), &error));
    QVERIFY2(error.contains("offset"), qPrintable(error));
    QVERIFY(!loadRobotClasses(dir.filePath("none.json"), &error));
  }

  void initDriveAndSensorMessagesFieldByField() {
    Server server(officeWorld(), defaultRobotClasses(), ServerOptions{QHostAddress::LocalHost, 0, 10, 4.0, 2.0, 7});
    QString error;
    QVERIFY2(server.listen(&error), qPrintable(error));
    Client c;
    QVERIFY(c.connectTo(server.port()));
    c.send("INIT {ClassName USARBot.P2AT} {Name Alpha} {Location 3.0,6.0,0.0} {Rotation 0,0,0}\r\n");
    QVERIFY(c.waitFor("STA"));
    const sim::Robot *robot = server.robotNamed("Alpha");
    QVERIFY(robot);
    QCOMPARE(robot->pose().x, 3.0);

    // STA {Type GroundVehicle} {Time} {FrontSteer} {RearSteer} {LightToggle} {LightIntensity} {Battery}
    const Message *sta = c.waitFor("STA");
    QVERIFY(sta);
    QCOMPARE(sta->value("Type").value(), std::string("GroundVehicle"));
    for (const char *key : {"Time", "FrontSteer", "RearSteer", "LightIntensity", "Battery"})
      QVERIFY2(parseNumber(sta->value(key).value_or("")), key);
    QVERIFY(parseBool(sta->value("LightToggle").value_or("")).has_value());
    QVERIFY(parseNumber(sta->value("Battery").value()).value() > 60);

    // SEN {Type RangeScanner} {Name} {Resolution} {FOV} {Range r1,r2,…}: 361 beams over π.
    const Message *scan = c.waitFor("SEN", "RangeScanner");
    QVERIFY(scan);
    QVERIFY(scan->value("Name").has_value());
    const double resolution = parseNumber(scan->value("Resolution").value()).value(),
                 fov = parseNumber(scan->value("FOV").value()).value();
    QVERIFY(std::abs(resolution - 0.5 * M_PI / 180) < 1e-4);
    QVERIFY(std::abs(fov - M_PI) < 1e-3);
    const auto ranges = parseNumbers(scan->value("Range").value());
    QVERIFY(ranges);
    QCOMPARE(ranges->size(), std::size_t(361));
    // Straight ahead (+x, along the corridor) and to the left (+y, the north wall ~0.9 m away).
    const double left = (*ranges)[360];
    const double trueLeft = server.simulator().world().castRay(robot->pose().x, robot->pose().y, M_PI / 2, 20);
    QVERIFY2(std::abs(left - trueLeft) < 0.06, qPrintable(QString("%1 vs %2").arg(left).arg(trueLeft)));

    // SEN {Type Odometry} {Name} {Pose x,y,θ}; Encoder {Name Tick}×2; INS {Location}{Orientation}.
    const Message *odo = c.waitFor("SEN", "Odometry");
    QVERIFY(odo && parseNumbers(odo->value("Pose").value(), 3));
    QVERIFY(parseNumber(odo->value("Time").value()));
    const Message *enc = c.waitFor("SEN", "Encoder");
    QVERIFY(enc);
    QCOMPARE(enc->all("Name").size(), std::size_t(2));
    QVERIFY(parseNumber(enc->all("Name")[0]->field("Tick").value_or("")));
    const Message *ins = c.waitFor("SEN", "INS");
    QVERIFY(ins);
    const auto loc = parseNumbers(ins->value("Location").value(), 3), ori = parseNumbers(ins->value("Orientation").value(), 3);
    QVERIFY(loc && ori);
    QVERIFY(std::abs((*loc)[0] - 3.0) < 0.05 && std::abs((*loc)[1] - 6.0) < 0.05);
    QVERIFY((*ori)[2] >= 0 && (*ori)[2] < 2 * M_PI);  // App. D: radians in [0, 2π]
    // Sonar {Name F1 Range r}×8; Touch {Name Touch bool}×2; GPS {Latitude d,m,N} …; RFIDTag if tags are near.
    const Message *sonar = c.waitFor("SEN", "Sonar");
    QVERIFY(sonar);
    QCOMPARE(sonar->all("Name").size(), std::size_t(8));
    QVERIFY(parseNumber(sonar->all("Name")[2]->field("Range").value_or("")));
    const Message *touch = c.waitFor("SEN", "Touch");
    QVERIFY(touch);
    QCOMPARE(parseBool(touch->all("Name")[0]->field("Touch").value_or("")), std::optional<bool>(false));
    const Message *gps = c.waitFor("SEN", "GPS");
    QVERIFY(gps);
    const std::string lat = gps->value("Latitude").value();
    QVERIFY2(lat.size() > 4 && lat.back() == 'N' && lat.rfind("45,", 0) == 0, lat.c_str());
    QCOMPARE(gps->value("Fix").value(), std::string("1"));
    QVERIFY(parseNumber(gps->value("Satellites").value()));

    // DRIVE absolute: 10 rad/s on both wheels (radius 5 cm) → 0.5 m/s straight ahead.
    const double x0 = robot->pose().x;
    c.send("DRIVE {Left 10} {Right 10}\r\n");
    c.pump(600);  // 2.4 simulated seconds at speed 4
    QVERIFY2(robot->pose().x > x0 + 0.6, qPrintable(QString::number(robot->pose().x)));
    QVERIFY(std::abs(robot->pose().y - 6.0) < 0.1);
    // Normalized: the right wheel faster, so it turns left (counter-clockwise).
    const double th0 = robot->pose().theta;
    c.send("DRIVE {Left -20} {Right 20} {Normalized True}\r\n");
    c.pump(300);
    QVERIFY(robot->pose().theta > th0 + 0.3);
    c.send("DRIVE {Left 0} {Right 0}\r\n");
    c.pump(300);
    QVERIFY(std::abs(robot->state().v) < 0.02);
  }

  void badCommandsGetAnErrorAndTheConnectionStays() {
    Server server(officeWorld(), defaultRobotClasses(), ServerOptions{QHostAddress::LocalHost, 0, 10, 1.0, 1.0, 3});
    QString error;
    QVERIFY(server.listen(&error));
    Client c;
    QVERIFY(c.connectTo(server.port()));
    struct Case {
      const char *line, *expect;
    } cases[] = {
        {"DRIVE {Left 1} {Right 1}\r\n", "send INIT first"},
        {"INIT {ClassName USARBot.Nope} {Location 3,6,0}\r\n", "unknown ClassName 'USARBot.Nope'"},
        {"INIT {ClassName USARBot.P2AT}\r\n", "(Location x,y,z) missing"},
        {"INIT {ClassName USARBot.P2AT} {Location 3,six,0}\r\n", "expected three numbers"},
        {"INIT {ClassName USARBot.P2AT} {Location 6.0,6.95,0}\r\n", "wall"},  // in the corridor's north wall
        {"INIT {ClassName USARBot.P2AT {Location 3,6,0}\r\n", "malformed message"},
        {"GETSTARTPOSES\r\n", "unknown command 'GETSTARTPOSES'"},
        {"}}}{{{\r\n", "malformed message"},
    };
    for (const Case &k : cases) {
      c.send(k.line);
      const Message *err = c.waitFor("ERR");
      QVERIFY2(err, k.line);
      const std::string text = err->value("Message").value_or("");
      QVERIFY2(text.find(k.expect) != std::string::npos, (std::string(k.line) + " → " + text).c_str());
    }
    QCOMPARE(server.simulator().robotCount(), std::size_t(0));
    // Binary garbage, then a good INIT on the same connection.
    std::string junk(300, '\0');
    for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<char>(i * 37);
    c.send(junk + "\r\n");
    c.send("INIT {ClassName USARBot.P2AT} {Name B} {Location 3,6,0}\r\n");
    QVERIFY(c.waitFor("STA"));
    QCOMPARE(server.simulator().robotCount(), std::size_t(1));
    c.send("INIT {ClassName USARBot.P2AT} {Location 5,6,0}\r\n");
    const Message *twice = c.waitFor("ERR");
    QVERIFY(twice && twice->value("Message")->find("one robot per connection") != std::string::npos);
    c.send("DRIVE {Left fast} {Right 1}\r\n");
    QVERIFY(c.waitFor("ERR"));
    c.send("DRIVE {Left 1} {Right 1} {Normalized maybe}\r\n");
    const Message *norm = c.waitFor("ERR");
    QVERIFY(norm && norm->value("Message")->find("True or False") != std::string::npos);
    QCOMPARE(server.clientCount(), 1);
  }

  void aDroppedConnectionStopsTheRobot() {
    Server server(officeWorld(), defaultRobotClasses(), ServerOptions{QHostAddress::LocalHost, 0, 10, 2.0, 1.0, 5});
    QString error;
    QVERIFY(server.listen(&error));
    QSignalSpy dropped(&server, &Server::clientDropped);
    auto c = std::make_unique<Client>();
    QVERIFY(c->connectTo(server.port()));
    c->send("INIT {ClassName USARBot.P2AT} {Name Runner} {Location 3,6,0}\r\n");
    QVERIFY(c->waitFor("STA"));
    c->send("DRIVE {Left 8} {Right 8}\r\n");
    c->pump(400);
    const sim::Robot *robot = server.robotNamed("Runner");
    QVERIFY(robot && robot->state().v > 0.2);
    c->socket.abort();
    c.reset();
    QTRY_COMPARE_WITH_TIMEOUT(dropped.count(), 1, 3000);
    QCOMPARE(dropped.at(0).at(0).toString(), QString("Runner"));
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(robot->state().v) < 0.01, 3000);  // the motors' lag, then still
    const double x = robot->pose().x;
    QTest::qWait(300);
    QVERIFY(std::abs(robot->pose().x - x) < 0.005);  // what is left of the lag: millimetres
    QCOMPARE(server.clientCount(), 0);
  }
};

QTEST_GUILESS_MAIN(TestGamebots)
#include "test_gamebots.moc"
