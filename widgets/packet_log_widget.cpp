#include "packet_log_widget.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QSplitter>
#include <QTableView>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>

namespace cairn::widgets {

namespace {
constexpr qint64 kRateIntervalMs = 1000;
}

PacketLogWidget::PacketLogWidget(std::size_t capacity, QWidget *parent) : QWidget(parent) {
  model_ = new PacketLogModel(capacity, this);

  robotChooser_ = new QComboBox(this);
  robotChooser_->setObjectName(QStringLiteral("robotFilter"));
  robotChooser_->addItem(tr("All robots"), -1);
  robotChooser_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  nameFilter_ = new QLineEdit(this);
  nameFilter_->setObjectName(QStringLiteral("packetNameFilter"));
  nameFilter_->setPlaceholderText(tr("packet name contains…"));
  nameFilter_->setClearButtonEnabled(true);
  pause_ = new QCheckBox(tr("Pause"), this);
  auto *clear = new QPushButton(tr("Clear"), this);
  summary_ = new QLabel(this);

  auto *filters = new QHBoxLayout;
  filters->addWidget(new QLabel(tr("Robot"), this));
  filters->addWidget(robotChooser_);
  filters->addWidget(new QLabel(tr("Packet"), this));
  filters->addWidget(nameFilter_, 1);
  filters->addWidget(pause_);
  filters->addWidget(clear);
  filters->addWidget(summary_);

  view_ = new QTableView(this);
  view_->setObjectName(QStringLiteral("packetLogView"));
  view_->setModel(model_);
  view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  view_->setWordWrap(false);
  view_->setAlternatingRowColors(true);
  view_->verticalHeader()->hide();
  // Fixed row heights keep scrolling through 20 000 rows cheap.
  view_->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  view_->verticalHeader()->setDefaultSectionSize(view_->fontMetrics().height() + 6);
  view_->horizontalHeader()->setStretchLastSection(true);
  const int digit = view_->fontMetrics().horizontalAdvance(QLatin1Char('0'));
  view_->setColumnWidth(PacketLogModel::TimeColumn, digit * 14);
  view_->setColumnWidth(PacketLogModel::RobotColumn, digit * 7);
  view_->setColumnWidth(PacketLogModel::DirectionColumn, digit * 8);
  view_->setColumnWidth(PacketLogModel::TypeColumn, digit * 6);
  view_->setColumnWidth(PacketLogModel::NameColumn, digit * 22);
  view_->setColumnWidth(PacketLogModel::FieldsColumn, digit * 60);

  typeCounts_ = new QTableWidget(0, 3, this);
  typeCounts_->setObjectName(QStringLiteral("packetTypeCounts"));
  typeCounts_->setHorizontalHeaderLabels({tr("Packet"), tr("Count"), tr("Rate /s")});
  typeCounts_->verticalHeader()->hide();
  typeCounts_->verticalHeader()->setDefaultSectionSize(view_->fontMetrics().height() + 6);
  typeCounts_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  typeCounts_->setSelectionMode(QAbstractItemView::NoSelection);
  typeCounts_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  typeCounts_->setColumnWidth(1, digit * 8);
  typeCounts_->setColumnWidth(2, digit * 7);

  auto *splitter = new QSplitter(Qt::Horizontal, this);
  splitter->addWidget(view_);
  splitter->addWidget(typeCounts_);
  splitter->setStretchFactor(0, 4);
  splitter->setStretchFactor(1, 1);
  splitter->setSizes({900, 260});

  auto *layout = new QVBoxLayout(this);
  layout->addLayout(filters);
  layout->addWidget(splitter, 1);

  connect(robotChooser_, &QComboBox::currentIndexChanged, this, [this] { applyFilter(); });
  connect(nameFilter_, &QLineEdit::textChanged, this, [this] { applyFilter(); });
  connect(pause_, &QCheckBox::toggled, this, [this](bool on) { paused_ = on; });
  connect(clear, &QPushButton::clicked, this, [this] {
    model_->clear();
    typeCounts_->setRowCount(0);
  });
}

void PacketLogWidget::addReport(const DecodedReport &report) { model_->append(PacketLogEntry::fromReport(report)); }

void PacketLogWidget::addDecodeFailure(uint8_t robot, const ReceivedPacket &packet, const QString &error) {
  model_->append(PacketLogEntry::fromDecodeFailure(robot, packet, error));
}

void PacketLogWidget::addRejection(const QString &link, const Rejection &rejection, qint64 nowMs) {
  model_->append(PacketLogEntry::fromRejection(link, rejection, nowMs));
}

void PacketLogWidget::refresh(qint64 nowMs) {
  if (!paused_) {
    QScrollBar *bar = view_->verticalScrollBar();
    const bool following = bar->value() >= bar->maximum() - 2;  // at the bottom: keep following new rows
    model_->sync();
    if (following) view_->scrollToBottom();
  }
  refreshRobotChooser();
  if (lastRateMs_ == 0) lastRateMs_ = nowMs;
  if (nowMs - lastRateMs_ >= kRateIntervalMs) {
    model_->updateRates((nowMs - lastRateMs_) / 1000.0);
    lastRateMs_ = nowMs;
    refreshTypeCounts();
  }
  summary_->setText(tr("%1 stored (max %2), %3 shown%4")
                        .arg(model_->storedCount())
                        .arg(model_->capacity())
                        .arg(model_->rowCount())
                        .arg(paused_ ? tr(", paused") : QString()));
}

void PacketLogWidget::setRobotFilter(int robot) {
  if (robot >= 0 && robotChooser_->findData(robot) < 0) robotChooser_->addItem(tr("Robot %1").arg(robot), robot);
  robotChooser_->setCurrentIndex(robotChooser_->findData(robot));
}

void PacketLogWidget::setPacketNameFilter(const QString &text) { nameFilter_->setText(text); }

void PacketLogWidget::setPaused(bool paused) { pause_->setChecked(paused); }

QList<QPair<QString, quint64>> PacketLogWidget::shownTypeCounts() const {
  QList<QPair<QString, quint64>> rows;
  for (int row = 0; row < typeCounts_->rowCount(); ++row)
    rows.append({typeCounts_->item(row, 0)->text(), typeCounts_->item(row, 1)->text().toULongLong()});
  return rows;
}

void PacketLogWidget::applyFilter() {
  PacketLogFilter filter;
  filter.robot = robotChooser_->currentData().toInt();
  filter.nameContains = nameFilter_->text().trimmed();
  model_->setFilter(filter);
  view_->scrollToBottom();
}

void PacketLogWidget::refreshRobotChooser() {
  QList<int> robots = model_->robotsSeen().values();
  std::sort(robots.begin(), robots.end());
  for (int robot : robots) {
    if (robotChooser_->findData(robot) >= 0) continue;
    int index = 1;  // keep the robots in ID order after "All robots"
    while (index < robotChooser_->count() && robotChooser_->itemData(index).toInt() < robot) ++index;
    robotChooser_->insertItem(index, tr("Robot %1").arg(robot), robot);
  }
}

void PacketLogWidget::refreshTypeCounts() {
  const auto &counts = model_->typeCounts();
  typeCounts_->setRowCount(static_cast<int>(counts.size()));
  int row = 0;
  for (auto it = counts.cbegin(); it != counts.cend(); ++it, ++row) {
    const QString values[3] = {it.key(), QString::number(it->count), QString::number(it->perSecond, 'f', 1)};
    for (int column = 0; column < 3; ++column) {
      QTableWidgetItem *item = typeCounts_->item(row, column);
      if (!item) {
        item = new QTableWidgetItem;
        if (column > 0) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        typeCounts_->setItem(row, column, item);
      }
      if (item->text() != values[column]) item->setText(values[column]);
    }
  }
}

}  // namespace cairn::widgets
