// The grid editor driven as a user would (offscreen): painting with the three mouse
// buttons, the line, rectangle and flood-fill tools, undo and redo, the scale from two
// points, automatic generation with the live preview, save and reload in the three
// formats, broken files, and planning a path that is sent as a waypoint tour.
#include "widgets/maps/grid_editor_widget.h"

#include "maps/mapinfo_format.h"
#include "maps/map_server_format.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <QApplication>
#include <QKeyEvent>
#include <QFile>
#include <QMouseEvent>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTimer>
#include <QTest>
#include <QUndoStack>

using namespace cairn;
using namespace cairn::widgets;
using maps::CellIndex;
using maps::CellState;

namespace {

/// Sends a mouse event with the buttons held, as a real mouse does (QTest's mouseMove
/// carries no buttons on every Qt version).
void mouse(QWidget *w, QEvent::Type type, Qt::MouseButton button, QPointF at, Qt::MouseButtons held) {
  QMouseEvent e(type, at, w->mapToGlobal(at), button, held, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

class Driver {
 public:
  explicit Driver(GridEditorWidget &editor) : editor_(editor), canvas_(editor.canvas()) {}
  QPointF at(CellIndex c) const {
    const maps::WorldPoint p = editor_.grid().cellCentre(c);
    return canvas_->worldToWidget(QPointF(p.x, p.y));
  }
  void drag(Qt::MouseButton button, const std::vector<CellIndex> &cells) {
    mouse(canvas_, QEvent::MouseButtonPress, button, at(cells.front()), button);
    for (std::size_t i = 1; i < cells.size(); ++i) mouse(canvas_, QEvent::MouseMove, Qt::NoButton, at(cells[i]), button);
    mouse(canvas_, QEvent::MouseButtonRelease, button, at(cells.back()), Qt::NoButton);
  }
  void click(Qt::MouseButton button, CellIndex c) { drag(button, {c}); }

 private:
  GridEditorWidget &editor_;
  GridEditorCanvas *canvas_;
};

int countRow(const maps::OccupancyGrid &g, int row, CellState s) {
  int n = 0;
  for (int c = 0; c < g.cols(); ++c) n += g.at(c, row) == s;
  return n;
}

// A white 400 × 200 px plan with one black wall, written as `name` in `dir`; empty if it
// could not be written.
QString writePlanWithWall(const QTemporaryDir &dir, const QString &name, const cv::Rect &wall) {
  cv::Mat plan(200, 400, CV_8UC1, cv::Scalar(255));
  cv::rectangle(plan, wall, cv::Scalar(0), cv::FILLED);
  const QString path = dir.filePath(name);
  return cv::imwrite(path.toStdString(), plan) ? path : QString();
}
}  // namespace

class TestGridEditor : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    editor_ = std::make_unique<GridEditorWidget>();
    editor_->resize(1200, 700);
    editor_->show();
    QVERIFY(QTest::qWaitForWindowExposed(editor_.get()));
    editor_->newGrid(40, 20, 10.0);  // 4 m × 2 m of unknown cells
    editor_->canvas()->fitAll();
  }
  void cleanup() { editor_.reset(); }

  void paintsWithTheThreeButtonsAndUndoes() {
    Driver d(*editor_);
    QUndoStack *undo = editor_->undoStack();
    const int steps = undo->count();
    // A left stroke with gaps between the mouse events: the cells between are painted too.
    d.drag(Qt::LeftButton, {{2, 5}, {6, 5}, {12, 5}});
    QCOMPARE(countRow(editor_->grid(), 5, CellState::Occupied), 11);
    QCOMPARE(undo->count(), steps + 1);  // one stroke, one step
    d.click(Qt::RightButton, {20, 10});
    QCOMPARE(editor_->grid().at(20, 10), CellState::Free);
    d.click(Qt::MiddleButton, {4, 5});
    QCOMPARE(editor_->grid().at(4, 5), CellState::Unknown);
    QCOMPARE(undo->count(), steps + 3);

    undo->undo();  // the middle click
    QCOMPARE(editor_->grid().at(4, 5), CellState::Occupied);
    undo->undo();  // the right click
    QCOMPARE(editor_->grid().at(20, 10), CellState::Unknown);
    undo->undo();  // the stroke
    QCOMPARE(countRow(editor_->grid(), 5, CellState::Occupied), 0);
    undo->redo();
    QCOMPARE(countRow(editor_->grid(), 5, CellState::Occupied), 11);
    undo->redo();
    undo->redo();
    QCOMPARE(editor_->grid().at(20, 10), CellState::Free);
    QCOMPARE(editor_->grid().at(4, 5), CellState::Unknown);
  }

