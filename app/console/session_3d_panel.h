#pragma once
// The 3D tab's recorded-session bar (issue 8): a chooser ("Live team" or a session of the
// team database), a time slider and the time shown. Choosing a session puts a view of its
// own in place of the live one and feeds it from a Session3dSource; the slider shows the
// session up to its time: forward appends, backward replaces the view by an empty one and
// rebuilds it once (slider moves are coalesced, so a drag rebuilds at most once a frame).
// Thread affinity: the GUI thread. Exists only where OpenGL is usable (MapTabs).

#include "console/session_3d_source.h"

#include <QTimer>
#include <QWidget>

#include <functional>
#include <memory>

class QComboBox;
class QLabel;
class QSlider;

namespace cairn::view3d {
class VtkViewWidget;
}

namespace cairn::console {

class Session3dPanel : public QWidget {
  Q_OBJECT
 public:
  /// A new, empty 3D view inside `parent`: the widget to lay out (a host) and its view.
  using ViewFactory = std::function<std::pair<QWidget *, view3d::VtkViewWidget *>(QWidget *parent)>;

  /// `live` is the live view's widget, hidden while a session is shown; session views are
  /// made by `makeView` and put into `viewLayout` at the live view's place.
  Session3dPanel(QWidget *live, ViewFactory makeView, QWidget *parent = nullptr);
  ~Session3dPanel() override;

  /// The database whose sessions the chooser lists; returns an error message.
  QString setDatabase(const StoreSettings &settings);
  /// Shows a session (0: back to the live team); returns an error message.
  QString showSession(qint64 sessionId);
  /// Moves the slider to a fraction 0…1 of the session and shows it there now.
  void setPosition(double fraction);
  /// The session's time the view shows (seconds since the epoch).
  double shownTimeS() const;

  view3d::VtkViewWidget *sessionView() const { return view_; }
  /// The widget laid out for the session view (its host), and the live view's.
  QWidget *sessionWidget() const { return viewWidget_; }
  QWidget *liveWidget() const { return live_; }
  Session3dSource *source() const { return source_.get(); }
  QComboBox *chooser() const { return chooser_; }
  QSlider *slider() const { return slider_; }
  QLabel *timeLabel() const { return time_; }
  int rebuilds() const { return rebuilds_; }

 signals:
  void problem(const QString &message);

 private:
  void apply();
  void replaceView();
  void showLive();

  QWidget *live_;
  ViewFactory makeView_;
  StoreSettings settings_;
  std::unique_ptr<Session3dSource> source_;
  QWidget *viewWidget_ = nullptr;
  view3d::VtkViewWidget *view_ = nullptr;
  QComboBox *chooser_ = nullptr;
  QSlider *slider_ = nullptr;
  QLabel *time_ = nullptr;
  QTimer coalesce_;
  int rebuilds_ = 0;
};

}  // namespace cairn::console
