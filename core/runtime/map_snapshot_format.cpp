#include "runtime/map_snapshot_format.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>
#include <limits>

namespace cairn::runtime::map_snapshot {

namespace {

QJsonValue number(double v) { return std::isfinite(v) ? QJsonValue(v) : QJsonValue(QJsonValue::Null); }
double numberOf(const QJsonValue &v) { return v.isDouble() ? v.toDouble() : std::numeric_limits<double>::quiet_NaN(); }

template <typename Matrix>
QJsonArray values(const Matrix &m) {
  QJsonArray a;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) a.append(number(m(r, c)));
  return a;
}

// Fills a fixed-size matrix row-major; false when the array has another length.
template <typename Matrix>
bool fill(const QJsonValue &v, Matrix &m) {
  const QJsonArray a = v.toArray();
  if (a.size() != m.rows() * m.cols()) return false;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) m(r, c) = numberOf(a[r * m.cols() + c]);
  return true;
}

QString compact(const QJsonDocument &d) { return QString::fromUtf8(d.toJson(QJsonDocument::Compact)); }

}  // namespace

MapSnapshotRow featuresRow(const slam::SlamSnapshot &s) {
  QJsonArray features;
  for (const auto &l : s.lines)
    features.append(QJsonObject{{"type", "line"},
                                {"id", l.id},
                                {"params", values(l.params)},
                                {"covariance", values(l.covariance)},
                                {"endpoints", QJsonArray{number(l.segment.a.x()), number(l.segment.a.y()),
                                                         number(l.segment.b.x()), number(l.segment.b.y())}},
                                {"observations", l.observations}});
  for (const auto &p : s.planes) {
    QJsonArray boundary;
    for (const Eigen::Vector3d &v : p.boundary)
      for (int i = 0; i < 3; ++i) boundary.append(number(v[i]));
    features.append(QJsonObject{{"type", "plane"},
                                {"id", p.id},
                                {"params", values(p.params)},
                                {"covariance", values(p.covariance)},
                                {"boundary", boundary},
                                {"observations", p.observations}});
  }
  for (const auto &p : s.points)
    features.append(QJsonObject{{"type", "point"},
                                {"id", p.id},
                                {"signature", p.signature},
                                {"position", values(p.position)},
                                {"covariance", values(p.covariance)},
                                {"observations", p.observations}});
  MapSnapshotRow row;
  row.kind = QLatin1String(kFeaturesKind);
  row.featureCount = features.size();
  row.featuresJson = compact(QJsonDocument(features));
  return row;
}

MapSnapshotRow gridRow(const maps::OccupancyGrid &g) {
  const QJsonObject geometry{{"cols", g.cols()},
                             {"rows", g.rows()},
                             {"cell_width", g.cellWidth()},
                             {"cell_height", g.cellHeight()},
                             {"origin", QJsonArray{g.origin().x, g.origin().y}},
                             {"extent", QJsonArray{g.extentWidth(), g.extentHeight()}},
                             {"encoding", "qcompress-int8"}};
  static_assert(sizeof(maps::CellState) == 1, "one signed byte a cell");
  const QByteArray raw(reinterpret_cast<const char *>(g.cells().data()), static_cast<qsizetype>(g.cells().size()));
  MapSnapshotRow row;
  row.kind = QLatin1String(kGridKind);
  row.featureCount = static_cast<qint64>(g.count(maps::CellState::Occupied));
  row.featuresJson = compact(QJsonDocument(geometry));
  row.cells = qCompress(raw);
  return row;
}

