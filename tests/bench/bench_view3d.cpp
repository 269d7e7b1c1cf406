// The live 3D view under load: 4 robots' laser scans at 5 Hz streamed into the view for a
// simulated 10 minutes (12,000 scans; about 1 million points shown at the end), one frame
// rendered per 200 ms tick with the camera orbiting. Prints frame times (median, 99th
// percentile) per simulated minute and at the end, and memory (VmRSS from /proc/self/status)
// against the points shown. Targets (issue 8): median under 33 ms with 1 million points on
// Mesa's software renderer; memory growing linearly with the points, none per frame.
// Run under Xvfb: xvfb-run -a -s "-screen 0 1600x1000x24" bench_view3d [--minutes M]
//   [--beams B] [--size WxH] [--fps F] [--chunk points] [--point-size px]
//   [--point-voxel m (0: draw every point)] [--hide points,walls,floor]
#include "widgets/view3d/synthetic_office.h"
#include "widgets/view3d/camera_control.h"
#include "widgets/view3d/vtk_view_widget.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QTextStream>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <random>
#include <vector>

using namespace cairn;
using namespace cairn::view3d;

namespace {

long rssKiB() {
  QFile status(QStringLiteral("/proc/self/status"));
  if (!status.open(QIODevice::ReadOnly)) return -1;
  for (const QByteArray &line : status.readAll().split('\n'))
    if (line.startsWith("VmRSS:")) return line.mid(6).trimmed().split(' ').value(0).toLong();
  return -1;
}

/// CPU seconds of the whole process (all threads: llvmpipe rasterises on worker threads),
/// a figure that does not depend on how busy the shared machine is.
double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto index =
      static_cast<std::size_t>(std::clamp(p * static_cast<double>(v.size() - 1) + 0.5, 0.0, static_cast<double>(v.size() - 1)));
  return v[index];
}

struct RobotRun {
  int id;
  double x0, y0, x1, y1;  ///< its loop
  double speed;           ///< m/s
  double phase;           ///< metres along the loop at t = 0
};

}  // namespace