  void brushLineRectangleAndFloodFill() {
    Driver d(*editor_);
    GridEditorCanvas *canvas = editor_->canvas();
    // A closed box with the rectangle tool, then fill its inside and its outside.
    canvas->setTool(GridEditorCanvas::Tool::Rectangle);
    d.drag(Qt::LeftButton, {{10, 4}, {15, 9}, {20, 14}});
    const maps::OccupancyGrid &g = editor_->grid();
    QCOMPARE(g.at(10, 4), CellState::Occupied);
    QCOMPARE(g.at(20, 14), CellState::Occupied);
    QCOMPARE(g.at(15, 4), CellState::Occupied);
    QCOMPARE(g.at(15, 9), CellState::Unknown);  // outline only
    QCOMPARE(g.count(CellState::Occupied), std::size_t(2 * 11 + 2 * 9));

    canvas->setTool(GridEditorCanvas::Tool::Fill);
    d.click(Qt::RightButton, {15, 9});  // inside: 9 × 9 cells become free
    QCOMPARE(g.count(CellState::Free), std::size_t(81));
    d.click(Qt::RightButton, {0, 0});  // outside: everything but the box and its inside
    QCOMPARE(g.count(CellState::Free), std::size_t(40 * 20 - 40));
    editor_->undoStack()->undo();
    QCOMPARE(g.count(CellState::Free), std::size_t(81));
    QCOMPARE(g.at(0, 0), CellState::Unknown);

    // A line with a brush of radius 1: three cells thick.
    canvas->setTool(GridEditorCanvas::Tool::Line);
    canvas->setBrushRadius(1);
    d.drag(Qt::LeftButton, {{25, 10}, {35, 10}});
    QCOMPARE(g.at(30, 9), CellState::Occupied);
    QCOMPARE(g.at(30, 10), CellState::Occupied);
    QCOMPARE(g.at(30, 11), CellState::Occupied);
    QCOMPARE(g.at(30, 12), CellState::Unknown);
  }

  void statusShowsTheCellUnderTheCursor() {
    Driver d(*editor_);
    const QString text = editor_->canvas()->describe(d.at({7, 3}));
    QVERIFY2(text.contains(QStringLiteral("cell (7, 3) unknown")), qPrintable(text));
    QVERIFY2(text.contains(QStringLiteral("x 0.75 m, y 0.35 m")), qPrintable(text));
  }

  void savesAndReloadsInEveryFormat() {
    Driver d(*editor_);
    d.drag(Qt::LeftButton, {{0, 0}, {39, 19}});
    editor_->canvas()->setTool(GridEditorCanvas::Tool::Fill);
    d.click(Qt::RightButton, {30, 2});
    const maps::OccupancyGrid painted = editor_->grid();
    QVERIFY(painted.count(CellState::Free) > 100);
    QTemporaryDir dir;
    for (const char *name : {"edited.xml", "edited.yaml"}) {
      const QString path = dir.filePath(QLatin1String(name));
      QVERIFY2(editor_->saveMap(path), qPrintable(editor_->errorText()));
      GridEditorWidget other;
      QVERIFY2(other.openMap(path), qPrintable(other.errorText()));
      QVERIFY2(other.grid().sameAs(painted, 0.005), name);
    }
    QVERIFY(editor_->saveMap(dir.filePath(QStringLiteral("edited.png"))));
    const cv::Mat png = cv::imread(dir.filePath(QStringLiteral("edited.png")).toStdString(), cv::IMREAD_GRAYSCALE);
    QCOMPARE(png.cols, 40);
    QCOMPARE(png.rows, 20);
    QVERIFY(!editor_->saveMap(dir.filePath(QStringLiteral("edited.txt"))));
    QVERIFY2(editor_->errorText().contains(QStringLiteral("unknown format")), qPrintable(editor_->errorText()));
  }

