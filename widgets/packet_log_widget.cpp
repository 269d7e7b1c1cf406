#include "widgets/packet_log_widget.h"

#include "widgets/packet_detail_widget.h"

#include <QCheckBox>
#include <QDateTime>
#include <QFile>
#include <QFileDialog>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTextStream>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QFontDatabase>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QSpinBox>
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
  directionChooser_ = new QComboBox(this);
  directionChooser_->setObjectName(QStringLiteral("directionFilter"));
  directionChooser_->addItem(tr("Both directions"), int(PacketLogFilter::Direction::Any));
  directionChooser_->addItem(tr("In (reports)"), int(PacketLogFilter::Direction::In));
  directionChooser_->addItem(tr("Out (commands)"), int(PacketLogFilter::Direction::Out));
  directionChooser_->addItem(tr("Rejected / undecodable"), int(PacketLogFilter::Direction::Rejected));
  search_ = new QLineEdit(this);
  search_->setObjectName(QStringLiteral("packetSearch"));
  search_->setPlaceholderText(tr("search fields and bytes…"));
  search_->setClearButtonEnabled(true);
  nameFilter_->setMinimumWidth(nameFilter_->fontMetrics().horizontalAdvance(nameFilter_->placeholderText()) + 40);
  search_->setMinimumWidth(search_->fontMetrics().horizontalAdvance(search_->placeholderText()) + 40);
  pause_ = new QCheckBox(tr("Pause"), this);
  follow_ = new QCheckBox(tr("Follow newest"), this);
  follow_->setObjectName(QStringLiteral("packetFollow"));
  follow_->setChecked(true);
  follow_->setToolTip(tr("Keep the newest packet in view; selecting a row stops following so it stays put"));
  exportStatus_ = new QLabel(this);
  exportStatus_->setObjectName(QStringLiteral("packetExportStatus"));
  auto *clear = new QPushButton(tr("Clear"), this);
  auto *exportButton = new QPushButton(tr("Export…"), this);
  exportButton->setObjectName(QStringLiteral("packetExport"));
  exportButton->setToolTip(tr("Write the selected rows (all shown rows when none is selected) as CSV or JSON lines"));
  history_ = new QSpinBox(this);
  history_->setObjectName(QStringLiteral("packetHistory"));
  history_->setRange(100, 1000000);
  history_->setSingleStep(5000);
  history_->setValue(static_cast<int>(std::min<std::size_t>(model_->capacity(), 1000000)));
  history_->setSuffix(tr(" packets"));
  history_->setToolTip(tr("How many packets the log keeps; older ones are dropped (the tree keeps the newest %1 of each type)")
                           .arg(PacketTreeWidget::kPacketsPerType));
  summary_ = new QLabel(this);

  auto *filters = new QHBoxLayout;
  filters->addWidget(new QLabel(tr("Robot"), this));
  filters->addWidget(robotChooser_);
  filters->addWidget(new QLabel(tr("Packet"), this));
  filters->addWidget(nameFilter_, 1);
  filters->addWidget(directionChooser_);
  filters->addWidget(search_, 1);
  filters->addWidget(pause_);
  filters->addWidget(follow_);
  filters->addWidget(clear);
  filters->addWidget(exportButton);
  filters->addWidget(new QLabel(tr("Keep"), this));
  filters->addWidget(history_);
  filters->addWidget(summary_);
  filters->addWidget(exportStatus_);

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

  tree_ = new PacketTreeWidget(this);
  detail_ = new PacketDetailWidget(this);
  detail_->setObjectName(QStringLiteral("packetDetail"));

  auto *left = new QSplitter(Qt::Vertical, this);
  left->addWidget(tree_);
  left->addWidget(typeCounts_);
  left->setStretchFactor(0, 3);
  left->setStretchFactor(1, 1);
  auto *middle = new QSplitter(Qt::Vertical, this);
  middle->addWidget(view_);
  middle->addWidget(detail_);
  middle->setStretchFactor(0, 4);
  middle->setStretchFactor(1, 1);
  middle->setSizes({420, 210});
  auto *splitter = new QSplitter(Qt::Horizontal, this);
  splitter->addWidget(left);
  splitter->addWidget(middle);
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 3);
  splitter->setSizes({420, 820});

  auto *layout = new QVBoxLayout(this);
  layout->addLayout(filters);
  layout->addWidget(splitter, 1);

  connect(robotChooser_, &QComboBox::currentIndexChanged, this, [this] { applyFilter(); });
  connect(nameFilter_, &QLineEdit::textChanged, this, [this] { applyFilter(); });
  connect(directionChooser_, &QComboBox::currentIndexChanged, this, [this] { applyFilter(); });
  connect(search_, &QLineEdit::textChanged, this, [this] { applyFilter(); });
  connect(exportButton, &QPushButton::clicked, this, &PacketLogWidget::exportSelection);
  connect(tree_, &PacketTreeWidget::entrySelected, this, &PacketLogWidget::showDetail);
  connect(view_->selectionModel(), &QItemSelectionModel::currentRowChanged, this, [this](const QModelIndex &current) {
    if (const PacketLogEntry *e = model_->entryAt(current.row())) showDetail(*e);
  });
  // A row clicked is a row to read: the live table no longer scrolls it away.
  connect(view_, &QAbstractItemView::pressed, this, [this] { follow_->setChecked(false); });
  connect(follow_, &QCheckBox::toggled, this, [this](bool on) {
    if (on) view_->scrollToBottom();
  });
  connect(history_, &QSpinBox::valueChanged, this, [this](int n) { model_->setCapacity(std::size_t(n)); });
  connect(pause_, &QCheckBox::toggled, this, [this](bool on) { paused_ = on; });
  connect(clear, &QPushButton::clicked, this, [this] {
    model_->clear();
    tree_->clear();
    detail_->clear();
    typeCounts_->setRowCount(0);
  });
}

