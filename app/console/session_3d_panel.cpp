#include "console/session_3d_panel.h"

#include "widgets/view3d/vtk_view_widget.h"

#include <QBoxLayout>
#include <QComboBox>
#include <QDateTime>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>

#include <algorithm>
#include <cmath>

namespace cairn::console {

namespace {
constexpr int kSliderSteps = 1000;

/// The box layout under `layout` that holds `widget` directly (the page may nest one, as
/// the live view sits beside its legend).
QBoxLayout *boxHolding(QLayout *layout, QWidget *widget) {
  if (!layout) return nullptr;
  if (layout->indexOf(widget) >= 0) return qobject_cast<QBoxLayout *>(layout);
  for (int i = 0; i < layout->count(); ++i)
    if (QBoxLayout *inner = boxHolding(layout->itemAt(i)->layout(), widget)) return inner;
  return nullptr;
}
}  // namespace

Session3dPanel::Session3dPanel(QWidget *live, ViewFactory makeView, QWidget *parent)
    : QWidget(parent), live_(live), makeView_(std::move(makeView)) {
  setObjectName(QStringLiteral("session3dPanel"));
  auto *row = new QHBoxLayout(this);
  row->setContentsMargins(4, 2, 4, 2);
  row->addWidget(new QLabel(tr("Show:"), this));
  chooser_ = new QComboBox(this);
  chooser_->setObjectName(QStringLiteral("session3dChooser"));
  chooser_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  chooser_->setToolTip(tr("The live team, or a recorded session of the team database up to the slider's time"));
  chooser_->addItem(tr("Live team"), qint64{0});
  row->addWidget(chooser_);
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setObjectName(QStringLiteral("session3dSlider"));
  slider_->setRange(0, kSliderSteps);
  slider_->setEnabled(false);
  slider_->setToolTip(tr("Session time: the view shows every pose and scan up to here"));
  row->addWidget(slider_, 1);
  time_ = new QLabel(this);
  time_->setObjectName(QStringLiteral("session3dTime"));
  time_->setMinimumWidth(
      time_->fontMetrics().horizontalAdvance(QStringLiteral("0000.0 s / 0000.0 s  0000-00-00 00:00:00  0000 scans")));
  row->addWidget(time_);
  coalesce_.setSingleShot(true);
  coalesce_.setInterval(30);
  connect(&coalesce_, &QTimer::timeout, this, &Session3dPanel::apply);
  connect(slider_, &QSlider::valueChanged, this, [this] { coalesce_.start(); });
  connect(chooser_, &QComboBox::activated, this, [this](int index) {
    if (const QString error = showSession(chooser_->itemData(index).toLongLong()); !error.isEmpty()) emit problem(error);
  });
}

Session3dPanel::~Session3dPanel() = default;

QString Session3dPanel::setDatabase(const StoreSettings &settings) {
  settings_ = settings;
  const QSignalBlocker block(chooser_);
  while (chooser_->count() > 1) chooser_->removeItem(1);
  // A --db file the console is about to create holds no session yet: nothing to offer, no error.
  if (settings.engine == StoreEngine::Sqlite && !QFileInfo::exists(settings.sqlitePath)) return {};
  std::vector<ViewableSession> sessions;
  const QString error = Session3dSource::listSessions(settings, &sessions);
  for (const ViewableSession &s : sessions)
    chooser_->addItem(tr("#%1 %2 (%3, %4 s)").arg(s.id).arg(s.name, s.source).arg(s.lastS - s.firstS, 0, 'f', 0), s.id);
  return error;
}

QString Session3dPanel::showSession(qint64 sessionId) {
  coalesce_.stop();
  if (sessionId == 0) {
    showLive();
    return {};
  }
  auto source = std::make_unique<Session3dSource>(settings_);
  if (QString error = source->open(sessionId); !error.isEmpty()) return error;
  source_ = std::move(source);
  const int index = chooser_->findData(sessionId);
  if (index >= 0) {
    const QSignalBlocker block(chooser_);
    chooser_->setCurrentIndex(index);
  }
  replaceView();
  live_->hide();
  slider_->setEnabled(true);
  {
    const QSignalBlocker block(slider_);
    slider_->setValue(0);
  }
  apply();
  return {};
}

void Session3dPanel::setPosition(double fraction) {
  {
    const QSignalBlocker block(slider_);
    slider_->setValue(static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * kSliderSteps)));
  }
  coalesce_.stop();
  apply();
}

double Session3dPanel::shownTimeS() const { return source_ ? source_->shownUntilS() : 0.0; }

void Session3dPanel::showLive() {
  if (viewWidget_) {
    viewWidget_->deleteLater();
    viewWidget_ = nullptr;
    view_ = nullptr;
  }
  source_.reset();
  live_->show();
  slider_->setEnabled(false);
  time_->clear();
  const QSignalBlocker block(chooser_);
  chooser_->setCurrentIndex(0);
}

void Session3dPanel::replaceView() {
  QWidget *old = viewWidget_;
  const auto [widget, view] = makeView_(live_->parentWidget());
  viewWidget_ = widget;
  view_ = view;
  viewWidget_->setObjectName(QStringLiteral("session3dView"));
  // In the live view's place in its page layout.
  if (QBoxLayout *box = boxHolding(live_->parentWidget()->layout(), old ? old : live_)) {
    const int at = box->indexOf(old ? old : live_);
    box->insertWidget(at >= 0 ? at + 1 : box->count(), viewWidget_, 1);
  }
  if (old) {
    old->hide();
    old->deleteLater();
  }
  viewWidget_->show();
}

void Session3dPanel::apply() {
  if (!source_ || !view_) return;
  const ViewableSession &s = source_->session();
  const double t = s.firstS + (s.lastS - s.firstS) * slider_->value() / kSliderSteps;
  if (source_->needsRebuild(t)) {  // backwards: the scene only grows, so start from an empty one
    replaceView();
    source_->restart();
    ++rebuilds_;
  }
  if (const QString error = source_->showUntil(t, view_); !error.isEmpty()) emit problem(error);
  // A dataset clock (CARMEN: seconds since the log began) has no date to show.
  constexpr double kYear2000S = 946684800;
  const QString when =
      t > kYear2000S ? QDateTime::fromMSecsSinceEpoch(std::llround(t * 1000)).toString(QStringLiteral("yyyy-MM-dd hh:mm:ss  "))
                     : QString();
  const QString map =
      source_->featuresShownAtS() > 0
          ? tr(", map of %1 s (%2 lines)").arg(source_->featuresShownAtS() - s.firstS, 0, 'f', 1).arg(source_->linesShown())
          : QString();
  time_->setText(tr("%1 s / %2 s  %3%4 scans%5")
                     .arg(t - s.firstS, 0, 'f', 1)
                     .arg(s.lastS - s.firstS, 0, 'f', 1)
                     .arg(when)
                     .arg(source_->scansShown())
                     .arg(map));
}

}  // namespace cairn::console
