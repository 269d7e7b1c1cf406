// OccupancyGrid geometry and its file formats: MAPINFO XML, map_server YAML + image, PNG
// export. Round trips must be identical; golden files in data/ are hand-made.
#include "maps/grid_image.h"
#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"
#include "maps/occupancy_grid.h"
#include "core/maps/test_helpers.h"
#include "fuzz/corpus_replay.h"
#include "fuzz/map_formats_fuzz.h"

#include <QtTest>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <new>

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <random>
#include <sstream>

using namespace cairn::maps;
using namespace cairn::maps::testing;

namespace {

constexpr CellState F = CellState::Free, O = CellState::Occupied, U = CellState::Unknown;

OccupancyGrid randomGrid(int cols, int rows, double cw, double ch, WorldPoint origin, unsigned seed) {
  OccupancyGrid g(cols, rows, cw, ch, origin);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(-1, 1);
  for (auto &c : g.cells()) c = static_cast<CellState>(pick(rng));
  return g;
}

// A free grid of 0.1 m cells at the origin with one occupied and one unknown cell.
OccupancyGrid freeGridWith(int cols, int rows, std::pair<int, int> occupied, std::pair<int, int> unknown) {
  OccupancyGrid g(cols, rows, 0.1, 0.1, {}, F);
  g.set(occupied.first, occupied.second, O);
  g.set(unknown.first, unknown.second, U);
  return g;
}

std::string readAll(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Row by row from row 0 (the origin's row) upwards.
void expectCells(const OccupancyGrid &g, const std::vector<std::vector<CellState>> &rowsFromOrigin) {
  QCOMPARE(g.rows(), static_cast<int>(rowsFromOrigin.size()));
  for (int r = 0; r < g.rows(); ++r) {
    QCOMPARE(g.cols(), static_cast<int>(rowsFromOrigin[static_cast<std::size_t>(r)].size()));
    for (int c = 0; c < g.cols(); ++c) {
      if (g.at(c, r) != rowsFromOrigin[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)])
        QFAIL(qPrintable(QString("cell (%1, %2) is %3").arg(c).arg(r).arg(int(g.at(c, r)))));
    }
  }
}

}  // namespace

class TestGridFormats : public QObject {
  Q_OBJECT
 private slots:
  void worldCellConversions() {
    OccupancyGrid g(10, 4, 0.5, 0.25, {-1.0, 2.0}, F);
    QCOMPARE(g.cellAt({-1.0, 2.0})->col, 0);
    QCOMPARE(g.cellAt({-1.0, 2.0})->row, 0);
    QCOMPARE(g.cellAt({3.99, 2.99})->col, 9);
    QCOMPARE(g.cellAt({3.99, 2.99})->row, 3);
    QVERIFY(!g.cellAt({4.0, 2.5}));   // right edge is outside
    QVERIFY(!g.cellAt({0.0, 1.99}));  // below the origin
    QCOMPARE(g.cellContaining({-1.6, 1.9}), (CellIndex{-2, -1}));
    const WorldPoint c = g.cellCentre({2, 1});
    QCOMPARE(c.x, 0.25);
    QCOMPARE(c.y, 2.375);
    QCOMPARE(*g.cellAt(c), (CellIndex{2, 1}));
    QCOMPARE(g.extentWidth(), 5.0);
    g.setExtent(4.7, 0.9);  // partial cells at the edges
    QCOMPARE(g.extentWidth(), 4.7);
    g.setExtent(3.0, 0.9);  // would drop a column: refused
    QCOMPARE(g.extentWidth(), 5.0);
  }

  void mapInfoThesisFileLoads() {
    const auto r = readMapInfoFile(dataPath("thesis_mapinfo.xml"));
    QVERIFY2(r.ok(), r.error().c_str());
    const OccupancyGrid &g = r.value();
    QCOMPARE(g.cols(), 5);
    QCOMPARE(g.rows(), 3);  // 120 cm / 50 cm: the partial third row counts
    QCOMPARE(g.cellWidth(), 0.5);
    QCOMPARE(g.extentWidth(), 2.5);
    QCOMPARE(g.extentHeight(), 1.2);
    expectCells(g, {{O, O, O, O, O}, {O, F, F, U, O}, {O, F, U, F, O}});
  }

