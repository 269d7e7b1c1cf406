#pragma once
// The shared datasets as tests read them: where they are (CAIRN_DATA, else the shared
// folder), and an MRCLAM dataset cut to its first seconds so a test imports it quickly.
// A test that needs them skips, saying so, when they are absent.

#include <QByteArray>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QString>

namespace cairn::testing {

inline QString datasetDir() {
  const QString env = qEnvironmentVariable("CAIRN_DATA");
  return env.isEmpty() ? QStringLiteral("/work/shared/data") : env;
}

/// The first time in a whitespace-separated data file (comments skipped), 0 if none.
inline double firstDatasetTime(const QString &path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return 0;
  while (!f.atEnd()) {
    const QByteArray text = f.readLine().trimmed();
    if (!text.isEmpty() && !text.startsWith('#')) return text.simplified().split(' ').front().toDouble();
  }
  return 0;
}

/// Copies the MRCLAM files of `from` into `to`, keeping only the robots' rows before `endS`.
inline bool sliceMrclam(const QString &from, const QString &to, double endS) {
  for (const QFileInfo &info : QDir(from).entryInfoList({QStringLiteral("*.dat")}, QDir::Files)) {
    QFile in(info.filePath()), out(to + QLatin1Char('/') + info.fileName());
    if (!in.open(QIODevice::ReadOnly) || !out.open(QIODevice::WriteOnly)) return false;
    const bool timed = info.fileName().startsWith(QLatin1String("Robot"));
    while (!in.atEnd()) {
      const QByteArray line = in.readLine();
      const QByteArray text = line.trimmed();
      if (timed && !text.isEmpty() && !text.startsWith('#') && text.split('\t').front().trimmed().toDouble() >= endS) break;
      out.write(line);
    }
  }
  return true;
}

}  // namespace cairn::testing
