#include "widgets/waypoint_list_widget.h"

#include "widgets/confirm_guard.h"

#include <QAbstractButton>
#include <QBrush>
#include <QButtonGroup>
#include <QColor>
#include <QDoubleSpinBox>
#include <QFont>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QStyledItemDelegate>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>
#include <numbers>

namespace cairn::widgets {

namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Spin boxes with the wire's resolution: mm for x and y, 0.1° for θ (the wire holds mrad).
class WaypointDelegate : public QStyledItemDelegate {
 public:
  using QStyledItemDelegate::QStyledItemDelegate;
  QWidget *createEditor(QWidget *parent, const QStyleOptionViewItem &, const QModelIndex &index) const override {
    auto *box = new QDoubleSpinBox(parent);
    box->setFrame(false);
    if (index.column() == WaypointListWidget::ThetaColumn) {
      box->setRange(-180.0, 180.0);
      box->setDecimals(1);
      box->setSuffix(QStringLiteral(" °"));
      box->setWrapping(true);
    } else {
      box->setRange(-2000.0, 2000.0);  // i32 mm holds far more; a room-sized robot needs less
      box->setDecimals(3);
      box->setSingleStep(0.1);
      box->setSuffix(QStringLiteral(" m"));
    }
    return box;
  }
  void setEditorData(QWidget *editor, const QModelIndex &index) const override {
    static_cast<QDoubleSpinBox *>(editor)->setValue(index.data(Qt::EditRole).toDouble());
  }
  void setModelData(QWidget *editor, QAbstractItemModel *model, const QModelIndex &index) const override {
    auto *box = static_cast<QDoubleSpinBox *>(editor);
    box->interpretText();
    model->setData(index, box->value(), Qt::EditRole);
  }
};

QString phaseName(int phase) {
  switch (phase) {
    case 0: return QObject::tr("idle");
    case 1: return QObject::tr("turn to goal");
    case 2: return QObject::tr("drive");
    case 3: return QObject::tr("turn to heading");
    default: return QObject::tr("phase %1").arg(phase);
  }
}
QString modeName(int mode) {
  switch (mode) {
    case 0: return QObject::tr("manual");
    case 1: return QObject::tr("semi-autonomous");
    case 2: return QObject::tr("autonomous");
    default: return QObject::tr("mode %1").arg(mode);
  }
}
}  // namespace

