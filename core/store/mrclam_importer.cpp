#include "store/mrclam_importer.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QHash>
#include <QRegularExpression>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

#include <algorithm>
#include <cmath>
#include <functional>

namespace cairn {

namespace {

// Reads a MRCLAM table: '#' comment lines, then rows of `columns` numbers separated by
// whitespace. Calls `row` for each; stops with "FILE:LINE: …" at the first bad line.
// `timed`: the first column is a time, checked by TimeOrder (finite, plausible, in order).
QString readTable(const QString &path, int columns, const std::function<QString(const double *)> &row, bool timed = true) {
  TimeOrder times;
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly | QIODevice::Text))
    return QStringLiteral("%1: cannot open: %2").arg(path, file.errorString());
  double values[8];
  qint64 lineNo = 0;
  while (!file.atEnd()) {
    const QByteArray line = file.readLine();
    ++lineNo;
    const QByteArray text = line.trimmed();
    if (text.isEmpty() || text.startsWith('#')) continue;
    const QList<QByteArray> parts = text.simplified().split(' ');
    if (parts.size() != columns)
      return QStringLiteral("%1:%2: expected %3 numbers, found %4: '%5'")
          .arg(path)
          .arg(lineNo)
          .arg(columns)
          .arg(parts.size())
          .arg(QString::fromUtf8(text.left(80)));
    for (int i = 0; i < columns; ++i) {
      bool ok = false;
      values[i] = parts[i].toDouble(&ok);
      if (!ok || !std::isfinite(values[i]))  // "nan" and "inf" parse, and reach no column
        return QStringLiteral("%1:%2: '%3' is not a finite number")
            .arg(path)
            .arg(lineNo)
            .arg(QString::fromUtf8(parts[i].left(40)));
    }
    if (timed)
      if (QString error = times.check(values[0]); !error.isEmpty())
        return QStringLiteral("%1:%2: %3").arg(path).arg(lineNo).arg(error);
    if (QString error = row(values); !error.isEmpty()) return QStringLiteral("%1:%2: %3").arg(path).arg(lineNo).arg(error);
  }
  if (file.error() != QFileDevice::NoError) return QStringLiteral("%1: read error: %2").arg(path, file.errorString());
  return {};
}

}  // namespace

ImportSummary MrclamImporter::run(const QString &dir, const QString &sessionName) {
  return DatasetImport::run(connection_, QStringLiteral("mrclam"),
                            [&](DatasetImport &import) { return importAll(dir, sessionName, import); });
}

// The robots are 1..N, N the highest number any RobotN_*.dat names; each must have all
// three of its files. A missing one is an error naming it rather than a robot (and every
// robot after it) silently left out.
QString MrclamImporter::checkFolder(const QDir &dir, const QString &dirPath, int &robotCount) {
  if (!dir.exists()) return QStringLiteral("%1: no such folder").arg(dirPath);
  for (const char *name : {"Barcodes.dat", "Landmark_Groundtruth.dat"})
    if (!dir.exists(QLatin1String(name)))
      return QStringLiteral("%1 is not a MRCLAM dataset folder: %2 is missing").arg(dirPath, QLatin1String(name));
  static const QRegularExpression robotFile(QStringLiteral("^Robot([0-9]+)_(Odometry|Measurement|Groundtruth)\\.dat$"));
  robotCount = 0;
  for (const QString &file : dir.entryList(QDir::Files)) {
    const QRegularExpressionMatch m = robotFile.match(file);
    if (m.hasMatch()) robotCount = std::max(robotCount, std::min(m.captured(1).toInt(), 1000));
  }
  if (robotCount == 0) return QStringLiteral("%1 is not a MRCLAM dataset folder: Robot1_Odometry.dat is missing").arg(dirPath);
  for (int n = 1; n <= robotCount; ++n)
    for (const char *kind : {"Odometry", "Measurement", "Groundtruth"}) {
      const QString name = QStringLiteral("Robot%1_%2.dat").arg(n).arg(QLatin1String(kind));
      if (!dir.exists(name))
        return QStringLiteral(
                   "%1: %2 is missing (the folder has files of robots 1 to %3; each needs its Odometry, "
                   "Measurement and Groundtruth)")
            .arg(dirPath, name)
            .arg(robotCount);
    }
  return {};
}

// Robots are subjects 1..robotCount, with that radio ID in the raw packets.
QString MrclamImporter::addRobots(int robotCount, DatasetImport &import, QHash<int, DatasetRobot> &robots) {
  const ProtocolLayoutPtr layout = datasetLayout(QStringLiteral("mrclam-robot"));
  for (int n = 1; n <= robotCount; ++n) {
    RobotRecord record;
    record.name = QStringLiteral("mrclam robot %1").arg(n);
    record.networkId = n;
    DatasetRobot robot;
    if (QString error = import.addRobot(record, layout,
                                        {{QStringLiteral("odometry"), QStringLiteral("odometry")},
                                         {QStringLiteral("range_bearing"), QStringLiteral("camera")}},
                                        &robot);
        !error.isEmpty())
      return error;
    robots.insert(n, robot);
  }
  return {};
}

