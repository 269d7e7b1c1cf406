// Line extraction on a synthetic plan with known walls (thick walls, a T junction, L
// corners, a door gap, a diagonal wall): every wall is recovered within 2 px and 1°,
// once. Plus the line-map XML: round trip and broken files.
#include "maps/line_extractor.h"
#include "maps/line_map_format.h"
#include "core/maps/test_helpers.h"

#include <QtTest>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

using namespace cairn::maps;
using namespace cairn::maps::testing;

namespace {

constexpr double kWallPx = 8.0;

struct Wall {
  cv::Point2d a, b;  // centre line, continuous pixel coordinates
};

// A wall as a filled rectangle around its centre line, reaching t/2 past both ends so
// walls meet in clean corners. Coordinates are continuous; OpenCV's vertex (i, j) is the
// centre of pixel (i, j), hence the −0.5, and shift = 4 keeps sub-pixel vertices.
void drawWall(cv::Mat &plan, const Wall &w) {
  const cv::Point2d d = (w.b - w.a) / cv::norm(w.b - w.a), n(-d.y, d.x);
  const double h = kWallPx / 2.0;
  const cv::Point2d corners[] = {w.a - h * d - h * n, w.b + h * d - h * n, w.b + h * d + h * n, w.a - h * d + h * n};
  std::vector<cv::Point> poly;
  for (const cv::Point2d &c : corners) poly.emplace_back(cvRound((c.x - 0.5) * 16), cvRound((c.y - 0.5) * 16));
  cv::fillConvexPoly(plan, poly, cv::Scalar(0), cv::LINE_8, 4);
}

const std::vector<Wall> &knownWalls() {
  static const std::vector<Wall> walls{
      {{60, 60}, {740, 60}},    {{740, 60}, {740, 540}},  {{740, 540}, {60, 540}}, {{60, 540}, {60, 60}},  // outer walls
      {{400, 60}, {400, 300}},                             // T junction at the top
      {{60, 300}, {250, 300}},  {{330, 300}, {400, 300}},  // wall with a door gap
      {{480, 380}, {680, 480}},                            // free-standing diagonal
  };
  return walls;
}

cv::Mat syntheticPlan() {
  cv::Mat plan(600, 800, CV_8UC1, cv::Scalar(255));
  for (const Wall &w : knownWalls()) drawWall(plan, w);
  return plan;
}

double angleBetweenDeg(cv::Point2d u, cv::Point2d v) {
  const double a = std::abs(std::atan2(u.x * v.y - u.y * v.x, u.dot(v))) * 180.0 / std::numbers::pi;
  return std::min(a, 180.0 - a);
}

struct Match {
  double maxOffsetPx;  // end points' distance from the true centre line
  double angleDeg;
  double startErrPx, endErrPx;  // along the wall, after ordering the end points
};

// Does segment s (pixels) lie on wall w, and how well?
std::optional<Match> matchWall(const Wall &w, cv::Point2d a, cv::Point2d b) {
  const cv::Point2d d = (w.b - w.a) / cv::norm(w.b - w.a), n(-d.y, d.x);
  const double angle = angleBetweenDeg(d, b - a);
  const double offA = std::abs(n.dot(a - w.a)), offB = std::abs(n.dot(b - w.a));
  double ta = d.dot(a - w.a), tb = d.dot(b - w.a);
  if (ta > tb) std::swap(ta, tb);
  const double length = cv::norm(w.b - w.a);
  if (angle > 5.0 || std::max(offA, offB) > 6.0 || tb < 0 || ta > length) return std::nullopt;
  return Match{std::max(offA, offB), angle, std::abs(ta), std::abs(tb - length)};
}

LineExtractionOptions scaled(double cmPerPixel) {
  LineExtractionOptions o;
  o.cmPerPixel = cmPerPixel;
  return o;
}

std::string readAll(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

class TestLineExtraction : public QObject {
  Q_OBJECT
 private slots:
  void everyWallRecoveredOnce() {
    const cv::Mat plan = syntheticPlan();
    LineExtractionOptions options;
    options.cmPerPixel = 2.0;
    const auto map = extractLineMap(plan, options);
    QVERIFY2(map.ok(), map.error().c_str());
    QCOMPARE(map->imageWidth(), 800);
    std::vector<int> matchesPerWall(knownWalls().size(), 0);
    double worstOffset = 0, worstAngle = 0;
    for (const LineMapSegment &s : map->segments()) {
      const PlanPixel pa = map->frameToPixel(s.start), pb = map->frameToPixel(s.end);
      const cv::Point2d a(pa.u, pa.v), b(pb.u, pb.v);
      // The stored (ρ, θ) must describe the stored end points.
      QVERIFY(std::abs(s.signedDistance(s.start)) < 1e-9 && std::abs(s.signedDistance(s.end)) < 1e-9);
      QVERIFY(s.rho >= 0);
      bool matched = false;
      for (std::size_t i = 0; i < knownWalls().size(); ++i) {
        const auto m = matchWall(knownWalls()[i], a, b);
        if (!m) continue;
        matched = true;
        ++matchesPerWall[i];
        worstOffset = std::max(worstOffset, m->maxOffsetPx);
        worstAngle = std::max(worstAngle, m->angleDeg);
        const QString what = QString("wall %1 as (%2,%3)-(%4,%5): offset %6 px, angle %7°, ends %8 / %9 px")
                                 .arg(i)
                                 .arg(a.x)
                                 .arg(a.y)
                                 .arg(b.x)
                                 .arg(b.y)
                                 .arg(m->maxOffsetPx)
                                 .arg(m->angleDeg)
                                 .arg(m->startErrPx)
                                 .arg(m->endErrPx);
        QVERIFY2(m->maxOffsetPx <= 2.0, qPrintable(what));
        QVERIFY2(m->angleDeg <= 1.0, qPrintable(what));
        // Corners: the outer face runs on to the outer corner, half a wall past the centre line.
        QVERIFY2(m->startErrPx <= kWallPx / 2 + 2.0 && m->endErrPx <= kWallPx / 2 + 2.0, qPrintable(what));
      }
      QVERIFY2(matched, qPrintable(QString("spurious segment (%1,%2)-(%3,%4)").arg(a.x).arg(a.y).arg(b.x).arg(b.y)));
    }
    qInfo("%zu segments; worst end-point offset %.2f px, worst angle %.3f deg", map->segments().size(), worstOffset, worstAngle);
    for (std::size_t i = 0; i < matchesPerWall.size(); ++i)
      QVERIFY2(matchesPerWall[i] == 1, qPrintable(QString("wall %1 found %2 times").arg(i).arg(matchesPerWall[i])));
  }

  void frameIsTheImageCentreInMetres() {
    const auto map = extractLineMap(syntheticPlan(), scaled(2.0));
    QVERIFY(map.ok());
    // The top outer wall: y = 60 px → (300 − 60) · 2 cm = 4.8 m above the centre, normal up.
    bool found = false;
    for (const LineMapSegment &s : map->segments()) {
      if (std::abs(s.theta - std::numbers::pi / 2) < 0.02 && std::abs(s.rho - 4.8) < 0.04) found = true;
    }
    QVERIFY(found);
  }

  void keepBothFacesGivesTheFacePair() {
    cv::Mat plan(200, 400, CV_8UC1, cv::Scalar(255));
    drawWall(plan, {{50, 100}, {350, 100}});
    LineExtractionOptions options;
    options.merge.wallFaces = WallFaces::KeepBoth;
    auto stages = extractLineStages(plan, options);
    QVERIFY(stages.ok());
    std::vector<double> faces;
    for (const PixelSegment &s : stages->mergedSegments)
      if (std::abs(s.a.y - s.b.y) < 1.0) faces.push_back(0.5 * (s.a.y + s.b.y));
    std::sort(faces.begin(), faces.end());
    QCOMPARE(faces.size(), std::size_t(2));
    QVERIFY2(std::abs(faces[0] - 96.0) <= 1.0 && std::abs(faces[1] - 104.0) <= 1.0,
             qPrintable(QString("%1 %2").arg(faces[0]).arg(faces[1])));
    options.merge.wallFaces = WallFaces::MergeIntoCentreLine;
    stages = extractLineStages(plan, options);
    QVERIFY(stages.ok());
    QCOMPARE(stages->mergedSegments.size(), std::size_t(1));
  }

  void corridorWallsStaySeparate() {
    // Two thin walls 12 px apart with free space between: not one wall.
    cv::Mat plan(200, 400, CV_8UC1, cv::Scalar(255));
    cv::line(plan, {50, 94}, {350, 94}, cv::Scalar(0), 2);
    cv::line(plan, {50, 106}, {350, 106}, cv::Scalar(0), 2);
    const auto stages = extractLineStages(plan);
    QVERIFY(stages.ok());
    QCOMPARE(stages->mergedSegments.size(), std::size_t(2));
  }

  void badOptionsAreErrors() {
    const cv::Mat plan(50, 50, CV_8UC1, cv::Scalar(255));
    LineExtractionOptions evenBlur;
    evenBlur.blurKernelPx = 4;
    QVERIFY(!extractLineMap(plan, evenBlur).ok());
    LineExtractionOptions swapped;
    swapped.cannyLowThreshold = 200;
    swapped.cannyHighThreshold = 100;
    QVERIFY(extractLineMap(plan, swapped).error().find("Canny") != std::string::npos);
    QVERIFY(!extractLineMap(cv::Mat(), {}).ok());
    const auto empty = extractLineMap(plan, {});
    QVERIFY(empty.ok());
    QVERIFY(empty->segments().empty());
  }

  void lineMapXmlRoundTripIsIdentical() {
    const auto map = extractLineMap(syntheticPlan(), scaled(2.0));
    QVERIFY(map.ok());
    QTemporaryDir dir;
    const std::string a = tempPath(dir, "a.xml"), b = tempPath(dir, "b.xml");
    QVERIFY(writeLineMapFile(map.value(), a).ok());
    const auto back = readLineMapFile(a);
    QVERIFY2(back.ok(), back.error().c_str());
    QVERIFY(back.value() == map.value());
    QVERIFY(writeLineMapFile(back.value(), b).ok());
    QCOMPARE(readAll(a), readAll(b));
  }

  void lineMapBrokenFilesNameTheProblem_data() {
    QTest::addColumn<QString>("xml");
    QTest::addColumn<QString>("expected");
    const QString frame = "<LINEMAP>\n<FRAME imageWidth=\"10\" imageHeight=\"10\" cmPerPixel=\"1\"/>\n";
    QTest::newRow("wrong root") << "<MAPINFO/>"
                                << "expected <LINEMAP>";
    QTest::newRow("no frame") << "<LINEMAP></LINEMAP>"
                              << "FRAME: missing";
    QTest::newRow("bad scale") << "<LINEMAP><FRAME imageWidth=\"10\" imageHeight=\"10\" cmPerPixel=\"0\"/></LINEMAP>"
                               << "cmPerPixel must be positive";
    QTest::newRow("missing attr") << frame + "<LINE rho=\"1\" theta=\"0\" x1=\"1\" y1=\"0\" x2=\"1\"/></LINEMAP>"
                                  << "line 3: LINE: attribute y2 missing";
    QTest::newRow("not a number") << frame + "<LINE rho=\"one\" theta=\"0\" x1=\"1\" y1=\"0\" x2=\"1\" y2=\"1\"/></LINEMAP>"
                                  << "line 3: LINE: attribute rho is \"one\"";
    QTest::newRow("negative rho") << frame + "<LINE rho=\"-1\" theta=\"0\" x1=\"-1\" y1=\"0\" x2=\"-1\" y2=\"1\"/></LINEMAP>"
                                  << "rho must be";
    QTest::newRow("off the line") << frame + "<LINE rho=\"1\" theta=\"0\" x1=\"1\" y1=\"0\" x2=\"1.5\" y2=\"1\"/></LINEMAP>"
                                  << "line 3: LINE: an end point lies 0.5 m off";
    QTest::newRow("unclosed") << frame + "<LINE"
                              << "line 3";
    QTest::newRow("version") << "<LINEMAP version=\"7\"/>"
                             << "version 7 is not supported";
  }
  void lineMapBrokenFilesNameTheProblem() {
    QFETCH(QString, xml);
    QFETCH(QString, expected);
    const auto r = parseLineMapXml(xml.toStdString(), "lines.xml");
    QVERIFY(!r.ok());
    QVERIFY2(r.error().find(expected.toStdString()) != std::string::npos, r.error().c_str());
  }

  void hessianNormalForm() {
    const auto s = LineMapSegment::fromEndPoints({-1, 2}, {3, 2});
    QCOMPARE(s.rho, 2.0);
    QCOMPARE(s.theta, std::numbers::pi / 2);
    const auto t = LineMapSegment::fromEndPoints({-3, 1}, {-3, -5});
    QCOMPARE(t.rho, 3.0);
    QCOMPARE(t.theta, std::numbers::pi);  // normal points to −x; θ = π, not −π
  }
};

QTEST_GUILESS_MAIN(TestLineExtraction)
#include "test_line_extraction.moc"
