// UI latency of the console under load (issue 6): the real window (cairn_console's
// MainWindow) with 4 robots streaming data reports at full rate over real UDP links on
// the loopback, into the robot list, the sensor tab with live plots and the packet
// debugger. A precise 1 ms QTimer on the UI thread measures how late each tick fires:
// the worst and the 99th percentile are the frames the operator would feel.
// Target: no tick later than 50 ms. Prints figures; asserts nothing.
//
//   bench_console_latency [--seconds S] [--rate N] [--robots R] [--gl-in-window]
//     S: total measured time (default 20; a third each on the sensor tab, the debugger and
//        the Map tab with every robot's tour, a draft and the legend drawn)
//     N: reports per second per robot (default 500: a 57600-baud radio carries about 150)
//     --gl-in-window: also puts a bare QOpenGLWidget in a hidden tab of the window, as the
//       3D view was before it got a native window of its own (vtk_view_host.h): the whole
//       window is then OpenGL-composited on every repaint. For before/after comparisons.
// Run it under xvfb-run (the window holds an OpenGL view); unknown options
// (e.g. --benchmark_min_time from installer/test-all.sh) are ignored.
#include "console/main_window.h"
#include "console/map_tabs.h"
#include "widgets/packet_log_widget.h"
#include "widgets/robot_list_widget.h"
#include "widgets/sensor_data_widget.h"
#include "widgets/waypoint_list_widget.h"

#include "protocol/layout_loader.h"
#include "protocol/packet_framer.h"
#include "protocol/payload_codec.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QOpenGLWidget>
#include <QStandardPaths>
#include <QTabWidget>
#include <QThread>
#include <QTimer>
#include <QUdpSocket>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace cairn;

namespace {

struct Options {
  double seconds = 20;
  int rate = 500;
  int robots = 4;
  bool glInWindow = false;
};

Options parse(int argc, char **argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const QByteArray a = argv[i];
    if (a == "--gl-in-window") o.glInWindow = true;
    if (i + 1 >= argc) break;
    if (a == "--seconds")
      o.seconds = std::max(2.0, QByteArray(argv[++i]).toDouble());
    else if (a == "--rate")
      o.rate = std::max(1, QByteArray(argv[++i]).toInt());
    else if (a == "--robots")
      o.robots = std::clamp(QByteArray(argv[++i]).toInt(), 1, 16);
  }
  return o;
}

// Plausible values for every field of a report: inside the wire type and the layout's
// range, moving with `phase` so the plots have something to draw.
FieldInputs inputsFor(const PacketLayout &pl, double phase) {
  FieldInputs in;
  constexpr int kRepeat = 8;
  auto value = [phase](const FieldSpec &f, int k) {
    auto [lo, hi] = rawRange(f.type);
    lo *= f.scale;
    hi *= f.scale;
    if (lo > hi) std::swap(lo, hi);
    if (f.min) lo = std::max(lo, *f.min);
    if (f.max) hi = std::min(hi, *f.max);
    lo = std::max(lo, -1000.0);
    hi = std::min(hi, 1000.0);
    const double v = lo + (hi - lo) * (0.5 + 0.4 * std::sin(phase + 0.7 * k));
    return isInteger(f.type) ? std::round(v / f.scale) * f.scale : v;
  };
  for (const FieldSpec &f : pl.fields) {
    const int n = f.count == FieldCount::One ? 1 : f.count == FieldCount::Fixed ? f.fixedCount : kRepeat;
    if (f.isGroup()) {
      for (const FieldSpec &c : f.children)
        for (int k = 0; k < n; ++k) in[f.name + "." + c.name].push_back(value(c, k));
    } else {
      for (int k = 0; k < n; ++k) in[f.name].push_back(value(f, k));
    }
  }
  // Count fields follow the arrays they count.
  for (const FieldSpec &f : pl.fields)
    if (f.count == FieldCount::ByField) in.erase(f.countField);
  return in;
}

