#include "fleet/model_file_probe.h"

#include <QFile>
#include <QFileInfo>
#include <QList>

#include <cstring>

namespace cairn {

QString ModelProbe::summary() const {
  if (!ok()) return error;
  return QStringLiteral("%1: %2 vertices, %3 faces").arg(format).arg(vertices).arg(faces);
}

namespace {

ModelProbe failed(const QString &path, const QString &why) {
  ModelProbe p;
  p.error = QStringLiteral("%1: %2").arg(QFileInfo(path).fileName(), why);
  return p;
}

ModelProbe probeObj(const QString &path, const QByteArray &data) {
  ModelProbe p;
  p.format = QStringLiteral("OBJ");
  int lineNo = 0;
  for (const QByteArray &raw : data.split('\n')) {
    ++lineNo;
    const QByteArray line = raw.trimmed();
    if (line.startsWith("v ")) {
      const QList<QByteArray> parts = line.mid(2).simplified().split(' ');
      bool ok = parts.size() >= 3;
      for (int i = 0; ok && i < 3; ++i) parts[i].toDouble(&ok);
      if (!ok)
        return failed(path,
                      QStringLiteral("line %1: a vertex needs three numbers: '%2'").arg(lineNo).arg(QString::fromUtf8(line)));
      ++p.vertices;
    } else if (line.startsWith("f ")) {
      const QList<QByteArray> parts = line.mid(2).simplified().split(' ');
      if (parts.size() < 3) return failed(path, QStringLiteral("line %1: a face needs at least three vertices").arg(lineNo));
      for (const QByteArray &corner : parts) {
        bool ok = false;
        const qint64 index = corner.split('/').first().toLongLong(&ok);
        // 1-based; negative indices count back from the last vertex read so far.
        if (!ok || index == 0 || index > p.vertices || -index > p.vertices)
          return failed(path, QStringLiteral("line %1: face corner '%2' names no vertex read so far (%3 vertices)")
                                  .arg(lineNo)
                                  .arg(QString::fromUtf8(corner))
                                  .arg(p.vertices));
      }
      ++p.faces;
    }
  }
  if (p.vertices == 0 || p.faces == 0) return failed(path, QStringLiteral("no vertices or no faces: not an OBJ model"));
  return p;
}

ModelProbe probeStl(const QString &path, const QByteArray &data) {
  ModelProbe p;
  if (data.size() >= 84) {
    quint32 triangles = 0;
    std::memcpy(&triangles, data.constData() + 80, 4);  // little-endian on every host Cairn builds for
    if (data.size() == 84 + qint64(triangles) * 50) {
      p.format = QStringLiteral("STL (binary)");
      p.faces = triangles;
      p.vertices = qint64(triangles) * 3;
      if (!triangles) return failed(path, QStringLiteral("the binary STL holds no triangles"));
      return p;
    }
  }
  if (!data.trimmed().startsWith("solid"))
    return failed(path, QStringLiteral("neither ASCII STL (starts with 'solid') nor binary STL (84 + 50 × N bytes; file has %1)")
                            .arg(data.size()));
  p.format = QStringLiteral("STL (ASCII)");
  int lineNo = 0, cornersInFacet = 0;
  for (const QByteArray &raw : data.split('\n')) {
    ++lineNo;
    const QByteArray line = raw.simplified();
    if (line.startsWith("facet")) {
      cornersInFacet = 0;
    } else if (line.startsWith("vertex")) {
      const QList<QByteArray> parts = line.split(' ');
      bool ok = parts.size() == 4;
      for (int i = 1; ok && i < 4; ++i) parts[i].toDouble(&ok);
      if (!ok) return failed(path, QStringLiteral("line %1: a vertex needs three numbers").arg(lineNo));
      ++cornersInFacet;
      ++p.vertices;
    } else if (line.startsWith("endfacet")) {
      if (cornersInFacet != 3)
        return failed(path, QStringLiteral("line %1: a facet has %2 vertices, not 3").arg(lineNo).arg(cornersInFacet));
      ++p.faces;
    }
  }
  if (!p.faces) return failed(path, QStringLiteral("the ASCII STL holds no facets"));
  return p;
}

qint64 plyTypeSize(const QByteArray &type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

ModelProbe probePly(const QString &path, const QByteArray &data) {
  ModelProbe p;
  const qsizetype headerEnd = data.indexOf("end_header");
  if (!data.startsWith("ply") || headerEnd < 0) return failed(path, QStringLiteral("no PLY header ('ply' … 'end_header')"));
  const qsizetype bodyStart = data.indexOf('\n', headerEnd) + 1;
  QByteArray format;
  struct Element {
    QByteArray name;
    qint64 count = 0;
    qint64 fixedSize = 0;  ///< bytes per record in binary, when no list property
    bool hasList = false;
  };
  QList<Element> elements;
  int lineNo = 0;
  for (const QByteArray &raw : data.left(headerEnd).split('\n')) {
    ++lineNo;
    const QList<QByteArray> w = raw.simplified().split(' ');
    if (w.first() == "format" && w.size() >= 2) {
      format = w[1];
    } else if (w.first() == "element" && w.size() == 3) {
      bool ok = false;
      elements.append({w[1], w[2].toLongLong(&ok), 0, false});
      if (!ok || elements.last().count < 0)
        return failed(path, QStringLiteral("header line %1: bad element count '%2'").arg(lineNo).arg(QString::fromUtf8(w[2])));
    } else if (w.first() == "property") {
      if (elements.isEmpty()) return failed(path, QStringLiteral("header line %1: a property before any element").arg(lineNo));
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5 || !plyTypeSize(w[2]) || !plyTypeSize(w[3]))
          return failed(path, QStringLiteral("header line %1: bad list property").arg(lineNo));
        elements.last().hasList = true;
      } else {
        const qint64 size = w.size() == 3 ? plyTypeSize(w[1]) : 0;
        if (!size) return failed(path, QStringLiteral("header line %1: unknown property type").arg(lineNo));
        elements.last().fixedSize += size;
      }
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    return failed(path, QStringLiteral("unknown PLY format '%1'").arg(QString::fromUtf8(format)));
  p.format = QStringLiteral("PLY (%1)").arg(QString::fromUtf8(format));
  qint64 records = 0;
  for (const Element &e : elements) {
    records += e.count;
    if (e.name == "vertex") p.vertices = e.count;
    if (e.name == "face") p.faces = e.count;
  }
  if (!p.vertices) return failed(path, QStringLiteral("the PLY header declares no vertices"));
  const QByteArray body = data.mid(bodyStart);
  if (format == "ascii") {
    const qint64 lines = body.trimmed().isEmpty() ? 0 : body.trimmed().count('\n') + 1;
    if (lines < records)
      return failed(
          path, QStringLiteral("the header declares %1 records but the file holds %2 lines: truncated").arg(records).arg(lines));
  } else {
    qint64 least = 0;  // list properties take at least their count byte(s); fixed parts are exact
    for (const Element &e : elements) least += e.count * (e.fixedSize + (e.hasList ? 1 : 0));
    if (body.size() < least)
      return failed(
          path,
          QStringLiteral("the header needs at least %1 bytes of data, the file has %2: truncated").arg(least).arg(body.size()));
  }
  return p;
}

}  // namespace

ModelProbe probeModelFile(const QString &path) {
  if (path.isEmpty()) return failed(path, QStringLiteral("no model file given"));
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return failed(path, QStringLiteral("cannot open: %1").arg(file.errorString()));
  constexpr qint64 kMaxBytes = 256ll << 20;
  if (file.size() > kMaxBytes) return failed(path, QStringLiteral("%1 MB is too large for a robot model").arg(file.size() >> 20));
  const QByteArray data = file.readAll();
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix == QLatin1String("obj")) return probeObj(path, data);
  if (suffix == QLatin1String("stl")) return probeStl(path, data);
  if (suffix == QLatin1String("ply")) return probePly(path, data);
  return failed(path, QStringLiteral("'.%1' is not a model format Cairn reads (OBJ, STL, PLY)").arg(suffix));
}

}  // namespace cairn