  void mapInfoRoundTripIsIdentical() {
    QTemporaryDir dir;
    OccupancyGrid g = randomGrid(37, 23, 0.5, 0.3, {-3.25, 12.5}, 7);
    g.setExtent(18.2, 6.75);
    const std::string first = tempPath(dir, "a.xml"), second = tempPath(dir, "b.xml");
    QVERIFY(writeMapInfoFile(g, first).ok());
    const auto back = readMapInfoFile(first);
    QVERIFY2(back.ok(), back.error().c_str());
    QVERIFY(back.value().sameAs(g));
    QVERIFY(writeMapInfoFile(back.value(), second).ok());
    QCOMPARE(readAll(first), readAll(second));
    QVERIFY(readAll(first).find("<MAPSIZE>1820,675</MAPSIZE>") != std::string::npos);
    QVERIFY(readAll(first).find("<GRIDSIZE>50,30</GRIDSIZE>") != std::string::npos);
  }

  void mapInfoBrokenFilesNameTheProblem_data() {
    QTest::addColumn<QString>("xml");
    QTest::addColumn<QString>("expected");
    const QString head = "<MAPINFO>\n<MAPORIGIN>0,0</MAPORIGIN>\n<MAPSIZE>100,50</MAPSIZE>\n<GRIDSIZE>50,50</GRIDSIZE>\n";
    QTest::newRow("not xml") << "hello"
                             << "line 1";
    QTest::newRow("wrong root") << "<MAP/>"
                                << "expected <MAPINFO>";
    QTest::newRow("unclosed") << head + "<GRIDDATA>0,0"
                              << "line 5";
    QTest::newRow("bad size") << "<MAPINFO>\n<MAPSIZE>100;50</MAPSIZE></MAPINFO>"
                              << "line 2: MAPSIZE: expected two numbers";
    QTest::newRow("zero grid") << "<MAPINFO><MAPSIZE>100,50</MAPSIZE><GRIDSIZE>0,50</GRIDSIZE><GRIDDATA>0</GRIDDATA></MAPINFO>"
                               << "GRIDSIZE: cell sizes must be positive";
    QTest::newRow("missing grid size") << "<MAPINFO><MAPSIZE>100,50</MAPSIZE><GRIDDATA>0</GRIDDATA></MAPINFO>"
                                       << "GRIDSIZE: missing";
    QTest::newRow("missing data") << head + "</MAPINFO>"
                                  << "GRIDDATA: missing";
    QTest::newRow("too few") << head + "<GRIDDATA>0</GRIDDATA></MAPINFO>"
                             << "line 5: GRIDDATA: has 1 values, MAPSIZE / GRIDSIZE give 2 x 1 = 2";
    QTest::newRow("too many") << head + "<GRIDDATA>0,1,\n-1</GRIDDATA></MAPINFO>"
                              << "line 6: GRIDDATA: more than the 2 values";
    QTest::newRow("bad value") << head + "<GRIDDATA>0,\n2</GRIDDATA></MAPINFO>"
                               << "line 6: GRIDDATA: value 2 is \"2\"";
    QTest::newRow("duplicate") << "<MAPINFO><GRIDSIZE>5,5</GRIDSIZE>\n<GRIDSIZE>5,5</GRIDSIZE></MAPINFO>"
                               << "line 2: GRIDSIZE: appears twice";
    QTest::newRow("huge") << "<MAPINFO><MAPSIZE>1e12,1e12</MAPSIZE><GRIDSIZE>1,1</GRIDSIZE><GRIDDATA>0</GRIDDATA></MAPINFO>"
                          << "too large";
    // Found by fuzz_mapinfo: 104 bytes made the reader fill 125 M cells before it counted
    // the four values (28 s under ASan). Refused before the grid is allocated.
    QTest::newRow("grid larger than its data")
        << "<MAPINFO><MAPSIZE>697,900120</MAPSIZE><GRIDSIZE>1,5</GRIDSIZE><GRIDDATA>0,1,1,0</GRIDDATA></MAPINFO>"
        << "line 1: GRIDDATA: has 4 values, MAPSIZE / GRIDSIZE give 697 x 180024 = 125476728";
  }
  void mapInfoBrokenFilesNameTheProblem() {
    QFETCH(QString, xml);
    QFETCH(QString, expected);
    const auto r = parseMapInfoXml(xml.toStdString(), "broken.xml");
    QVERIFY(!r.ok());
    QVERIFY2(r.error().rfind("broken.xml: ", 0) == 0, r.error().c_str());
    QVERIFY2(r.error().find(expected.toStdString()) != std::string::npos, r.error().c_str());
  }