void PacketLogWidget::addReport(const DecodedReport &report) {
  PacketLogEntry e = PacketLogEntry::fromReport(report);
  tree_->add(e);
  model_->append(std::move(e));
}

void PacketLogWidget::addDecodeFailure(uint8_t robot, const ReceivedPacket &packet, const QString &error) {
  PacketLogEntry e = PacketLogEntry::fromDecodeFailure(robot, packet, error);
  tree_->add(e);
  model_->append(std::move(e));
}

void PacketLogWidget::addRejection(const QString &link, const Rejection &rejection, qint64 nowMs) {
  PacketLogEntry e = PacketLogEntry::fromRejection(link, rejection, nowMs);
  tree_->add(e);
  model_->append(std::move(e));
}

void PacketLogWidget::addCommand(uint8_t robot, const Packet &packet, const ProtocolLayoutPtr &layout, qint64 nowMs) {
  PacketLogEntry e = PacketLogEntry::fromCommand(robot, packet, layout, nowMs);
  tree_->add(e);
  model_->append(std::move(e));
}

void PacketLogWidget::setDirectionFilter(PacketLogFilter::Direction direction) {
  directionChooser_->setCurrentIndex(directionChooser_->findData(int(direction)));
}

void PacketLogWidget::setSearchText(const QString &text) { search_->setText(text); }

QList<int> PacketLogWidget::selectedRows() const {
  QList<int> rows;
  for (const QModelIndex &i : view_->selectionModel()->selectedRows()) rows << i.row();
  std::sort(rows.begin(), rows.end());
  return rows;
}