WaypointListWidget::WaypointListWidget(QWidget *parent) : QWidget(parent) {
  qRegisterMetaType<Waypoint>();
  robotLabel_ = new QLabel(this);
  robotLabel_->setObjectName(QStringLiteral("waypointRobot"));
  QFont bold = robotLabel_->font();
  bold.setBold(true);
  robotLabel_->setFont(bold);

  table_ = new QTableWidget(0, ColumnCount, this);
  table_->setObjectName(QStringLiteral("waypointTable"));
  // The map frame: the Map tab's (x right, y up, metres from the world map's origin).
  table_->setHorizontalHeaderLabels({tr("x (m, map)"), tr("y (m, map)"), tr("θ (°, map)")});
  table_->setToolTip(tr("Waypoints in the map frame, as the Map tab shows it; click on the Map tab to place them"));
  table_->setItemDelegate(new WaypointDelegate(table_));
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                          QAbstractItemView::AnyKeyPressed);

  auto button = [this](const QString &text, const char *name, const QString &tip) {
    auto *b = new QPushButton(text, this);
    b->setObjectName(QLatin1String(name));
    b->setToolTip(tip);
    return b;
  };
  add_ = button(tr("Add"), "waypointAdd", tr("Add a waypoint after the selected one (0.5 m beyond it)"));
  remove_ = button(tr("Remove"), "waypointRemove", tr("Remove the selected waypoint"));
  up_ = button(tr("Up"), "waypointUp", tr("Move the selected waypoint earlier in the tour"));
  down_ = button(tr("Down"), "waypointDown", tr("Move the selected waypoint later in the tour"));
  clear_ = button(tr("Clear"), "waypointClear", tr("Empty the list (Send then clears the robot's tour)"));
  send_ = button(tr("Send to robot"), "waypointSend", tr("Replace the robot's tour with this list"));

  auto *edit = new QHBoxLayout;
  for (QPushButton *b : {add_, remove_, up_, down_, clear_}) edit->addWidget(b);
  edit->addStretch(1);
  edit->addWidget(send_);

  auto *modeBox = new QGroupBox(tr("Control mode"), this);
  auto *modeRow = new QHBoxLayout(modeBox);
  modes_ = new QButtonGroup(this);
  modes_->setExclusive(true);
  const QStringList names{tr("Manual"), tr("Semi-autonomous"), tr("Autonomous")};
  const QStringList tips{tr("The joystick drives; waypoints are ignored"),
                         tr("Waypoints are followed; the joystick overrides while it sends"),
                         tr("Waypoints are followed, obstacles avoided; the joystick is ignored")};
  for (int m = 0; m < 3; ++m) {
    auto *b = new QPushButton(names[m], modeBox);
    b->setCheckable(true);
    b->setObjectName(QStringLiteral("mode%1").arg(m));
    b->setToolTip(tips[m]);
    modes_->addButton(b, m);
    modeRow->addWidget(b);
  }

  auto *navBox = new QGroupBox(tr("Navigation (live)"), this);
  auto *nav = new QFormLayout(navBox);
  mode_ = new QLabel(tr("—"), navBox);
  phase_ = new QLabel(tr("—"), navBox);
  phase_->setObjectName(QStringLiteral("navigationPhase"));
  index_ = new QLabel(tr("—"), navBox);
  index_->setObjectName(QStringLiteral("navigationIndex"));
  distance_ = new QLabel(tr("—"), navBox);
  age_ = new QLabel(tr("no report yet"), navBox);
  nav->addRow(tr("Mode"), mode_);
  nav->addRow(tr("Phase"), phase_);
  nav->addRow(tr("Waypoint"), index_);
  nav->addRow(tr("Distance to it"), distance_);
  nav->addRow(tr("Report"), age_);

  status_ = new QLabel(this);
  status_->setObjectName(QStringLiteral("waypointStatus"));
  status_->setWordWrap(true);

  auto *left = new QVBoxLayout;
  left->addWidget(robotLabel_);
  left->addWidget(table_, 1);
  left->addLayout(edit);
  auto *right = new QVBoxLayout;
  right->addWidget(modeBox);
  right->addWidget(navBox);
  right->addStretch(1);
  auto *columns = new QHBoxLayout;
  columns->addLayout(left, 3);
  columns->addLayout(right, 2);
  auto *layout = new QVBoxLayout(this);
  layout->addLayout(columns, 1);
  layout->addWidget(status_);

  connect(add_, &QPushButton::clicked, this, [this] {
    const QList<Waypoint> tour = waypoints();
    const int row = currentRow();
    Waypoint w;
    if (!tour.isEmpty()) {
      const Waypoint &ref = tour[row >= 0 ? row : tour.size() - 1];
      w = {ref.x + 0.5 * std::cos(ref.theta), ref.y + 0.5 * std::sin(ref.theta), ref.theta};
    }
    const int at = row >= 0 ? row + 1 : table_->rowCount();
    table_->insertRow(at);
    setRow(at, w);
    setCurrentRow(at);
    updateButtons();
    emitDraft();
  });
  connect(remove_, &QPushButton::clicked, this, &WaypointListWidget::removeCurrent);
  connect(up_, &QPushButton::clicked, this, [this] { moveCurrent(-1); });
  connect(down_, &QPushButton::clicked, this, [this] { moveCurrent(+1); });
  connect(clear_, &QPushButton::clicked, this, &WaypointListWidget::clear);
  connect(send_, &QPushButton::clicked, this, [this] { emit sendRequested(waypoints()); });
  confirmManual_ = new ConfirmGuard(modes_->button(0), this);
  connect(modes_, &QButtonGroup::idClicked, this, [this](int m) {
    if (m != 0) confirmManual_->reset();
    const QString hazard = m == 0 && tourRunning() ? tr("Manual cancels the tour robot %1 is driving (waypoint %2 of %3)")
                                                         .arg(robot_)
                                                         .arg(reportedIndex_ + 1)
                                                         .arg(reportedCount_)
                                                   : QString();
    if (!confirmManual_->pass(QStringLiteral("manual %1").arg(robot_), hazard)) {
      // Not switched: the buttons show the robot's mode again.
      if (QAbstractButton *b = modes_->button(reportedMode_)) b->setChecked(true);
      showStatus(tr("%1. Click Manual again within %2 s to switch.").arg(hazard).arg(ConfirmGuard::kConfirmWindowMs / 1000),
                 false);
      return;
    }
    emit modeRequested(m, hazard);
  });
  connect(table_, &QTableWidget::itemSelectionChanged, this, &WaypointListWidget::updateButtons);
  connect(table_, &QTableWidget::itemChanged, this, [this] {
    if (!filling_) emitDraft();
  });
  setRobot(-1);
}