  // A short file cannot make the reader allocate for cells its data cannot hold: the
  // 104-byte file fuzz_mapinfo found (a grid of 125 M cells, 4 values) is read in a child
  // process whose address space may grow by 64 MB only.
  void mapInfoAllocatesNoMoreThanItsDataHolds() {
    const std::string xml =
        "<MAPINFO><MAPSIZE>697,900120</MAPSIZE><GRIDSIZE>1,5</GRIDSIZE><GRIDDATA>0,1,1,0</GRIDDATA></MAPINFO>";
    const pid_t child = fork();
    QVERIFY(child >= 0);
    if (child == 0) {
      long pages = 0;
      if (FILE *f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
        std::fclose(f);
      }
      const rlim_t limit = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (64u << 20);
      const rlimit r{limit, limit};
      if (pages == 0 || setrlimit(RLIMIT_AS, &r) != 0) _exit(3);
      try {
        const auto result = parseMapInfoXml(xml, "short.xml");
        _exit(!result.ok() && result.error().find("has 4 values") != std::string::npos ? 0 : 1);
      } catch (const std::bad_alloc &) { _exit(2); }
    }
    int status = 0;
    QCOMPARE(waitpid(child, &status, 0), child);
    QVERIFY(WIFEXITED(status));
    QCOMPARE(WEXITSTATUS(status), 0);  // 2: the reader ran out of the 64 MB
  }
  void mapInfoToleratesBlanksAndExtraElements() {
    const auto r = parseMapInfoXml(
        "<?xml version=\"1.0\"?>\n<MAPINFO><COMMENT>from another tool</COMMENT>"
        "<MAPSIZE> 100 , 50 </MAPSIZE><GRIDSIZE>50,50</GRIDSIZE><GRIDDATA>\n 0,\n 1,\n</GRIDDATA></MAPINFO>");
    QVERIFY2(r.ok(), r.error().c_str());
    expectCells(r.value(), {{F, O}});
  }

  void mapServerNegateGoldenLoadsAsDocumented() {
    const auto r = readMapServerYaml(dataPath("negate_golden.yaml"));
    QVERIFY2(r.ok(), r.error().c_str());
    const OccupancyGrid &g = r->grid;
    QCOMPARE(g.cellWidth(), 0.25);
    QCOMPARE(g.origin(), (WorldPoint{-1.5, 2.0}));
    QVERIFY(r->options.negate);
    // p = v/255: > 0.6 occupied, < 0.3 free. Image rows are flipped: its top row is row 2.
    expectCells(g, {{F, O, O, F}, {F, U, U, O}, {F, O, U, O}});
  }

  void mapServerTrinaryGoldenLoadsAsDocumented() {
    const auto r = readMapServerYaml(dataPath("trinary_golden.yaml"));
    QVERIFY2(r.ok(), r.error().c_str());
    const OccupancyGrid &g = r->grid;
    QCOMPARE(g.origin(), (WorldPoint{10.0, -4.5}));
    QCOMPARE(r->options.originYaw, 0.5);
    QCOMPARE(r->options.image, std::string("trinary_golden.pgm"));
    // p = (255 − v)/255: 89 → 0.651 occupied, 90 → 0.647 unknown, 205 → 0.19608 unknown, 206 → free.
    expectCells(g, {{F, U, F, O, U}, {O, F, U, O, U}});
  }

  void mapServerRoundTripIsIdentical() {
    QTemporaryDir dir;
    const OccupancyGrid g = randomGrid(41, 17, 0.05, 0.05, {-2.0, 3.5}, 11);
    for (bool negate : {false, true}) {
      MapServerOptions options;
      options.negate = negate;
      options.originYaw = 0.25;
      const std::string a = tempPath(dir, "a.yaml"), b = tempPath(dir, "b.yaml");
      const MapStatus written = writeMapServerYaml(g, a, options);
      QVERIFY2(written.ok(), written.error.c_str());
      const auto back = readMapServerYaml(a);
      QVERIFY2(back.ok(), back.error().c_str());
      QVERIFY(back->grid.sameAs(g));
      QCOMPARE(back->options.negate, negate);
      QCOMPARE(back->options.originYaw, 0.25);
      QCOMPARE(back->options.image, std::string("a.pgm"));
      MapServerOptions again = back->options;
      again.image.clear();
      QVERIFY(writeMapServerYaml(back->grid, b, again).ok());
      QCOMPARE(readAll(tempPath(dir, "a.pgm")), readAll(tempPath(dir, "b.pgm")));
      std::string yamlA = readAll(a), yamlB = readAll(b);
      yamlB.replace(yamlB.find("b.pgm"), 5, "a.pgm");
      QCOMPARE(yamlA, yamlB);
    }
  }

