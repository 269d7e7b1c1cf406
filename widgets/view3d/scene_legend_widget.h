#pragma once
// The 3D view's legend beside it: a swatch and a name for every symbol the scene draws
// now (TeamSceneBuilder::legend()), so robots, scans, SLAM walls, landmarks and ellipses
// can be told apart without knowing the palette. A side panel, not an overlay: the VTK view
// lives in a native window of its own, which Qt cannot draw over.

#include "widgets/view3d/team_scene_builder.h"

#include <QWidget>

#include <vector>

class QLabel;

namespace cairn::view3d {

class SceneLegendWidget : public QWidget {
  Q_OBJECT
 public:
  explicit SceneLegendWidget(QWidget *parent = nullptr);

  /// Redraws only when the entries changed (called on the view's frame timer).
  void showEntries(const std::vector<LegendEntry> &entries);
  /// The entries' labels as shown, for tests.
  QStringList labels() const;

 private:
  QLabel *text_ = nullptr;
  std::vector<LegendEntry> shown_;
};

}  // namespace cairn::view3d
