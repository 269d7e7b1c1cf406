#include "eval/run_report.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QString>

#include <cmath>

namespace cairn::eval {

namespace {

QJsonValue number(double v) { return std::isfinite(v) ? QJsonValue(v) : QJsonValue(); }

double rounded(double v, double scale) { return std::round(v * scale) / scale; }

double r4(double v) { return rounded(v, 1e4); }

QString text(const std::string &s) { return QString::fromStdString(s); }

template <typename Map>
QJsonObject countsJson(const Map &counts) {
  QJsonObject o;
  for (const auto &[name, count] : counts) o.insert(text(name), qint64(count));
  return o;
}

QJsonArray trajectoryJson(const RobotFigures &f, bool withTrajectories) {
  QJsonArray a;
  if (withTrajectories)
    for (const auto &p : f.trajectory) a.append(QJsonArray{rounded(p[0], 1e3), r4(p[1]), r4(p[2]), r4(p[3])});
  return a;
}

QJsonObject robotJson(const RobotFigures &f, ReportSource source, bool withTrajectories) {
  QJsonObject o{{"ate_rmse", number(f.ateRmse)},
                {"ate_rmse_unaligned", number(f.ateRmseUnaligned)},
                {"rpe", number(f.rpe)},
                {"dead_reckoning_ate_rmse", number(f.deadReckoningAteRmse)},
                {"nees_mean", number(f.neesMean)},
                {"nees_share_above_bound", number(f.neesShareAbove)},
                {"nees_share_below_bound", number(f.neesShareBelow)},
                {"nees_bounds_95", QJsonArray{r4(neesBounds95().low), r4(neesBounds95().high)}},
                {"trajectory", trajectoryJson(f, withTrajectories)}};
  if (source == ReportSource::Dataset) return o;
  QJsonArray arrivals;
  for (const Arrival &a : f.arrivals)
    arrivals.append(QJsonObject{{"index", a.index}, {"time_s", rounded(a.time, 1e3)}, {"error_m", r4(a.error)}});
  const QJsonObject driven{{"dead_reckoning_ate_rmse_unaligned", number(f.deadReckoningAteUnaligned)},
                           {"distance_m", number(f.distance)},
                           {"samples", f.samples},
                           {"tour_sent", f.tourSent},
                           {"waypoints", f.waypoints},
                           {"waypoints_reached", f.waypointsReached},
                           {"tour_finished", f.tourFinished},
                           {"waypoint_uploads", f.uploads},
                           {"waypoint_error_mean", number(f.waypointErrorMean)},
                           {"waypoint_error_max", number(f.waypointErrorMax)},
                           {"final_goal_distance_m", number(f.finalGoalDistance)},
                           {"arrivals", arrivals}};
  for (auto it = driven.begin(); it != driven.end(); ++it) o.insert(it.key(), it.value());
  if (!f.motion.empty()) o.insert("motion", text(f.motion));
  if (!f.motionCounters.empty()) o.insert("motion_counters", countsJson(f.motionCounters));
  return o;
}

QJsonObject mapJson(const MapFigures &m) {
  if (m.wallsFile.empty()) return QJsonObject{{"lines", m.lines}, {"walls_file", QJsonValue()}};
  QJsonArray pairs, features;
  for (const auto &[a, b] : m.duplicatePairs) pairs.append(QJsonArray{a, b});
  for (const MapLine &l : m.lineFeatures)
    features.append(QJsonArray{l.id, r4(l.rho), r4(l.alpha), r4(l.a.x()), r4(l.a.y()), r4(l.b.x()), r4(l.b.y()), l.observations});
  QJsonArray seenWalls;
  for (const int w : m.seenWalls) seenWalls.append(w);
  return QJsonObject{{"walls_file", text(m.wallsFile)},
                     {"seen_walls", seenWalls},
                     {"duplicate_pairs", pairs},
                     {"line_features", features},
                     {"lines", m.lines},
                     {"matched_lines", m.matchedLines},
                     {"spurious_lines", m.spuriousLines},
                     {"duplicates", m.duplicates},
                     {"walls", m.walls},
                     {"walls_seen", m.wallsSeen},
                     {"walls_mapped", m.wallsMapped},
                     {"missed_walls", m.missedWalls},
                     {"line_rmse", number(m.lineRmse)},
                     {"angle_rmse_deg", number(m.angleRmseDeg)},
                     {"match_distance_m", m.matchDistance},
                     {"match_angle_deg", m.matchAngleDeg}};
}

QJsonObject landmarksJson(const LandmarkFigures &l, ReportSource source) {
  if (source == ReportSource::Dataset) return QJsonObject{{"rmse", number(l.rmse)}, {"count", l.mapped}};
  if (l.file.empty()) return QJsonObject{{"file", QJsonValue()}, {"points", l.points}};
  QJsonArray pairs;  // id, true x, y, mapped x, y, error, observations
  for (const auto &p : l.pairs)
    pairs.append(QJsonArray{p.id, r4(p.truth.x()), r4(p.truth.y()), r4(p.mapped.x()), r4(p.mapped.y()),
                            r4((p.mapped - p.truth).norm()), p.observations});
  return QJsonObject{{"file", text(l.file)},
                     {"landmarks", l.landmarks},
                     {"seen", l.seen},
                     {"points", l.points},
                     {"mapped", l.mapped},
                     {"missed", l.missed},
                     {"spurious", l.spurious},
                     {"duplicates", l.duplicates},
                     {"rmse", number(l.rmse)},
                     {"max_error_m", number(l.maxError)},
                     {"match_distance_m", l.matchDistance},
                     {"pairs", pairs}};
}

QJsonObject featuresJson(const FeatureCounts &f) {
  QJsonObject o{{"lines", f.lines}, {"planes", f.planes}, {"points", f.points}, {"duplicates", f.duplicates}};
  if (f.tentative) o.insert("tentative", *f.tentative);
  return o;
}

QJsonObject timingJson(const RunReport &r) {
  QJsonObject o{{"wall_s", number(r.wallSeconds)}, {"update_us_mean", number(r.updateMicrosMean)}};
  if (r.processTimes) {
    o.insert("cpu_s", r.processTimes->cpuSeconds);
    o.insert("robot_cpu_s", r.processTimes->robotCpuSeconds);
    o.insert("slam_observe_cpu_s", r.processTimes->observeCpuSeconds);
  }
  return o;
}

QJsonObject diagnosticsJson(const RunReport &r) {
  QJsonObject o = countsJson(r.totals);
  if (!r.mode.empty()) o.insert("mode", text(r.mode));
  o.insert("recoveries", qint64(r.recoveries));
  o.insert("consistency_failures", qint64(r.consistencyFailures));
  o.insert("rejected", countsJson(r.rejected));
  if (!r.counters.empty()) o.insert("counters", countsJson(r.counters));
  if (r.problems) {
    o.insert("problems", r.problems->first);
    o.insert("last_problem", text(r.problems->second));
  }
  return o;
}

}  // namespace

void setSlamErrors(RobotFigures &figures, const TrajectoryErrors &slam) {
  figures.ateRmse = slam.ateAligned;
  figures.ateRmseUnaligned = slam.ateUnaligned;
  figures.rpe = slam.rpe;
  figures.neesMean = slam.neesMean;
  figures.neesShareAbove = slam.neesShareAbove;
  figures.neesShareBelow = slam.neesShareBelow;
  figures.samples = slam.samples;
}

QJsonObject reportJson(const RunReport &r, bool withTrajectories) {
  QJsonObject robots;
  for (const auto &[id, f] : r.robots) robots.insert(QString::number(id), robotJson(f, r.source, withTrajectories));
  QJsonObject j = r.context;
  if (!r.motion.empty()) j.insert("motion", text(r.motion));
  j.insert("robots", robots);
  j.insert("landmarks", landmarksJson(r.landmarks, r.source));
  j.insert("features", featuresJson(r.features));
  j.insert("timing", timingJson(r));
  j.insert("diagnostics", diagnosticsJson(r));
  if (r.source == ReportSource::Scenario) j.insert("map", mapJson(r.map));
  if (const auto &g = r.grid)
    j.insert("grid", QJsonObject{{"resolution", g->resolution},
                                 {"reference_cells", qint64(g->referenceCells)},
                                 {"seen", qint64(g->seen)},
                                 {"agreeing", qint64(g->agreeing)},
                                 {"seen_share", g->seenShare()},
                                 {"agreement", g->agreement()},
                                 {"walls_found", g->wallsFound()},
                                 {"scans", qint64(g->scans)},
                                 {"jumps", qint64(g->jumps)},
                                 {"scans_reinserted", qint64(g->scansReinserted)}});
  return j;
}

QByteArray reportText(const RunReport &report, bool withTrajectories) {
  return QJsonDocument(reportJson(report, withTrajectories)).toJson(QJsonDocument::Indented);
}

bool writeReport(const RunReport &report, const QString &path, bool withTrajectories, QString *error) {
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    *error = QStringLiteral("cannot write %1: %2").arg(path, file.errorString());
    return false;
  }
  file.write(reportText(report, withTrajectories));
  return true;
}

}  // namespace cairn::eval