  void brokenFilesSayWhatIsWrong() {
    QTemporaryDir dir;
    const QString xml = dir.filePath(QStringLiteral("broken.xml"));
    QFile f(xml);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(
        "<MAPINFO>\n<MAPORIGIN>0,0</MAPORIGIN>\n<MAPSIZE>100,100</MAPSIZE>\n<GRIDSIZE>fifty</GRIDSIZE>\n<GRIDDATA>0</"
        "GRIDDATA>\n</MAPINFO>\n");
    f.close();
    const maps::OccupancyGrid before = editor_->grid();
    QVERIFY(!editor_->openMap(xml));
    QVERIFY2(editor_->errorText().contains(QStringLiteral("line 4")) && editor_->errorText().contains(QStringLiteral("GRIDSIZE")),
             qPrintable(editor_->errorText()));
    QVERIFY(editor_->grid() == before);  // nothing replaced
    const QString yaml = dir.filePath(QStringLiteral("broken.yaml"));
    QFile y(yaml);
    QVERIFY(y.open(QIODevice::WriteOnly));
    y.write("image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
    y.close();
    QVERIFY(!editor_->openMap(yaml));
    QVERIFY2(editor_->errorText().contains(QStringLiteral("missing.pgm")), qPrintable(editor_->errorText()));
    QVERIFY(!editor_->openPlan(dir.filePath(QStringLiteral("no-such-plan.png"))));
    QVERIFY2(editor_->errorText().contains(QStringLiteral("no-such-plan.png")), qPrintable(editor_->errorText()));
  }

  void automaticGridWithLivePreview() {
    // A 400 × 200 px plan with a 20 px black wall down the middle.
    QTemporaryDir dir;
    const QString path = writePlanWithWall(dir, QStringLiteral("plan.png"), cv::Rect(190, 0, 20, 200));
    QVERIFY(!path.isEmpty());
    editor_->setLivePreview(true);
    editor_->setAutomaticOptions(50.0, 90.0, 50.0);
    QVERIFY2(editor_->openPlan(path), qPrintable(editor_->errorText()));
    QVERIFY(editor_->setScaleFromPoints({0, 0}, {100, 0}, 2.5));  // 2.5 cm/px: 10 m × 5 m
    QCOMPARE(editor_->canvas()->cmPerPixel(), 2.5);
    QTRY_COMPARE(editor_->grid().cols(), 20);
    QCOMPARE(editor_->grid().rows(), 10);
    // The wall (x 4.75…5.25 m) is half of cells 9 and 10: unknown at 50 %, occupied at 60 %.
    QCOMPARE(editor_->grid().at(9, 3), CellState::Unknown);
    QCOMPARE(editor_->grid().at(2, 3), CellState::Free);
    const int steps = editor_->undoStack()->count();
    editor_->setAutomaticOptions(50.0, 90.0, 60.0);
    QTRY_COMPARE(editor_->grid().at(9, 3), CellState::Occupied);
    QCOMPARE(editor_->undoStack()->count(), steps);  // the preview reran in the same step
    // Bad thresholds: the core's message, the grid stays.
    editor_->setAutomaticOptions(50.0, 40.0, 60.0);
    QVERIFY(!editor_->generate());
    QVERIFY2(!editor_->errorText().isEmpty(), "no message for unknown > free");
    QCOMPARE(editor_->grid().at(9, 3), CellState::Occupied);
    // The scale is an undo step too.
    QVERIFY(!editor_->setScaleFromPoints({5, 5}, {5, 5}, 1.0));
    QVERIFY2(editor_->errorText().contains(QStringLiteral("same pixel")), qPrintable(editor_->errorText()));
  }

  // Issue 21: the scale's two clicked points stay marked (while the distance is asked and
  // after), and free over a wall is told from unknown by colour, not only by shade.
  void scalePointsStayMarkedAndFreeIsNotUnknown() {
    QTemporaryDir dir;
    const QString path = writePlanWithWall(dir, QStringLiteral("plan.png"), cv::Rect(180, 0, 40, 200));
    QVERIFY(!path.isEmpty());
    QVERIFY2(editor_->openPlan(path), qPrintable(editor_->errorText()));
    QVERIFY(editor_->setScaleFromPoints({0, 0}, {100, 0}, 2.5));  // 10 m × 5 m, the wall x 4.5…5.5 m
    QTRY_COMPARE(editor_->grid().cols(), 20);
    GridEditorCanvas *canvas = editor_->canvas();
    canvas->fitAll();
    canvas->setTool(GridEditorCanvas::Tool::ScalePoints);
    const QPointF a = canvas->worldToWidget(QPointF(1.0, 2.5)), b = canvas->worldToWidget(QPointF(3.0, 2.5));
    mouse(canvas, QEvent::MouseButtonPress, Qt::LeftButton, a, Qt::LeftButton);
    mouse(canvas, QEvent::MouseButtonRelease, Qt::LeftButton, a, Qt::NoButton);
    QCOMPARE(canvas->scaleMarks().size(), std::size_t(1));
    std::size_t marksWhileAsked = 0;
    QColor drawnWhileAsked;
    QTimer::singleShot(200, [&] {
      marksWhileAsked = canvas->scaleMarks().size();
      drawnWhileAsked = canvas->grab().toImage().pixelColor(b.toPoint());
      if (QWidget *dialog = QApplication::activeModalWidget()) dialog->close();  // cancelled: the scale stays
    });
    mouse(canvas, QEvent::MouseButtonPress, Qt::LeftButton, b, Qt::LeftButton);
    mouse(canvas, QEvent::MouseButtonRelease, Qt::LeftButton, b, Qt::NoButton);
    QCOMPARE(marksWhileAsked, std::size_t(2));
    // The cross over the second point in the marks' magenta.
    QVERIFY2(drawnWhileAsked.red() > 200 && drawnWhileAsked.green() < 80 && drawnWhileAsked.blue() > 150,
             qPrintable(drawnWhileAsked.name()));
    QCOMPARE(canvas->scaleMarks().size(), std::size_t(2));
    QCOMPARE(canvas->cmPerPixel(), 2.5);
    canvas->setTool(GridEditorCanvas::Tool::Brush);
    QVERIFY(canvas->scaleMarks().empty());

    // Cells 9 and 10 lie on the black wall: one free, one unknown.
    Driver d(*editor_);
    d.click(Qt::RightButton, {9, 4});
    d.click(Qt::MiddleButton, {10, 4});
    QCOMPARE(editor_->grid().at(9, 4), CellState::Free);
    QCOMPARE(editor_->grid().at(10, 4), CellState::Unknown);
    const QImage shot = canvas->grab().toImage();
    const QColor free = shot.pixelColor(d.at({9, 4}).toPoint()), unknown = shot.pixelColor(d.at({10, 4}).toPoint());
    const auto hueOf = [](const QColor &c) { return c.hsvHueF(); };
    // Different hues (green against blue-grey), not two greys.
    QVERIFY2(free.hsvSaturationF() > 0.15 && unknown.hsvSaturationF() > 0.15 && std::abs(hueOf(free) - hueOf(unknown)) > 0.2,
             qPrintable(free.name() + QLatin1Char(' ') + unknown.name()));
  }

  void generateAsksBeforeReplacingHandEditsAndSaveShowsItsState() {
    QTemporaryDir dir;
    const QString path = writePlanWithWall(dir, QStringLiteral("plan.png"), cv::Rect(190, 0, 20, 200));
    editor_->setLivePreview(false);
    editor_->setAutomaticOptions(50.0, 90.0, 60.0);
    QVERIFY2(editor_->openPlan(path), qPrintable(editor_->errorText()));
    QVERIFY(editor_->setScaleFromPoints({0, 0}, {100, 0}, 2.5));
    auto *generate = editor_->findChild<QPushButton *>(QStringLiteral("generate"));
    generate->click();  // nothing drawn by hand yet: one click
    QCOMPARE(editor_->grid().cols(), 20);
    QCOMPARE(editor_->grid().at(2, 3), CellState::Free);
    Driver d(*editor_);
    d.click(Qt::LeftButton, {2, 3});  // a hand edit
    QCOMPARE(editor_->grid().at(2, 3), CellState::Occupied);
    generate->click();  // would wipe it: asks
    QCOMPARE(editor_->grid().at(2, 3), CellState::Occupied);
    QVERIFY2(editor_->errorText().contains(QStringLiteral("hand edits")), qPrintable(editor_->errorText()));
    generate->click();
    QCOMPARE(editor_->grid().at(2, 3), CellState::Free);
    // Saved state: unsaved after an edit, "saved as" after Save, unsaved again after another edit.
    d.click(Qt::LeftButton, {3, 3});
    QVERIFY2(editor_->savedStateText().contains(QStringLiteral("unsaved")), qPrintable(editor_->savedStateText()));
    QVERIFY(editor_->saveMap(dir.filePath(QStringLiteral("m.xml"))));
    QCOMPARE(editor_->savedStateText(), QStringLiteral("saved as m.xml"));
    d.click(Qt::LeftButton, {4, 3});
    QVERIFY(editor_->savedStateText().contains(QStringLiteral("unsaved")));
  }

  void plansAPathAndSendsIt() {
    // Free room with a wall across the middle that leaves a gap at the top.
    editor_->canvas()->setTool(GridEditorCanvas::Tool::Fill);
    Driver d(*editor_);
    d.click(Qt::RightButton, {0, 0});
    editor_->canvas()->setTool(GridEditorCanvas::Tool::Line);
    d.drag(Qt::LeftButton, {{20, 0}, {20, 15}});
    editor_->setAlgorithm(maps::SearchAlgorithm::AStar, maps::Heuristic::Euclidean);
    // Start and goal with the mouse.
    editor_->canvas()->setTool(GridEditorCanvas::Tool::Start);
    d.click(Qt::LeftButton, {5, 5});
    editor_->canvas()->setTool(GridEditorCanvas::Tool::Goal);
    d.click(Qt::LeftButton, {35, 5});
    QVERIFY2(editor_->planText().contains(QStringLiteral("expanded")), qPrintable(editor_->planText()));
    const QList<Waypoint> tour = editor_->pathTour();
    QVERIFY(tour.size() >= 3);  // around the wall: several legs
    QVERIFY(std::abs(tour.last().x - 3.55) < 1e-6 && std::abs(tour.last().y - 0.55) < 1e-6);
    bool aboveWall = false;
    for (const Waypoint &w : tour) aboveWall = aboveWall || w.y > 1.5;
    QVERIFY(aboveWall);

    editor_->setRobots({3});
    QSignalSpy sent(editor_.get(), &GridEditorWidget::sendPathRequested);
    auto *send = editor_->findChild<QPushButton *>(QStringLiteral("sendPath"));
    QVERIFY(send && send->isEnabled());
    QTest::mouseClick(send, Qt::LeftButton);
    QCOMPARE(sent.size(), 1);
    QCOMPARE(sent.at(0).at(0).toInt(), 3);
    QCOMPARE(sent.at(0).at(1).value<QList<Waypoint>>(), tour);

    // Closing the gap: no path, and the message says so.
    d.drag(Qt::LeftButton, {{20, 15}, {20, 19}});
    QVERIFY2(editor_->planText().contains(QStringLiteral("no path")), qPrintable(editor_->planText()));
    QVERIFY(!send->isEnabled());
  }

  void editsTheLineMap() {
    // A plan with one horizontal wall: extraction finds it; then select, delete, undo, add, join.
    QTemporaryDir dir;
    const QString planPath = writePlanWithWall(dir, QStringLiteral("wall.png"), cv::Rect(40, 95, 320, 10));
    QVERIFY(!planPath.isEmpty());
    QVERIFY(editor_->openPlan(planPath));
    editor_->canvas()->fitAll();
    QVERIFY2(editor_->extractLines(), qPrintable(editor_->errorText()));
    GridEditorCanvas *canvas = editor_->canvas();
    QCOMPARE(canvas->lines().segments().size(), std::size_t(1));  // both faces merge into the centre line
    const maps::LineMapSegment wall = canvas->lines().segments()[0];
    QVERIFY(std::abs(wall.length() - 3.2) < 0.05);

    // Click on the wall with the Lines tool: selected; Delete removes it; undo brings it back.
    canvas->setTool(GridEditorCanvas::Tool::SelectLines);
    const QPointF mid =
        canvas->worldToWidget(canvas->lineToWorld({(wall.start.x + wall.end.x) / 2, (wall.start.y + wall.end.y) / 2}));
    mouse(canvas, QEvent::MouseButtonPress, Qt::LeftButton, mid, Qt::LeftButton);
    mouse(canvas, QEvent::MouseButtonRelease, Qt::LeftButton, mid, Qt::NoButton);
    QCOMPARE(canvas->selectedLines(), std::vector<int>{0});
    QKeyEvent del(QEvent::KeyPress, Qt::Key_Delete, Qt::NoModifier);
    QApplication::sendEvent(canvas, &del);
    QCOMPARE(canvas->lines().segments().size(), std::size_t(0));
    editor_->undoStack()->undo();
    QCOMPARE(canvas->lines().segments().size(), std::size_t(1));

    // Drag it 10 px down on screen: the wall moves in the world by that much.
    canvas->setSelectedLines({0});
    mouse(canvas, QEvent::MouseButtonPress, Qt::LeftButton, mid, Qt::LeftButton);
    mouse(canvas, QEvent::MouseMove, Qt::NoButton, mid + QPointF(0, 10), Qt::LeftButton);
    mouse(canvas, QEvent::MouseButtonRelease, Qt::LeftButton, mid + QPointF(0, 10), Qt::NoButton);
    const double moved = wall.start.y - canvas->lines().segments()[0].start.y;
    QVERIFY2(std::abs(moved - 10.0 / canvas->pixelsPerMetre()) < 1e-6, qPrintable(QString::number(moved)));

    // Two new collinear segments with the Add line tool, joined into one.
    canvas->setTool(GridEditorCanvas::Tool::AddLine);
    auto addLine = [&](QPointF a, QPointF b) {
      mouse(canvas, QEvent::MouseButtonPress, Qt::LeftButton, canvas->worldToWidget(a), Qt::LeftButton);
      mouse(canvas, QEvent::MouseMove, Qt::NoButton, canvas->worldToWidget(b), Qt::LeftButton);
      mouse(canvas, QEvent::MouseButtonRelease, Qt::LeftButton, canvas->worldToWidget(b), Qt::NoButton);
    };
    addLine({1.0, 0.5}, {2.0, 0.5});
    addLine({2.5, 0.5}, {3.5, 0.5});
    QCOMPARE(canvas->lines().segments().size(), std::size_t(3));
    canvas->setSelectedLines({1, 2});
    QVERIFY(canvas->joinSelectedLines());
    QCOMPARE(canvas->lines().segments().size(), std::size_t(2));
    QVERIFY(std::abs(canvas->lines().segments()[1].length() - 2.5) < 1e-6);

    // Save and open: the same segments.
    const QString linesPath = dir.filePath(QStringLiteral("lines.xml"));
    QVERIFY2(editor_->saveLines(linesPath), qPrintable(editor_->errorText()));
    const maps::LineMap saved = canvas->lines();
    GridEditorWidget other;
    QVERIFY2(other.openLines(linesPath), qPrintable(other.errorText()));
    QCOMPARE(other.canvas()->lines().segments().size(), saved.segments().size());
    for (std::size_t i = 0; i < saved.segments().size(); ++i)
      QVERIFY(std::abs(other.canvas()->lines().segments()[i].end.x - saved.segments()[i].end.x) < 1e-9);
  }

 private:
  std::unique_ptr<GridEditorWidget> editor_;
};

QTEST_MAIN(TestGridEditor)
#include "test_grid_editor.moc"