  void mapServerWritesMapSaverValues() {
    QTemporaryDir dir;
    const OccupancyGrid g = freeGridWith(3, 2, {0, 0}, {1, 1});
    QVERIFY(writeMapServerYaml(g, tempPath(dir, "m.yaml")).ok());
    const cv::Mat image = cv::imread(tempPath(dir, "m.pgm"), cv::IMREAD_UNCHANGED);
    QCOMPARE(image.type(), CV_8UC1);
    QCOMPARE(image.at<uint8_t>(1, 0), uint8_t(0));    // occupied, bottom row
    QCOMPARE(image.at<uint8_t>(0, 1), uint8_t(205));  // unknown, top row
    QCOMPARE(image.at<uint8_t>(0, 0), uint8_t(254));  // free
    const std::string yaml = readAll(tempPath(dir, "m.yaml"));
    QVERIFY(yaml.find("resolution: 0.1\n") != std::string::npos);
    QVERIFY(yaml.find("occupied_thresh: 0.65\n") != std::string::npos);
    QVERIFY(yaml.find("free_thresh: 0.196\n") != std::string::npos);
  }

  void mapServerRefusesWhatItCannotWrite() {
    QTemporaryDir dir;
    QVERIFY(!writeMapServerYaml(OccupancyGrid(2, 2, 0.1, 0.2), tempPath(dir, "r.yaml")).ok());
    MapServerOptions badThresholds;
    badThresholds.freeThresh = 0.5;  // would read unknown 205 (p = 0.196) as free
    const MapStatus s = writeMapServerYaml(OccupancyGrid(2, 2, 0.1, 0.1), tempPath(dir, "t.yaml"), badThresholds);
    QVERIFY(!s.ok());
    QVERIFY2(s.error.find("free_thresh 0.5") != std::string::npos, s.error.c_str());
  }

  void mapServerBrokenFilesNameTheField_data() {
    QTest::addColumn<QString>("yaml");
    QTest::addColumn<QString>("expected");
    const QString origin = "origin: [0, 0, 0]\n";
    QTest::newRow("no image") << "resolution: 0.05\n" + origin << "image: missing";
    QTest::newRow("no resolution") << "image: golden.pgm\n" + origin << "resolution: missing";
    QTest::newRow("bad resolution") << "image: trinary_golden.pgm\nresolution: fast\n" + origin
                                    << "line 2: resolution: expected a positive number";
    QTest::newRow("bad origin") << "image: trinary_golden.pgm\nresolution: 0.05\norigin: [0, 0]\n"
                                << "line 3: origin: expected [x, y, yaw]";
    QTest::newRow("bad negate") << "image: trinary_golden.pgm\nresolution: 0.05\n" + origin + "negate: maybe\n"
                                << "line 4: negate: expected 0 or 1";
    QTest::newRow("bad thresh") << "image: trinary_golden.pgm\nresolution: 0.05\n" + origin + "occupied_thresh: 1.5\n"
                                << "line 4: occupied_thresh";
    // Issue 20 (minor): inverted thresholds were accepted.
    QTest::newRow("inverted thresholds") << "image: trinary_golden.pgm\nresolution: 0.05\n" + origin +
                                                "occupied_thresh: 0.3\nfree_thresh: 0.7\n"
                                         << "line 5: free_thresh: free_thresh 0.7 is above occupied_thresh 0.3";
    QTest::newRow("bad mode") << "image: trinary_golden.pgm\nresolution: 0.05\n" + origin + "mode: fancy\n"
                              << "line 4: mode: expected trinary, scale or raw";
    QTest::newRow("no file") << "image: nothing.pgm\nresolution: 0.05\n" + origin << "image \"nothing.pgm\": no such file";
    QTest::newRow("not an image") << "image: trinary_golden.yaml\nresolution: 0.05\n" + origin << "not a PNG, JPEG";
    QTest::newRow("garbage line") << "image: a.pgm\nthis is not yaml\n"
                                  << "line 2: expected \"key: value\"";
    QTest::newRow("duplicate") << "image: a.pgm\nimage: b.pgm\n"
                               << "line 2: image: appears twice";
  }
  void mapServerBrokenFilesNameTheField() {
    QFETCH(QString, yaml);
    QFETCH(QString, expected);
    const auto r = parseMapServerYaml(yaml.toStdString(), std::string(CAIRN_TESTS_DIR) + "/core/maps/data", "broken.yaml");
    QVERIFY(!r.ok());
    QVERIFY2(r.error().find(expected.toStdString()) != std::string::npos, r.error().c_str());
  }