std::optional<slam::SlamSnapshot> featuresOf(const QString &json, QString *error) {
  auto fail = [error](const QString &why) -> std::optional<slam::SlamSnapshot> {
    if (error) *error = why;
    return std::nullopt;
  };
  QJsonParseError parse;
  const QJsonDocument d = QJsonDocument::fromJson(json.toUtf8(), &parse);
  if (!d.isArray()) return fail(QStringLiteral("features_json is not a JSON array: %1").arg(parse.errorString()));
  slam::SlamSnapshot s;
  const QJsonArray features = d.array();
  for (qsizetype i = 0; i < features.size(); ++i) {
    const QJsonObject f = features[i].toObject();
    const QString type = f.value("type").toString();
    bool ok = false;
    if (type == QLatin1String("line")) {
      slam::SlamSnapshot::Line l;
      Eigen::Vector4d ends;
      ok = fill(f.value("params"), l.params) && fill(f.value("covariance"), l.covariance) && fill(f.value("endpoints"), ends);
      l.segment.a = ends.head<2>();
      l.segment.b = ends.tail<2>();
      l.id = f.value("id").toInt();
      l.observations = f.value("observations").toInt();
      s.lines.push_back(l);
    } else if (type == QLatin1String("plane")) {
      slam::SlamSnapshot::Plane p;
      const QJsonArray b = f.value("boundary").toArray();
      ok = fill(f.value("params"), p.params) && fill(f.value("covariance"), p.covariance) && b.size() % 3 == 0;
      for (qsizetype k = 0; ok && k < b.size(); k += 3)
        p.boundary.emplace_back(numberOf(b[k]), numberOf(b[k + 1]), numberOf(b[k + 2]));
      p.id = f.value("id").toInt();
      p.observations = f.value("observations").toInt();
      s.planes.push_back(std::move(p));
    } else if (type == QLatin1String("point")) {
      slam::SlamSnapshot::Point p;
      ok = fill(f.value("position"), p.position) && fill(f.value("covariance"), p.covariance);
      p.id = f.value("id").toInt();
      p.signature = f.value("signature").toInt(-1);
      p.observations = f.value("observations").toInt();
      s.points.push_back(p);
    }
    if (!ok) return fail(QStringLiteral("feature %1 (type '%2') does not have the map_snapshots format").arg(i).arg(type));
  }
  return s;
}

std::optional<maps::OccupancyGrid> gridOf(const QString &json, const QByteArray &cells, QString *error) {
  auto fail = [error](const QString &why) -> std::optional<maps::OccupancyGrid> {
    if (error) *error = why;
    return std::nullopt;
  };
  const QJsonObject g = QJsonDocument::fromJson(json.toUtf8()).object();
  if (g.value("encoding").toString() != QLatin1String("qcompress-int8"))
    return fail(QStringLiteral("the grid's encoding is '%1', not qcompress-int8").arg(g.value("encoding").toString()));
  const int cols = g.value("cols").toInt(-1), rows = g.value("rows").toInt(-1);
  const double w = g.value("cell_width").toDouble(), h = g.value("cell_height").toDouble();
  const QJsonArray origin = g.value("origin").toArray(), extent = g.value("extent").toArray();
  if (cols < 0 || rows < 0 || !(w > 0) || !(h > 0) || origin.size() != 2 || extent.size() != 2)
    return fail(QStringLiteral("the grid's geometry is incomplete: %1").arg(json));
  const QByteArray raw = qUncompress(cells);
  if (raw.size() != qsizetype(cols) * rows)
    return fail(QStringLiteral("the grid has %1 cells, not %2 × %3").arg(raw.size()).arg(cols).arg(rows));
  maps::OccupancyGrid grid(cols, rows, w, h, {origin[0].toDouble(), origin[1].toDouble()});
  grid.setExtent(extent[0].toDouble(), extent[1].toDouble());
  for (qsizetype i = 0; i < raw.size(); ++i) {
    const auto v = static_cast<signed char>(raw[i]);
    if (v < -1 || v > 1) return fail(QStringLiteral("cell %1 holds %2, not -1, 0 or 1").arg(i).arg(int(v)));
    grid.cells()[std::size_t(i)] = static_cast<maps::CellState>(v);
  }
  return grid;
}

}  // namespace cairn::runtime::map_snapshot
