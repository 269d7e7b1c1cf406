// Repaint time of the grid editor's canvas (issue 7): a 4000 × 4000 px floor plan at
// 2.5 cm/px (100 × 100 m) under its automatic grid of 5 cm cells (2000 × 2000 cells), in a
// 1280 × 800 canvas, at several zoom levels (whole plan, 1, 4 and 16 screen pixels per
// cell), while panning, and during a brush stroke (one mouse move painting cells, then the
// frame). Target: under 16 ms per frame at full zoom-out and during a stroke. Offscreen
// (QT_QPA_PLATFORM=offscreen is set unless the caller chose a platform); prints figures.
#include "widgets/maps/grid_editor_canvas.h"

#include "maps/automatic_grid.h"

#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include <QApplication>
#include <QImage>
#include <QMouseEvent>
#include <QUndoStack>

#include <cstdlib>
#include <memory>

namespace {

using namespace cairn;
using namespace cairn::widgets;

constexpr int kPlanPx = 4000;
constexpr double kCmPerPixel = 2.5;
constexpr double kCellCm = 5.0;

// An office floor: outer wall, rows of rooms with doors off two corridors, some clutter.
cv::Mat officePlan() {
  const int wall = 10, room = 240;
  cv::Mat p(kPlanPx, kPlanPx, CV_8UC1, cv::Scalar(255));
  cv::rectangle(p, {0, 0}, {kPlanPx - 1, kPlanPx - 1}, cv::Scalar(0), 2 * wall);
  for (int a = room; a < kPlanPx; a += room) {
    cv::rectangle(p, {a - wall / 2, 0}, {a + wall / 2, kPlanPx}, cv::Scalar(0), cv::FILLED);
    cv::rectangle(p, {0, a - wall / 2}, {kPlanPx, a + wall / 2}, cv::Scalar(0), cv::FILLED);
  }
  for (int a = room / 2; a < kPlanPx; a += room) {  // a door in every wall piece
    cv::rectangle(p, {a - 18, 0}, {a + 18, kPlanPx}, cv::Scalar(255), cv::FILLED);
  }
  for (int y = 60; y < kPlanPx; y += 97)
    for (int x = 40; x < kPlanPx; x += 131) cv::circle(p, {x, y}, 6, cv::Scalar(90), cv::FILLED);  // furniture
  return p;
}

struct Fixture {
  QUndoStack undo;
  GridEditorCanvas canvas{&undo};
  QImage frame{1280, 800, QImage::Format_ARGB32_Premultiplied};

  Fixture() {
    canvas.resize(frame.size());
    const cv::Mat plan = officePlan();
    canvas.setPlan(plan);
    GridEditorState s = canvas.state();
    s.cmPerPixel = kCmPerPixel;
    maps::AutomaticGridOptions o;
    o.cellWidthCm = o.cellHeightCm = kCellCm;
    o.cmPerPixel = kCmPerPixel;
    auto grid = maps::automaticGridFromPlan(plan, o);
    if (grid) s.grid = std::move(grid.value());
    canvas.changeState(s, QStringLiteral("bench"));
    canvas.fitAll();
  }
  void render() { canvas.render(&frame); }
  /// The view with `pixelsPerCell` screen pixels per cell, centred on the plan.
  void zoom(double pixelsPerCell) {
    if (pixelsPerCell <= 0) return canvas.fitAll();
    canvas.setView(canvas.planRect().center(), pixelsPerCell / (kCellCm / 100.0));
  }
};

Fixture &fixture() {
  static std::unique_ptr<Fixture> f;
  if (!f) f = std::make_unique<Fixture>();
  return *f;
}

// Arg: screen pixels per cell ×10 (0 = whole plan).
void BM_RepaintAtZoom(benchmark::State &state) {
  Fixture &f = fixture();
  f.zoom(static_cast<double>(state.range(0)) / 10.0);
  f.render();  // first frame builds whatever is cached
  for (auto _ : state) f.render();
  state.counters["px_per_m"] = f.canvas.pixelsPerMetre();
  state.counters["cells"] = static_cast<double>(f.canvas.grid().cellCount());
}
BENCHMARK(BM_RepaintAtZoom)->Arg(0)->Arg(10)->Arg(40)->Arg(160)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Panning by 7 px per frame (each frame a new view).
void BM_RepaintWhilePanning(benchmark::State &state) {
  Fixture &f = fixture();
  f.zoom(static_cast<double>(state.range(0)) / 10.0);
  f.render();
  int step = 0;
  for (auto _ : state) {
    ++step;
    f.canvas.panPixels(QPointF(step % 40 < 20 ? 7 : -7, step % 20 < 10 ? 3 : -3));
    f.render();
  }
}
BENCHMARK(BM_RepaintWhilePanning)->Arg(0)->Arg(40)->Arg(160)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// A brush stroke (radius 2 cells) across the view: each iteration one mouse move that paints,
// then the frame. Arg as BM_RepaintAtZoom.
void BM_RepaintDuringStroke(benchmark::State &state) {
  Fixture &f = fixture();
  f.zoom(static_cast<double>(state.range(0)) / 10.0);
  f.canvas.setTool(GridEditorCanvas::Tool::Brush);
  f.canvas.setBrushRadius(2);
  const QPointF from(300, 100);  // on the grid at every zoom (at full zoom-out it spans x 250…1030)
  auto send = [&](QEvent::Type type, QPointF at, Qt::MouseButton button, Qt::MouseButtons held) {
    QMouseEvent e(type, at, f.canvas.mapToGlobal(at), button, held, Qt::NoModifier);
    QApplication::sendEvent(&f.canvas, &e);
  };
  const std::size_t occupiedBefore = f.canvas.grid().count(maps::CellState::Occupied);
  send(QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
  f.render();
  int i = 0;
  QPointF at = from;
  for (auto _ : state) {
    ++i;
    at = QPointF(300 + (i * 5) % 700, 100 + (i / 140 * 9) % 600);
    send(QEvent::MouseMove, at, Qt::NoButton, Qt::LeftButton);
    f.render();
  }
  send(QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton);
  // The stroke really painted (its cells are in the frames measured above).
  state.counters["cells_painted"] = static_cast<double>(f.canvas.grid().count(maps::CellState::Occupied) - occupiedBefore);
  f.undo.undo();  // the other benchmarks see the generated grid
}
BENCHMARK(BM_RepaintDuringStroke)->Arg(0)->Arg(40)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

int main(int argc, char **argv) {
  if (!std::getenv("QT_QPA_PLATFORM")) setenv("QT_QPA_PLATFORM", "offscreen", 0);
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