  void mapServerScaleAndRawModes() {
    MapServerOptions scale;
    scale.mode = MapServerMode::Scale;
    QCOMPARE(classifyMapServerPixel(128, scale), U);  // in-between: Cairn's grid is trinary
    QCOMPARE(classifyMapServerPixel(0, scale), O);
    MapServerOptions raw;
    raw.mode = MapServerMode::Raw;
    QCOMPARE(classifyMapServerPixel(0, raw), F);
    QCOMPARE(classifyMapServerPixel(100, raw), O);
    QCOMPARE(classifyMapServerPixel(255, raw), U);
    QTemporaryDir dir;
    const OccupancyGrid g = randomGrid(9, 5, 0.1, 0.1, {}, 3);
    QVERIFY(writeMapServerYaml(g, tempPath(dir, "raw.yaml"), raw).ok());
    const auto back = readMapServerYaml(tempPath(dir, "raw.yaml"));
    QVERIFY2(back.ok(), back.error().c_str());
    QVERIFY(back->grid.sameAs(g));
  }

  void mapServerColourImagesUseTheChannelMean() {
    cv::Mat bgr(1, 2, CV_8UC3);
    bgr.at<cv::Vec3b>(0, 0) = {0, 0, 30};       // mean 10 → occupied
    bgr.at<cv::Vec3b>(0, 1) = {255, 250, 254};  // mean 253 → free
    const OccupancyGrid g = classifyMapServerImage(bgr, 0.1, {}, MapServerOptions{});
    expectCells(g, {{O, F}});
  }

  void pngExport() {
    QTemporaryDir dir;
    const OccupancyGrid g = freeGridWith(2, 2, {1, 0}, {0, 1});
    QVERIFY(writeGridImage(g, tempPath(dir, "g.png")).ok());
    const cv::Mat image = cv::imread(tempPath(dir, "g.png"), cv::IMREAD_UNCHANGED);
    QCOMPARE(image.rows, 2);
    QCOMPARE(image.at<uint8_t>(1, 1), uint8_t(0));
    QCOMPARE(image.at<uint8_t>(0, 0), uint8_t(205));
    QCOMPARE(image.at<uint8_t>(1, 0), uint8_t(254));
    QVERIFY(!writeGridImage(g, tempPath(dir, "g.nosuchcodec")).ok());
  }

  void fuzzEntriesTakeTheSeedCorpora() {
    // fuzz_mapinfo's and fuzz_map_server's properties (tests/fuzz) on their seeds: a broken one aborts.
    QVERIFY(cairn::test::replayFuzzCorpus("mapinfo", cairnFuzzMapInfo, 1024) >= 3);
    QVERIFY(cairn::test::replayFuzzCorpus("map_server", cairnFuzzMapServer, 1024) >= 4);
    // fuzz_mapinfo's finding: a height below 1e-9 cells made zero rows, and with an infinite
    // column count the size check saw NaN and let an int cast of infinity through.
    const auto tiny =
        parseMapInfoXml("<MAPINFO><MAPSIZE>100,1e-12</MAPSIZE><GRIDSIZE>50,50</GRIDSIZE><GRIDDATA>0,1</GRIDDATA></MAPINFO>");
    QVERIFY2(tiny.ok(), tiny.error().c_str());
    QCOMPARE(tiny->rows(), 1);
    const auto huge =
        parseMapInfoXml("<MAPINFO><MAPSIZE>1e300,1e-12</MAPSIZE><GRIDSIZE>1e-300,1</GRIDSIZE><GRIDDATA></GRIDDATA></MAPINFO>");
    QVERIFY(!huge.ok());
    QVERIFY2(huge.error().find("too large") != std::string::npos, huge.error().c_str());
  }
};

QTEST_GUILESS_MAIN(TestGridFormats)
#include "test_grid_formats.moc"