int main(int argc, char **argv) {
  QSurfaceFormat::setDefaultFormat(VtkViewWidget::defaultFormat());
  QApplication app(argc, argv);
  double minutes = 10.0;
  int beams = 84;
  int width = 1280, height = 720;
  int framesPerTick = 1;
  SceneOptions options;
  QStringList hidden;  // layers to hide: points, walls, floor (to see what a frame costs)
  const QStringList args = app.arguments();
  for (int i = 1; i + 1 < args.size(); ++i) {
    if (args[i] == QLatin1String("--minutes"))
      minutes = args[i + 1].toDouble();
    else if (args[i] == QLatin1String("--beams"))
      beams = args[i + 1].toInt();
    else if (args[i] == QLatin1String("--fps"))
      framesPerTick = std::max(1, args[i + 1].toInt() / 5);
    else if (args[i] == QLatin1String("--chunk"))
      options.chunkPoints = args[i + 1].toInt();
    else if (args[i] == QLatin1String("--point-size"))
      options.pointSize = args[i + 1].toDouble();
    else if (args[i] == QLatin1String("--point-voxel"))
      options.pointVoxel = args[i + 1].toDouble();
    else if (args[i] == QLatin1String("--hide"))
      hidden = args[i + 1].split(QLatin1Char(','));
    else if (args[i] == QLatin1String("--size")) {
      const QStringList wh = args[i + 1].split(QLatin1Char('x'));
      if (wh.size() == 2) {
        width = wh[0].toInt();
        height = wh[1].toInt();
      }
    }
  }
  QTextStream out(stdout);
  QString why;
  if (!VtkViewWidget::openGlUsable(&why)) {
    out << "bench_view3d: " << why << "\n";
    return 77;
  }

  const auto office = testing::SyntheticOffice::rectangular(40.0, 20.0, 8);
  const std::vector<RobotRun> team = {
      {1, 2.0, 9.5, 38.0, 10.5, 0.5, 0.0},
      {2, 2.5, 2.5, 17.5, 7.5, 0.5, 3.0},
      {3, 22.5, 2.5, 37.5, 7.5, 0.5, 7.0},
      {4, 2.5, 12.5, 37.5, 17.5, 0.5, 11.0},
  };
  constexpr double Tick = 0.2;                      // 5 Hz
  constexpr double FieldOfView = std::numbers::pi;  // 180°
  constexpr double MaxRange = 10.0;
  const int ticks = static_cast<int>(minutes * 60.0 / Tick + 0.5);
  const int ticksPerMinute = static_cast<int>(60.0 / Tick + 0.5);

  VtkViewWidget view(options);
  view.resize(width, height);
  view.setFrameInterval(1000000);  // frames are rendered here, not by the timer
  view.show();
  QApplication::processEvents();
  view.scene().setRobotModel(2, RobotModelKind::TrackedOutdoor);
  view.setFloor(office.grid(0.1));
  view.scene().setLayerVisible(SceneLayer::ScanPoints, !hidden.contains(QLatin1String("points")));
  view.scene().setLayerVisible(SceneLayer::ScanWalls, !hidden.contains(QLatin1String("walls")));
  view.scene().setLayerVisible(SceneLayer::Floor, !hidden.contains(QLatin1String("floor")));
  // The camera on the whole building (not on what is visible: the same framing whatever
  // is hidden), orbiting slowly during the run.
  view.renderNow();
  camera::overview(view.renderer(), std::array<double, 6>{office.minX - 1, office.maxX + 1, office.minY - 1, office.maxY + 1, 0.0,
                                                          options.wallHeight});
  view.sceneChanged();

  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0.0, 0.02);  // pose error of a SLAM estimate, m / rad

  out << "bench_view3d: " << why << ", " << width << "x" << height << ", " << team.size() << " robots, scans at 5 Hz of " << beams
      << " beams, " << minutes << " simulated minutes\n";
  out << "minute  scans    points     drawn  wall-quads  chunks  geometry-MiB  RSS-MiB  frame-median-ms  frame-p99-ms  "
         "cpu-median-ms\n";
  const long rssStart = rssKiB();
  std::vector<double> all, minute, cpu, minuteCpu;
  std::vector<std::pair<long, long>> memory;  // (points, RSS KiB) per minute
  QElapsedTimer timer;
  for (int tick = 0; tick < ticks; ++tick) {
    const double t = tick * Tick;
    timer.start();
    double cpu0 = processCpuSeconds();
    for (const auto &r : team) {
      const Eigen::Vector3d truth = testing::loopPose(r.x0, r.y0, r.x1, r.y1, r.phase + r.speed * t);
      const LaserScan scan =
          office.scan(static_cast<uint8_t>(r.id), truth, beams, FieldOfView, MaxRange, static_cast<uint16_t>(tick));
      const Eigen::Vector3d estimate = truth + Eigen::Vector3d(jitter(rng), jitter(rng), 0.1 * jitter(rng));
      view.setRobotPose(r.id, estimate);
      view.addLaserScan(scan, estimate);
    }
    for (int f = 0; f < framesPerTick; ++f) {
      if (f > 0) {
        timer.start();
        cpu0 = processCpuSeconds();
      }
      view.orbit(0.05, 0.0);
      view.renderNow();
      const double ms = static_cast<double>(timer.nsecsElapsed()) / 1e6;
      all.push_back(ms);
      minute.push_back(ms);
      cpu.push_back((processCpuSeconds() - cpu0) * 1e3);
      minuteCpu.push_back(cpu.back());
    }
    QApplication::processEvents();
    if ((tick + 1) % ticksPerMinute == 0 || tick + 1 == ticks) {
      const SceneStatistics s = view.scene().statistics();
      const long rss = rssKiB();
      memory.emplace_back(s.scanPoints, rss);
      out << QString::asprintf("%6.1f %6ld %9ld %9ld %11ld %7zu %13.1f %8.1f %16.2f %13.2f %14.2f\n", (tick + 1) * Tick / 60.0,
                               s.scans, s.scanPoints, s.pointsDrawn, s.wallQuads, s.chunks, s.geometryBytes / 1048576.0,
                               rss / 1024.0, percentile(minute, 0.5), percentile(minute, 0.99), percentile(minuteCpu, 0.5));
      out.flush();
      minute.clear();
      minuteCpu.clear();
    }
  }
  // Frames without new data: memory must not move.
  const int idleFrames = 100;
  const long rssBeforeIdle = rssKiB();
  std::vector<double> idle;
  for (int f = 0; f < idleFrames; ++f) {
    timer.start();
    view.orbit(0.2, 0.0);
    view.renderNow();
    idle.push_back(static_cast<double>(timer.nsecsElapsed()) / 1e6);
  }
  const long rssAfterIdle = rssKiB();

  const SceneStatistics s = view.scene().statistics();
  // Memory against points: least-squares slope and the worst deviation from the line.
  double slope = 0, intercept = 0, worst = 0;
  if (memory.size() >= 2) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto &[p, r] : memory) {
      sx += p;
      sy += r;
      sxx += static_cast<double>(p) * p;
      sxy += static_cast<double>(p) * r;
    }
    const double n = static_cast<double>(memory.size());
    slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    intercept = (sy - slope * sx) / n;
    for (const auto &[p, r] : memory) worst = std::max(worst, std::abs(r - (slope * p + intercept)));
  }
  out << "\nresult: " << s.scans << " scans, " << s.scanPoints << " points kept, " << s.pointsDrawn << " of them drawn (one per "
      << options.pointVoxel * 100 << " cm voxel; 0: all), " << s.wallQuads << " wall quads (" << s.wallQuadsSkipped
      << " skipped: wall already there), " << s.chunks << " chunks\n";
  out << QString::asprintf("frame time over the run (%zu frames): median %.2f ms, 99th percentile %.2f ms, max %.2f ms\n",
                           all.size(), percentile(all, 0.5), percentile(all, 0.99), percentile(all, 1.0));
  out << QString::asprintf(
      "CPU time per frame, all threads (independent of the machine's load): median %.2f ms, 99th percentile %.2f ms\n",
      percentile(cpu, 0.5), percentile(cpu, 0.99));
  out << QString::asprintf("frame time with all %ld points, no new data (%d frames): median %.2f ms, 99th percentile %.2f ms\n",
                           s.scanPoints, idleFrames, percentile(idle, 0.5), percentile(idle, 0.99));
  out << QString::asprintf(
      "memory: RSS %.1f MiB at start, %.1f MiB at the end; %.1f bytes per point "
      "(least squares over the minutes, worst deviation %.1f MiB); "
      "%d frames without new data changed RSS by %+ld KiB\n",
      rssStart / 1024.0, rssAfterIdle / 1024.0, slope * 1024.0, worst / 1024.0, idleFrames, rssAfterIdle - rssBeforeIdle);
  const bool ok = percentile(all, 0.5) < 33.0;
  out << "target median < 33 ms: " << (ok ? "met" : "NOT met") << "\n";
  return 0;
}