void WaypointListWidget::setRobot(int robot) {
  if (robot != robot_) {
    confirmManual_->reset();
    if (robot_ >= 0) drafts_.insert(robot_, waypoints());
    robot_ = robot;
    setWaypoints(drafts_.take(robot));  // robot −1 has none: the table empties
    const StatusLine line = statuses_.value(robot);
    showStatus(line.text, line.ok);
    reportedMode_ = -1;
    reportedPhase_ = -1;
    reportedIndex_ = reportedCount_ = 0;
    navigationAtMs_ = 0;
    for (QLabel *l : {mode_, phase_, index_, distance_}) l->setText(tr("—"));
    age_->setText(tr("no report yet"));
    highlight(-1);
    if (QAbstractButton *checked = modes_->checkedButton()) {
      modes_->setExclusive(false);
      checked->setChecked(false);
      modes_->setExclusive(true);
    }
  }
  robot_ = robot;
  robotLabel_->setText(robot >= 0 ? tr("Tour for robot %1").arg(robot) : tr("No robot selected"));
  updateButtons();
}

void WaypointListWidget::setRow(int row, const Waypoint &w) {
  const double values[ColumnCount] = {w.x, w.y, w.theta * kDegPerRad};
  const bool wasFilling = filling_;
  filling_ = true;
  for (int c = 0; c < ColumnCount; ++c) {
    auto *item = table_->item(row, c);
    if (!item) {
      item = new QTableWidgetItem;
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(row, c, item);
    }
    item->setData(Qt::EditRole, c == ThetaColumn ? std::round(values[c] * 10.0) / 10.0 : std::round(values[c] * 1000.0) / 1000.0);
  }
  filling_ = wasFilling;
}

QList<Waypoint> WaypointListWidget::draftOf(int robot) const { return robot == robot_ ? waypoints() : drafts_.value(robot); }

void WaypointListWidget::emitDraft() {
  if (robot_ >= 0) emit draftChanged(robot_, waypoints());
}

bool WaypointListWidget::tourRunning() const {
  return reportedMode_ != 0 && reportedCount_ > 0 && reportedIndex_ < reportedCount_ && reportedPhase_ > 0;
}

QList<Waypoint> WaypointListWidget::waypoints() const {
  QList<Waypoint> tour;
  for (int r = 0; r < table_->rowCount(); ++r) {
    auto value = [&](int c) { return table_->item(r, c) ? table_->item(r, c)->data(Qt::EditRole).toDouble() : 0.0; };
    tour.append({value(XColumn), value(YColumn), value(ThetaColumn) / kDegPerRad});
  }
  return tour;
}

void WaypointListWidget::setWaypoints(const QList<Waypoint> &tour) {
  filling_ = true;
  table_->setRowCount(0);
  for (const Waypoint &w : tour) addWaypoint(w);
  filling_ = false;
  highlight(-1);
  updateButtons();
  emitDraft();
}

void WaypointListWidget::addWaypoint(const Waypoint &w) {
  const int row = table_->rowCount();
  table_->insertRow(row);
  setRow(row, w);
  updateButtons();
  if (!filling_) emitDraft();
}

int WaypointListWidget::currentRow() const {
  const auto rows = table_->selectionModel()->selectedRows();
  return rows.isEmpty() ? -1 : rows.first().row();
}

void WaypointListWidget::setCurrentRow(int row) {
  if (row < 0 || row >= table_->rowCount())
    table_->clearSelection();
  else
    table_->selectRow(row);
}

void WaypointListWidget::removeCurrent() {
  const int row = currentRow();
  if (row < 0) return;
  table_->removeRow(row);
  const int last = table_->rowCount() - 1;  // a named value: GCC -O3 flags std::min on a temporary
  if (last >= 0) setCurrentRow(row < last ? row : last);
  highlight(-1);
  updateButtons();
  emitDraft();
}