// Sends every robot's reports on its own UDP port from a thread of its own, in 5 ms
// bursts like a radio's byte stream (several frames per datagram).
class Streamer : public QObject {
 public:
  Streamer(QList<quint16> ports, int rate) : ports_(std::move(ports)), rate_(rate) {
    layout_ = builtinRobotLayout();
    for (const PacketLayout &p : layout_->packets())
      if (p.kind == PacketKind::Report && p.role == ModuleRole::Data) types_.push_back(&p);
  }
  void start() {
    socket_ = new QUdpSocket(this);
    timer_ = new QTimer(this);
    timer_->setTimerType(Qt::PreciseTimer);
    timer_->setInterval(5);
    QObject::connect(timer_, &QTimer::timeout, this, [this] { burst(); });
    clock_.start();
    timer_->start();
  }
  void stop() {
    delete timer_;
    delete socket_;
    timer_ = nullptr;
    socket_ = nullptr;
  }
  quint64 sent() const { return sent_.loadRelaxed(); }
  int skippedTypes() const { return skipped_; }

 private:
  void burst() {
    const double due = clock_.elapsed() / 1000.0 * rate_;
    for (int r = 0; r < ports_.size(); ++r) {
      QByteArray datagram;
      while (perRobot_.size() <= std::size_t(r)) perRobot_.push_back(0);
      while (perRobot_[r] < due) {
        const PacketLayout &pl = *types_[(perRobot_[r] + r) % types_.size()];
        const EncodedPayload payload = encodePayload(pl, inputsFor(pl, perRobot_[r] * 0.01 + r));
        ++perRobot_[r];
        if (!payload.ok()) {
          ++skipped_;
          continue;
        }
        Packet p;
        p.kind = PacketKind::Report;
        p.dst = frame::kConsoleId;
        p.src = uint8_t(r + 1);
        p.type = pl.type;
        p.setPayload(payload.bytes);
        const auto bytes = buildFrame(p);
        datagram.append(reinterpret_cast<const char *>(bytes.data()), qsizetype(bytes.size()));
        sent_.fetchAndAddRelaxed(1);
      }
      if (!datagram.isEmpty()) socket_->writeDatagram(datagram, QHostAddress::LocalHost, ports_[r]);
    }
  }

  QList<quint16> ports_;
  int rate_;
  ProtocolLayoutPtr layout_;
  std::vector<const PacketLayout *> types_;
  std::vector<quint64> perRobot_;
  QUdpSocket *socket_ = nullptr;
  QTimer *timer_ = nullptr;
  QElapsedTimer clock_;
  QAtomicInteger<quint64> sent_{0};
  int skipped_ = 0;
};

quint16 freePort() {
  QUdpSocket probe;
  probe.bind(QHostAddress::LocalHost, 0);
  return probe.localPort();
}

struct Figures {
  std::size_t ticks = 0;
  double p50 = 0, p99 = 0, worst = 0;
  std::size_t over50 = 0;
};

Figures figures(std::vector<double> lateMs) {
  Figures f;
  f.ticks = lateMs.size();
  if (lateMs.empty()) return f;
  std::sort(lateMs.begin(), lateMs.end());
  f.p50 = lateMs[lateMs.size() / 2];
  f.p99 = lateMs[std::min(lateMs.size() - 1, std::size_t(lateMs.size() * 0.99))];
  f.worst = lateMs.back();
  f.over50 = std::size_t(lateMs.end() - std::upper_bound(lateMs.begin(), lateMs.end(), 50.0));
  return f;
}

void print(const char *phase, const Figures &f) {
  std::printf("%-22s ticks %7zu  lateness p50 %6.2f ms  p99 %6.2f ms  worst %6.1f ms  ticks over 50 ms: %zu\n", phase, f.ticks,
              f.p50, f.p99, f.worst, f.over50);
}

}  // namespace

