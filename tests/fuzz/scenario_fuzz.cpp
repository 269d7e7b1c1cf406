// Arbitrary bytes as a scenario file through loadScenario. A scenario that loads must hold
// what the format promises: an existing world, a positive duration, 1–32 robots with
// distinct ids in 1–255, finite poses and headings, at most 250 waypoints, known sensors.
// A refusal names the file.
#include "fuzz/scenario_fuzz.h"

#include "runtime/scenario.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSet>
#include <QTemporaryDir>

#include <cmath>
#include <cstdlib>

using namespace cairn::runtime;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

bool isFiniteNumber(double v) { return std::isfinite(v); }

// SCRATCH/scenarios/ for the input, SCRATCH/maps → resources/maps; made once per process.
const QString &scenarioPath() {
  static QTemporaryDir dir;
  static const QString path = [] {
    check(dir.isValid() && QDir(dir.path()).mkdir(QStringLiteral("scenarios")));
    check(QFile::link(QStringLiteral(CAIRN_SOURCE_DIR "/resources/maps"), dir.filePath(QStringLiteral("maps"))));
    return dir.filePath(QStringLiteral("scenarios/fuzz.json"));
  }();
  return path;
}

}  // namespace

int cairnFuzzScenario(const uint8_t *data, size_t size) {
  const QString &path = scenarioPath();
  {
    QFile f(path);
    check(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    check(f.write(reinterpret_cast<const char *>(data), static_cast<qint64>(size)) == static_cast<qint64>(size));
  }
  QString error;
  const std::optional<Scenario> s = loadScenario(path, &error);
  if (!s) {
    check(error.startsWith(QFileInfo(path).absoluteFilePath() + QStringLiteral(": ")));
    return 0;
  }
  check(error.isEmpty());
  check(QFileInfo(s->worldPath).isAbsolute() && QFileInfo(s->worldPath).isFile());
  check(s->wallsPath.isEmpty() || QFileInfo(s->wallsPath).isFile());
  check(isFiniteNumber(s->duration) && s->duration > 0);
  check(!s->robots.isEmpty() && s->robots.size() <= 32);
  QSet<int> ids;
  for (const ScenarioRobot &r : s->robots) {
    check(r.id >= 1 && r.id <= 255 && !ids.contains(r.id));
    ids.insert(r.id);
    check(s->robot(r.id) == &r);
    check(isFiniteNumber(r.x) && isFiniteNumber(r.y) && isFiniteNumber(r.theta));
    check(!r.wheelError || (isFiniteNumber(*r.wheelError) && std::abs(*r.wheelError) <= 0.2));
    check(r.tour.size() <= 250);
    for (const ScenarioWaypoint &w : r.tour) check(isFiniteNumber(w.x) && isFiniteNumber(w.y) && isFiniteNumber(w.theta));
    for (const QString &sensor : r.sensors) check(scenarioSensorNames().contains(sensor) && r.sensors.count(sensor) == 1);
    // The vision options only with the sensor, within what cairn-robot --vision takes.
    if (r.vision)
      check(r.sensors.contains(QStringLiteral("vision")) && r.vision->rateHz > 0 && r.vision->rateHz <= 50 &&
            r.vision->latency >= 0 && r.vision->latency <= 10 && r.vision->sigmaDeg >= 0 && r.vision->sigmaDeg <= 90 &&
            r.vision->boundDeg >= 0 && r.vision->boundDeg <= 180 && r.vision->dropout >= 0 && r.vision->dropout <= 1);
  }
  for (const Scenario::Landmark &l : s->landmarks) check(isFiniteNumber(l.x) && isFiniteNumber(l.y));
  return 0;
}