void WaypointListWidget::moveCurrent(int delta) {
  const int row = currentRow();
  const int to = row + delta;
  if (row < 0 || to < 0 || to >= table_->rowCount()) return;
  QList<Waypoint> tour = waypoints();
  tour.swapItemsAt(row, to);
  setRow(row, tour[row]);
  setRow(to, tour[to]);
  setCurrentRow(to);
  highlight(-1);
  emitDraft();
}

void WaypointListWidget::clear() {
  table_->setRowCount(0);
  highlight(-1);
  updateButtons();
  emitDraft();
}

void WaypointListWidget::updateButtons() {
  const int row = currentRow();
  remove_->setEnabled(row >= 0);
  up_->setEnabled(row > 0);
  down_->setEnabled(row >= 0 && row + 1 < table_->rowCount());
  clear_->setEnabled(table_->rowCount() > 0);
  send_->setEnabled(robot_ >= 0);
  send_->setText(table_->rowCount() > 0 ? tr("Send %1 to robot").arg(table_->rowCount()) : tr("Send (clears the robot's tour)"));
  for (QAbstractButton *b : modes_->buttons()) b->setEnabled(robot_ >= 0);
}

void WaypointListWidget::highlight(int index) {
  if (index == highlighted_) return;
  const QBrush none;
  const QBrush current(QColor(0xFF, 0xE8, 0x9A));
  for (int r : {highlighted_, index}) {
    if (r < 0 || r >= table_->rowCount()) continue;
    for (int c = 0; c < ColumnCount; ++c)
      if (auto *item = table_->item(r, c)) item->setBackground(r == index ? current : none);
  }
  highlighted_ = index;
}

void WaypointListWidget::showNavigation(const DecodedPayload &nav, qint64 receivedAtMs, int listStart, int tourLength) {
  navigationAtMs_ = receivedAtMs;
  reportedMode_ = static_cast<int>(nav.value("mode", -1));
  reportedPhase_ = static_cast<int>(nav.value("phase", -1));
  // The robot counts in the list it holds; the operator counts along the whole tour.
  const int listIndex = static_cast<int>(nav.value("index", 0));
  const int listCount = static_cast<int>(nav.value("count", 0));
  const int start = tourLength >= 0 ? listStart : 0;
  reportedIndex_ = listIndex + start;
  reportedCount_ = tourLength >= 0 && listCount > 0 ? std::max(tourLength, listCount + start) : listCount;
  const int index = reportedIndex_, count = reportedCount_;
  mode_->setText(modeName(reportedMode_));
  phase_->setText(phaseName(reportedPhase_));
  index_->setText(count == 0       ? tr("no tour")
                  : index >= count ? tr("tour done (%1 waypoints)").arg(count)
                                   : tr("%1 of %2").arg(index + 1).arg(count));
  distance_->setText(index < count ? tr("%1 m").arg(nav.value("distance"), 0, 'f', 3) : tr("—"));
  if (!confirmManual_->armed())
    if (QAbstractButton *b = modes_->button(reportedMode_); b && !b->isChecked()) b->setChecked(true);
  highlight(index < count && count == table_->rowCount() ? index : -1);
}

void WaypointListWidget::showAge(qint64 nowMs) {
  if (navigationAtMs_ == 0) return;
  age_->setText(tr("%1 s ago").arg((nowMs - navigationAtMs_) / 1000.0, 0, 'f', 1));
}

void WaypointListWidget::showRobotStatus(int robot, const QString &text, bool ok) {
  if (robot == robot_)
    showStatus(text, ok);
  else
    statuses_.insert(robot, {text, ok});
}

void WaypointListWidget::showStatus(const QString &text, bool ok) {
  statuses_.insert(robot_, {text, ok});
  status_->setText(text);
  status_->setStyleSheet(ok ? QString() : QStringLiteral("color: #c01010;"));
}

QString WaypointListWidget::statusText() const { return status_->text(); }

QString WaypointListWidget::navigationText() const {
  return QStringLiteral("%1, %2, %3, %4").arg(mode_->text(), phase_->text(), index_->text(), distance_->text());
}

}  // namespace cairn::widgets