int main(int argc, char **argv) {
  const Options o = parse(argc, argv);
  QStandardPaths::setTestModeEnabled(true);  // no user settings or databases touched
  QApplication app(argc, argv);

  QList<quint16> ports;
  console::ConsoleOptions options;
  options.simulate = false;
  for (int r = 0; r < o.robots; ++r) {
    ports << freePort();
    options.linkUris << QStringLiteral("udp:%1").arg(ports.last());
  }
  console::MainWindow window(options);
  if (o.glInWindow) window.tabs()->addTab(new QOpenGLWidget, QStringLiteral("GL"));
  window.resize(1400, 900);
  window.show();
  window.start();

  QThread senderThread;
  Streamer streamer(ports, o.rate);
  streamer.moveToThread(&senderThread);
  senderThread.start();
  QMetaObject::invokeMethod(&streamer, [&streamer] { streamer.start(); });

  // Warm-up: every robot heard, robot 1 selected, three values plotted.
  QElapsedTimer wait;
  wait.start();
  while (window.robotList()->rowCount() < o.robots && wait.elapsed() < 10000)
    QApplication::processEvents(QEventLoop::AllEvents, 50);
  if (window.robotList()->rowCount() < o.robots) {
    std::printf("bench_console_latency: only %d of %d robots heard within 10 s; no figures\n", window.robotList()->rowCount(),
                o.robots);
    return 1;
  }
  window.robotList()->selectRobot(1);
  window.showTab(QStringLiteral("sensors"));
  for (int i = 0; i < 20; ++i) QApplication::processEvents(QEventLoop::AllEvents, 50);
  for (const char *key : {"DeadReckoningData.x", "ImuData.az", "CompassData.heading"})
    window.sensorData()->setPlotted(QString::fromLatin1(key), true);

  // Every robot's tour on the Map tab (drawn with the legend and every layer on), and a
  // draft for robot 1, for the map phase.
  for (int r = 1; r <= o.robots; ++r) {
    QList<widgets::Waypoint> tour;
    for (int i = 0; i < 6; ++i) tour.append({2.0 + 2.0 * i, 5.5 + 0.2 * r, 0.0});
    window.mapTabs()->setWaypoints(r, tour);
  }
  window.waypoints()->setWaypoints({{3.0, 6.0, 0.0}, {6.0, 6.0, 0.0}, {9.0, 6.0, 0.0}});

  std::vector<double> sensorsLate, debuggerLate, mapLate;
  std::vector<double> *current = &sensorsLate;
  QElapsedTimer clock;
  qint64 last = -1;
  QTimer probe;
  probe.setTimerType(Qt::PreciseTimer);
  probe.setInterval(1);
  QObject::connect(&probe, &QTimer::timeout, [&] {
    const qint64 now = clock.nsecsElapsed();
    if (last >= 0) current->push_back(std::max(0.0, (now - last) / 1e6 - 1.0));
    last = now;
  });
  const quint64 packetsBefore = [&] {
    quint64 n = 0;
    for (const RobotInfo &r : window.coordinator()->robots()) n += r.packets;
    return n;
  }();
  const int thirdMs = int(o.seconds * 1000 / 3);
  QTimer::singleShot(thirdMs, &window, [&] {
    window.showTab(QStringLiteral("packets"));
    current = &debuggerLate;
    last = -1;  // the tab switch itself belongs to neither phase
  });
  QTimer::singleShot(2 * thirdMs, &window, [&] {
    window.showTab(QStringLiteral("map"));
    current = &mapLate;
    last = -1;
  });
  QTimer::singleShot(3 * thirdMs, &app, [&] {
    probe.stop();
    app.quit();
  });
  clock.start();
  probe.start();
  app.exec();

  quint64 packets = 0, errors = 0;
  for (const RobotInfo &r : window.coordinator()->robots()) {
    packets += r.packets;
    errors += r.decodeErrors;
  }
  std::printf("bench_console_latency: %d robots x %d reports/s over UDP loopback, %.0f s measured (window %dx%d)%s\n", o.robots,
              o.rate, o.seconds, window.width(), window.height(), o.glInWindow ? ", with a QOpenGLWidget in the window" : "");
  print("sensor tab + 3 plots", figures(sensorsLate));
  print("packet debugger", figures(debuggerLate));
  print("map + tours + legend", figures(mapLate));
  std::vector<double> all = sensorsLate;
  all.insert(all.end(), debuggerLate.begin(), debuggerLate.end());
  all.insert(all.end(), mapLate.begin(), mapLate.end());
  const Figures total = figures(all);
  print("whole run", total);
  std::printf("reports decoded during the run: %llu (%.0f/s), decode errors %llu, sent %llu, report types skipped %d\n",
              static_cast<unsigned long long>(packets - packetsBefore), (packets - packetsBefore) / o.seconds,
              static_cast<unsigned long long>(errors), static_cast<unsigned long long>(streamer.sent()), streamer.skippedTypes());
  std::printf("target no tick over 50 ms: %s (worst %.1f ms)\n", total.worst <= 50 ? "met" : "MISSED", total.worst);

  QMetaObject::invokeMethod(&streamer, [&streamer, &senderThread] {
    streamer.stop();  // its timer and socket belong to the sender's thread
    senderThread.quit();
  });
  senderThread.wait();
  window.close();
  return 0;
}