bool PacketLogWidget::exportRows(const QList<int> &rows, const QString &path, QString *error) const {
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text)) {
    if (error) *error = tr("cannot write %1: %2").arg(path, file.errorString());
    return false;
  }
  QTextStream out(&file);
  const bool csv = path.endsWith(QLatin1String(".csv"), Qt::CaseInsensitive);
  auto quoted = [](QString s) {
    return QLatin1Char('"') + s.replace(QLatin1Char('"'), QStringLiteral("\"\"")) + QLatin1Char('"');
  };
  if (csv) out << "time,robot,link,direction,type,name,fields,raw\n";
  for (int row : rows) {
    const PacketLogEntry *e = model_->entryAt(row);
    if (!e) continue;
    const QString time = QDateTime::fromMSecsSinceEpoch(e->timeMs).toString(Qt::ISODateWithMs);
    if (csv) {
      out << time << ',' << (e->robot >= 0 ? QString::number(e->robot) : QString()) << ',' << quoted(e->link) << ','
          << e->directionText() << ',' << (e->type >= 0 ? QString::number(e->type) : QString()) << ',' << quoted(e->name) << ','
          << quoted(e->fields) << ',' << quoted(e->rawHex) << '\n';
    } else {
      QJsonObject o{{QStringLiteral("time"), time},
                    {QStringLiteral("time_ms"), double(e->timeMs)},
                    {QStringLiteral("direction"), e->directionText()},
                    {QStringLiteral("name"), e->name},
                    {QStringLiteral("raw"), e->rawHex}};
      // Fields as numbers (arrays as arrays) with their units; the text where nothing decodes.
      const DecodedPayload decoded =
          e->packetLayout ? decodePayload(*e->packetLayout, {reinterpret_cast<const uint8_t *>(e->payload.constData()),
                                                             static_cast<std::size_t>(e->payload.size())})
                          : DecodedPayload{{}, "undecoded"};
      if (decoded.ok()) {
        QJsonObject fields, units;
        for (const FieldValue &f : decoded.fields) {
          const QString name = QString::fromStdString(f.name);
          if (f.repeated) {
            QJsonArray values;
            for (double v : f.values) values.append(v);
            fields.insert(name, values);
          } else {
            fields.insert(name, f.value());
          }
          if (f.spec && !f.spec->unit.empty()) units.insert(name, QString::fromStdString(f.spec->unit));
        }
        o.insert(QStringLiteral("fields"), fields);
        if (!units.isEmpty()) o.insert(QStringLiteral("units"), units);
      } else {
        o.insert(QStringLiteral("detail"), e->fields);
      }
      if (e->robot >= 0) o.insert(QStringLiteral("robot"), e->robot);
      if (!e->link.isEmpty()) o.insert(QStringLiteral("link"), e->link);
      if (e->type >= 0) o.insert(QStringLiteral("type"), e->type);
      out << QJsonDocument(o).toJson(QJsonDocument::Compact) << '\n';
    }
  }
  out.flush();
  if (file.error() != QFileDevice::NoError) {
    if (error) *error = tr("cannot write %1: %2").arg(path, file.errorString());
    return false;
  }
  return true;
}

void PacketLogWidget::exportSelection() {
  QList<int> rows = selectedRows();
  if (rows.isEmpty())
    for (int r = 0; r < model_->rowCount(); ++r) rows << r;
  const QString path = QFileDialog::getSaveFileName(this, tr("Export packets"), QStringLiteral("packets.jsonl"),
                                                    tr("JSON lines (*.jsonl);;CSV (*.csv)"));
  if (path.isEmpty()) return;
  QString error;
  const bool written = exportRows(rows, path, &error);
  exportStatus_->setText(written ? tr("%1 rows written to %2").arg(rows.size()).arg(path) : error);
  exportStatus_->setStyleSheet(written ? QString() : QStringLiteral("color: #c01010;"));
}

void PacketLogWidget::showDetail(const PacketLogEntry &e) { detail_->showEntry(e); }

QString PacketLogWidget::detailText() const { return detail_->text(); }

void PacketLogWidget::refresh(qint64 nowMs) {
  if (!paused_) {
    model_->sync();
    if (follow_->isChecked()) view_->scrollToBottom();
  }
  refreshRobotChooser();
  if (!paused_) tree_->refresh(nowMs);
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

void PacketLogWidget::setHistoryLimit(int packets) { history_->setValue(packets); }

int PacketLogWidget::historyLimit() const { return history_->value(); }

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
  filter.direction = static_cast<PacketLogFilter::Direction>(directionChooser_->currentData().toInt());
  filter.textContains = search_->text().trimmed();
  model_->setFilter(filter);
  tree_->setFilter(filter);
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