// Barcodes name every subject (robots and landmarks); the measurements name barcodes.
QString MrclamImporter::importBarcodes(const QDir &dir, const QHash<int, DatasetRobot> &robots, DatasetImport &import,
                                       QHash<qint64, qint64> &subjectOfBarcode) {
  const qint64 sessionId = import.sessionId();
  QSqlQuery barcodeInsert(connection_.database());
  barcodeInsert.prepare(QStringLiteral("INSERT INTO barcodes (session_id, subject, barcode, robot_id) VALUES (?, ?, ?, ?)"));
  return readTable(
      dir.filePath(QStringLiteral("Barcodes.dat")), 2,
      [&](const double *v) -> QString {
        const auto subject = static_cast<qint64>(v[0]), barcode = static_cast<qint64>(v[1]);
        subjectOfBarcode.insert(barcode, subject);
        barcodeInsert.bindValue(0, sessionId);
        barcodeInsert.bindValue(1, subject);
        barcodeInsert.bindValue(2, barcode);
        barcodeInsert.bindValue(3, robots.contains(static_cast<int>(subject)) ? QVariant(robots[static_cast<int>(subject)].id)
                                                                              : QVariant(QMetaType(QMetaType::LongLong)));
        if (!barcodeInsert.exec()) return barcodeInsert.lastError().text();
        import.counted(QStringLiteral("barcodes"));
        return {};
      },
      false);
}

QString MrclamImporter::importLandmarks(const QDir &dir, DatasetImport &import) {
  const qint64 sessionId = import.sessionId();
  QSqlQuery landmarkInsert(connection_.database());
  landmarkInsert.prepare(
      QStringLiteral("INSERT INTO reference_landmarks (session_id, subject, x, y, x_std, y_std) VALUES (?, ?, ?, ?, ?, ?)"));
  return readTable(
      dir.filePath(QStringLiteral("Landmark_Groundtruth.dat")), 5,
      [&](const double *v) -> QString {
        landmarkInsert.bindValue(0, sessionId);
        landmarkInsert.bindValue(1, static_cast<qint64>(v[0]));
        for (int i = 1; i < 5; ++i) landmarkInsert.bindValue(i + 1, v[i]);
        if (!landmarkInsert.exec()) return landmarkInsert.lastError().text();
        import.counted(QStringLiteral("reference_landmarks"));
        return {};
      },
      false);
}

// Robot n's odometry, measurements and ground truth (checkFolder saw all three).
QString MrclamImporter::importRobotLogs(const QDir &dir, int n, const DatasetRobot &robot,
                                        const QHash<qint64, qint64> &subjectOfBarcode, DatasetImport &import) {
  const qint64 sessionId = import.sessionId();
  ReportBatch &batch = import.batch();
  const qint64 odometrySensor = robot.sensor(QStringLiteral("odometry")), camera = robot.sensor(QStringLiteral("range_bearing"));
  QString error = readTable(dir.filePath(QStringLiteral("Robot%1_Odometry.dat").arg(n)), 3, [&](const double *v) -> QString {
    OdometryRow r;
    r.stamp = {sessionId, robot.id, odometrySensor, v[0]};
    r.v = v[1];
    r.w = v[2];
    import.span(v[0]);
    batch.odometry.push_back(r);
    import.counted(QStringLiteral("odometry"));
    if (QString e = import.logReport(robot, "DeadReckoningData", {{"v", {r.v}}, {"w", {r.w}}}, v[0]); !e.isEmpty()) return e;
    return import.flushIfFull();
  });
  if (!error.isEmpty()) return error;
  const QString measurements = dir.filePath(QStringLiteral("Robot%1_Measurement.dat").arg(n));
  error = readTable(measurements, 4, [&](const double *v) -> QString {
    RangeBearingRow r;
    r.stamp = {sessionId, robot.id, camera, v[0]};
    r.barcode = static_cast<qint64>(v[1]);
    r.subject = subjectOfBarcode.value(r.barcode, 0);
    r.rangeM = v[2];
    r.bearingRad = v[3];
    import.span(v[0]);
    batch.rangeBearing.push_back(r);
    import.counted(QStringLiteral("range_bearing"));
    if (QString e = import.logReport(robot, "RangeBearingData",
                                     {{"barcode", {double(r.barcode)}},
                                      {"subject", {double(r.subject)}},
                                      {"range", {r.rangeM}},
                                      {"bearing", {r.bearingRad}}},
                                     v[0]);
        !e.isEmpty())
      return e;
    return import.flushIfFull();
  });
  if (!error.isEmpty()) return error;
  const QString truth = dir.filePath(QStringLiteral("Robot%1_Groundtruth.dat").arg(n));
  error = readTable(truth, 4, [&](const double *v) -> QString {
    PoseRow r;
    r.stamp = {sessionId, robot.id, 0, v[0]};
    r.x = v[1];
    r.y = v[2];
    r.theta = v[3];
    r.source = QStringLiteral("mrclam_groundtruth");
    import.span(v[0]);
    batch.referencePoses.push_back(std::move(r));
    import.counted(QStringLiteral("reference_poses"));
    return import.flushIfFull();
  });
  return error;
}

QString MrclamImporter::importAll(const QString &dirPath, const QString &sessionName, DatasetImport &import) {
  const QDir dir(dirPath);
  int robotCount = 0;
  if (QString error = checkFolder(dir, dirPath, robotCount); !error.isEmpty()) return error;

  const QString name = sessionName.isEmpty() ? QFileInfo(dir.absolutePath()).fileName() : sessionName;
  if (QString error =
          import.beginSession(name, QStringLiteral("mrclam"), QStringLiteral("imported from %1").arg(dir.absolutePath()));
      !error.isEmpty())
    return error;

  QHash<int, DatasetRobot> robots;
  if (QString error = addRobots(robotCount, import, robots); !error.isEmpty()) return error;
  QHash<qint64, qint64> subjectOfBarcode;
  if (QString error = importBarcodes(dir, robots, import, subjectOfBarcode); !error.isEmpty()) return error;
  if (QString error = importLandmarks(dir, import); !error.isEmpty()) return error;
  for (int n = 1; n <= robotCount; ++n)
    if (QString error = importRobotLogs(dir, n, robots[n], subjectOfBarcode, import); !error.isEmpty()) return error;
  return {};
}

}  // namespace cairn
