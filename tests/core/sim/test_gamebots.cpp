// The Gamebots protocol (SPEC §10, thesis App. D): the message parser and formatter, and
// the built-in server driven by a raw TCP client as USARSim's would be — INIT spawns a
// robot, DRIVE moves it, STA and SEN arrive field by field, bad input gets an ERR line
// and leaves the connection up, hostile numbers neither hang nor stop the server, a client
// that never reads stays under its output cap, a dropped connection removes its robot.
#include <QtTest>

#include <QTcpSocket>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>

#include "fuzz/gamebots_message_fuzz.h"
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

  void fuzzEntryTakesTheSeedCorpus() {
    // The fuzz target's properties (tests/fuzz) on its seeds, in every build: a broken one aborts.
    const QDir dir(CAIRN_TESTS_DIR "/fuzz/corpus/gamebots_message");
    const QStringList seeds = dir.entryList(QDir::Files);
    QVERIFY2(seeds.size() >= 5, qPrintable(dir.path()));
    for (const QString &name : seeds) {
      QFile f(dir.filePath(name));
      QVERIFY(f.open(QIODevice::ReadOnly));
      const QByteArray bytes = f.readAll();
      QVERIFY2(parseMessage(bytes.left(bytes.indexOf('\n')).toStdString()).ok() || name.contains("malformed"), qPrintable(name));
      // Every prefix too: other chunk sizes, lines cut short.
      for (qsizetype n = 0; n <= bytes.size(); ++n)
        QCOMPARE(cairnFuzzGamebotsMessage(reinterpret_cast<const uint8_t *>(bytes.constData()), std::size_t(n)), 0);
    }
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

  void hostileNumbersGetAnErrorAndTheServerServesOn() {
    // Issue 20: INIT at x = 1e9 spawned a robot whose laser walked billions of grid cells; the
    // server never answered again. Now such numbers get an ERR and the server serves on.
    Server server(officeWorld(), defaultRobotClasses(), ServerOptions{QHostAddress::LocalHost, 0, 10, 2.0, 1.0, 9});
    QString error;
    QVERIFY(server.listen(&error));
    Client c;
    QVERIFY(c.connectTo(server.port()));
    struct Case {
      const char *line, *expect;
    } cases[] = {
        {"INIT {ClassName USARBot.P2AT} {Location 1e9,6,0}\r\n", "outside the world (x 0.00 to 20.00, y 0.00 to 12.00 m)"},
        {"INIT {ClassName USARBot.P2AT} {Location -3,6,0}\r\n", "outside the world"},
        {"INIT {ClassName USARBot.P2AT} {Location 3,-0.5,0}\r\n", "outside the world"},
        {"INIT {ClassName USARBot.P2AT} {Location 3,1e300,0}\r\n", "finite, at most 1e12"},
        {"INIT {ClassName USARBot.P2AT} {Location nan,6,0}\r\n", "expected three numbers"},
        {"INIT {ClassName USARBot.P2AT} {Location inf,6,0}\r\n", "expected three numbers"},
        {"INIT {ClassName USARBot.P2AT} {Location 3,6,0} {Rotation 0,0,1e13}\r\n", "finite, at most 1e12"},
    };
    for (const Case &k : cases) {
      c.send(k.line);
      const Message *err = c.waitFor("ERR", {}, 10000);
      QVERIFY2(err, k.line);
      QCOMPARE(err->value("Command").value_or(""), std::string("INIT"));
      const std::string text = err->value("Message").value_or("");
      QVERIFY2(text.find(k.expect) != std::string::npos, (std::string(k.line) + " → " + text).c_str());
    }
    QCOMPARE(server.simulator().robotCount(), std::size_t(0));
    // The same connection spawns normally, and its robot's sensors report.
    c.send("INIT {ClassName USARBot.P2AT} {Name Good} {Location 3,6,0}\r\n");
    QVERIFY(c.waitFor("SEN", "RangeScanner", 10000));
    // DRIVE: beyond the bound an ERR; within it clamped to the motors' top speed.
    c.send("DRIVE {Left 1e300} {Right 1}\r\n");
    const Message *err = c.waitFor("ERR", {}, 10000);
    QVERIFY(err && err->value("Message")->find("finite, at most 1e12") != std::string::npos);
    c.send("DRIVE {Left 1e12} {Right 1e12}\r\n");
    c.pump(500);
    const sim::Robot *robot = server.robotNamed("Good");
    QVERIFY(robot);
    const double top = defaultRobotClasses()[0].robot.body.topSpeed;
    // The commands are clamped; the body may run a little faster on its (erring) wheels.
    QCOMPARE(robot->state().targetLeft, top);
    QVERIFY2(robot->state().v <= 1.1 * top, qPrintable(QString::number(robot->state().v)));
    QVERIFY(std::isfinite(robot->pose().x) && std::isfinite(robot->pose().y));
    // A new connection is served too.
    Client d;
    QVERIFY(d.connectTo(server.port()));
    d.send("INIT {ClassName USARBot.P2AT} {Name Other} {Location 3,5.5,0}\r\n");
    QVERIFY(d.waitFor("STA", {}, 10000));
    QCOMPARE(server.simulator().robotCount(), std::size_t(2));
  }

  void aClientThatDoesNotReadStaysUnderItsCap() {
    // Issue 20: ten clients that never read grew the server from 90 to 269 MB in a minute.
    // A small cap (the derived one is checked below) so it fills in a few seconds.
    const double speed = 4.0;
    ServerOptions options{QHostAddress::LocalHost, 0, 10, speed, 1.0, 11};
    options.outputCapBytes = 128 * 1024;
    Server server(officeWorld(), defaultRobotClasses(), options);
    QString error;
    QVERIFY(server.listen(&error));
    // A raw socket with a small receive buffer, so the kernel holds little and the rest
    // waits in the server.
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    QVERIFY(fd >= 0);
    const int small = 4096;
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(server.port());
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    QCOMPARE(::connect(fd, reinterpret_cast<const sockaddr *>(&addr), sizeof addr), 0);
    const std::string init = "INIT {ClassName USARBot.P2AT} {Name Mute} {Location 3,6,0}\r\n";
    QCOMPARE(::write(fd, init.data(), init.size()), ssize_t(init.size()));
    // A client that reads, beside it, is served all along.
    Client reader;
    QVERIFY(reader.connectTo(server.port()));
    reader.send("INIT {ClassName USARBot.P2AT} {Name Reader} {Location 3,5.5,0}\r\n");
    QVERIFY(reader.waitFor("STA", {}, 10000));
    const std::size_t firstLine = reader.raw.size();
    auto mute = [&] {
      for (const ClientStats &c : server.clientStats())
        if (c.robotName == "Mute") return c;
      return ClientStats{};
    };
    QTRY_VERIFY_WITH_TIMEOUT(!mute().robotName.empty(), 10000);
    const std::size_t cap = mute().capBytes;
    QCOMPARE(cap, options.outputCapBytes);
    QElapsedTimer t;
    t.start();
    std::size_t most = 0;
    // Until it has dropped for a while, the queued bytes checked after every tick.
    while (t.elapsed() < 40000 && mute().droppedMessages < 100) {
      reader.pump(20);
      most = std::max(most, mute().queuedBytes);
      QVERIFY2(mute().queuedBytes <= cap, qPrintable(QString("%1 > cap %2").arg(mute().queuedBytes).arg(cap)));
    }
    QVERIFY2(mute().droppedMessages >= 100, qPrintable(QString::number(mute().droppedMessages)));
    QVERIFY2(most > cap / 2, qPrintable(QString("%1 of %2").arg(most).arg(cap)));  // the cap, not the kernel, held it
    QCOMPARE(server.clientStats().size(), std::size_t(2));
    // The derived cap is a few seconds (kOutputSeconds = 5) of the reader's lines.
    std::size_t bytes = 0;
    for (std::size_t i = firstLine; i < reader.raw.size(); ++i) bytes += reader.raw[i].size() + 2;
    ServerOptions derivedOptions = options;
    derivedOptions.outputCapBytes = 0;
    const Server derived(officeWorld(), defaultRobotClasses(), derivedOptions);
    const double capSeconds = double(derived.outputCapFor(defaultRobotClasses()[0])) / (double(bytes) / (t.elapsed() * 1e-3));
    QVERIFY2(capSeconds > 3 && capSeconds < 10, qPrintable(QString("derived cap = %1 s of sensor messages").arg(capSeconds)));
    // What the mute client reads when it does: whole lines (old ones dropped, none cut).
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    LineSplitter lines;
    std::size_t good = 0;
    for (t.restart(); t.elapsed() < 1000;) {
      QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
      char buf[65536];
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) continue;
      for (const std::string &line : lines.feed(std::string_view(buf, std::size_t(n)))) {
        QVERIFY2(parseMessage(line).ok(), line.c_str());
        ++good;
      }
    }
    QVERIFY(good > 50);
    ::close(fd);
    QTRY_COMPARE_WITH_TIMEOUT(server.clientCount(), 1, 5000);
  }

  void aDroppedConnectionTakesItsRobotOutOfTheWorld() {
    Server server(officeWorld(), defaultRobotClasses(), ServerOptions{QHostAddress::LocalHost, 0, 10, 2.0, 1.0, 5});
    QString error;
    QVERIFY(server.listen(&error));
    QSignalSpy dropped(&server, &Server::clientDropped);
    Client stayer;
    QVERIFY(stayer.connectTo(server.port()));
    stayer.send("INIT {ClassName USARBot.P2AT} {Name Stayer} {Location 3,5.5,0}\r\n");
    QVERIFY(stayer.waitFor("STA"));
    // Issue 20: each reconnect left one more robot behind. Three rounds, one robot each.
    for (int round = 1; round <= 3; ++round) {
      auto c = std::make_unique<Client>();
      QVERIFY(c->connectTo(server.port()));
      c->send("INIT {ClassName USARBot.P2AT} {Name Runner} {Location 3,6,0}\r\n");
      QVERIFY(c->waitFor("STA"));
      c->send("DRIVE {Left 8} {Right 8}\r\n");
      c->pump(200);
      QCOMPARE(server.simulator().robotCount(), std::size_t(2));
      QVERIFY(server.robotNamed("Runner"));
      c->socket.abort();
      c.reset();
      QTRY_COMPARE_WITH_TIMEOUT(dropped.count(), round, 3000);
      QCOMPARE(dropped.at(round - 1).at(0).toString(), QString("Runner"));
      QCOMPARE(server.simulator().robotCount(), std::size_t(1));
      QVERIFY(!server.robotNamed("Runner"));
      QCOMPARE(server.clientCount(), 1);
    }
    // The one left is the stayer's, and it is still served.
    QCOMPARE(server.simulator().robot(0).options().name, std::string("Stayer"));
    QVERIFY(stayer.waitFor("SEN", "Odometry"));
  }

  void anAirRobotFliesAndItsCameraFindsTheGroundRobot() {
    Server server(officeWorld(), defaultRobotClasses(), ServerOptions{QHostAddress::LocalHost, 0, 10, 4.0, 1.0, 9});
    QString error;
    QVERIFY2(server.listen(&error), qPrintable(error));
    Client ground, air;
    QVERIFY(ground.connectTo(server.port()));
    ground.send("INIT {ClassName USARBot.P2AT} {Name Pioneer} {Location 3,6,0}\r\n");
    QVERIFY(ground.waitFor("STA"));
    QVERIFY(air.connectTo(server.port()));
    air.send("INIT {ClassName USARBot.AirRobot} {Name Quad} {Location 2.5,6,0}\r\n");
    const Message *sta = air.waitFor("STA");
    QVERIFY(sta);
    QCOMPARE(sta->value("Type").value(), std::string("AerialVehicle"));
    QVERIFY(server.aerialRobotNamed("Quad"));
    QCOMPARE(server.simulator().aerialRobotCount(), std::size_t(1));

    // A wheel DRIVE is refused; the aerial DRIVE climbs and slides toward the ground robot.
    air.send("DRIVE {Left 1} {Right 1}\r\n");
    const Message *err = air.waitFor("ERR");
    QVERIFY(err);
    QVERIFY(err->value("Message").value().find("aerial") != std::string::npos);
    air.send("DRIVE {AltitudeVelocity 1.0} {LinearVelocity 0.25} {LateralVelocity 0} {RotationalVelocity 0}\r\n");
    QTRY_VERIFY_WITH_TIMEOUT((air.pump(20), server.aerialRobotNamed("Quad")->state().altitude > 2.0), 5000);
    air.send("DRIVE {AltitudeVelocity 0} {LinearVelocity 0} {LateralVelocity 0} {RotationalVelocity 0}\r\n");

    // SEN {Type IMU} {Acceleration ax,ay,az} {AngularVelocity wx,wy,wz}; SEN {Type Altimeter} {Altitude}
    const Message *imu = air.waitFor("SEN", "IMU");
    QVERIFY(imu);
    QVERIFY(parseNumbers(imu->value("Acceleration").value_or(""), 3));
    QVERIFY(parseNumbers(imu->value("AngularVelocity").value_or(""), 3));
    const Message *altimeter = air.waitFor("SEN", "Altimeter");
    QVERIFY(altimeter);
    QVERIFY(parseNumber(altimeter->value("Altitude").value_or("")).value_or(0) > 1.5);
    // SEN {Type Tracker} {Altitude} {Robot Pioneer Position x,y Covariance xx,xy,yy Heading h,σ}
    const Message *frame = nullptr;
    for (int k = 0; k < 50 && !frame; ++k) {
      const Message *f = air.waitFor("SEN", "Tracker");
      if (f && f->find("Robot")) frame = f;
    }
    QVERIFY(frame);
    const Segment *seen = frame->find("Robot");
    QCOMPARE(seen->value().substr(0, 7), std::string("Pioneer"));
    const auto position = parseNumbers(seen->field("Position").value_or(""), 2);
    QVERIFY(position);
    const sim::AerialRobot *quad = server.aerialRobotNamed("Quad");
    const sim::Robot *pioneer = server.robotNamed("Pioneer");
    const double c = std::cos(quad->pose().theta), sn = std::sin(quad->pose().theta);
    const double dx = pioneer->pose().x - quad->pose().x, dy = pioneer->pose().y - quad->pose().y;
    QVERIFY2(std::hypot((*position)[0] - (c * dx + sn * dy), (*position)[1] - (-sn * dx + c * dy)) < 0.3,
             qPrintable(QString("seen at %1, %2").arg((*position)[0]).arg((*position)[1])));
    QVERIFY(parseNumbers(seen->field("Covariance").value_or(""), 3));
    QVERIFY(parseNumbers(seen->field("Heading").value_or(""), 2));

    // The ground robot leaves: the camera forgets it, and the quad-rotor flies on.
    ground.socket.abort();
    QTRY_COMPARE_WITH_TIMEOUT(server.simulator().robotCount(), std::size_t(0), 3000);
    QVERIFY(server.aerialRobotNamed("Quad")->watchedRobots().empty());
    QVERIFY(air.waitFor("SEN", "Tracker"));
    air.socket.abort();
    QTRY_COMPARE_WITH_TIMEOUT(server.simulator().aerialRobotCount(), std::size_t(0), 3000);
  }
};

QTEST_GUILESS_MAIN(TestGamebots)
#include "test_gamebots.moc"
