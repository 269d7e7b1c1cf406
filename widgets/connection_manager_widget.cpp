#include "widgets/connection_manager_widget.h"

#include "widgets/link_status_widget.h"

#include <QComboBox>
#include <QDateTime>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSerialPortInfo>
#include <QSlider>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace cairn::widgets {

namespace {
constexpr int kSeekSteps = 1000;  // slider resolution over the session
const QList<qint32> kBaudRates = {9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600};
const QList<double> kSpeeds = {0.5, 1, 2, 4, 10, 100, 0};

QString hex4(quint16 v) { return QStringLiteral("%1").arg(v, 4, 16, QLatin1Char('0')); }
}  // namespace

QString SerialPortDetails::vidPid() const {
  if (!vendorId && !productId) return {};
  return QStringLiteral("%1:%2").arg(vendorId ? hex4(*vendorId) : QStringLiteral("????"),
                                     productId ? hex4(*productId) : QStringLiteral("????"));
}

QString ConnectionManagerWidget::speedText(double speed) {
  return speed > 0 ? QStringLiteral("%1×").arg(speed) : tr("as fast as possible");
}

ConnectionManagerWidget::ConnectionManagerWidget(LinkStatusWidget *status, QWidget *parent) : QWidget(parent), status_(status) {
  kinds_ = new QTabWidget(this);
  kinds_->setObjectName(QStringLiteral("linkKinds"));
  kinds_->insertTab(SerialPage, buildSerialPage(), tr("Serial"));
  kinds_->insertTab(UdpPage, buildUdpPage(), tr("UDP"));
  kinds_->insertTab(TcpPage, buildTcpPage(), tr("TCP"));
  kinds_->insertTab(ReplayPage, buildReplayPage(), tr("Replay"));

  name_ = new QLineEdit(this);
  name_->setObjectName(QStringLiteral("linkName"));
  name_->setPlaceholderText(tr("optional; the URI by default"));
  add_ = new QPushButton(tr("Add link"), this);
  add_->setObjectName(QStringLiteral("addLink"));
  connect(add_, &QPushButton::clicked, this, [this] {
    QString why;
    if (const auto s = settingsFromForm(&why))
      emit addLinkRequested(*s);
    else
      showMessage(why, false);
  });
  auto *addRow = new QHBoxLayout;
  addRow->addWidget(new QLabel(tr("Name:"), this));
  addRow->addWidget(name_, 1);
  addRow->addWidget(add_);

  auto *addBox = new QGroupBox(tr("Add a link"), this);
  auto *addLayout = new QVBoxLayout(addBox);
  addLayout->addWidget(kinds_);
  addLayout->addLayout(addRow);

  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("connectionMessage"));
  message_->setWordWrap(true);

  auto *top = new QHBoxLayout;
  top->addWidget(addBox, 3);
  top->addWidget(buildReplayControls(), 2);

  openLinks_ = new QComboBox(this);
  openLinks_->setObjectName(QStringLiteral("openLinks"));
  openLinks_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  remove_ = new QPushButton(tr("Remove link"), this);
  remove_->setObjectName(QStringLiteral("removeLink"));
  remove_->setEnabled(false);
  connect(remove_, &QPushButton::clicked, this, [this] {
    if (openLinks_->currentIndex() >= 0) emit removeLinkRequested(openLinks_->currentText());
  });
  auto *removeRow = new QHBoxLayout;
  removeRow->addWidget(new QLabel(tr("Open links:"), this));
  removeRow->addWidget(openLinks_);
  removeRow->addWidget(remove_);
  removeRow->addWidget(message_, 1);

  auto *layout = new QVBoxLayout(this);
  layout->addLayout(top);
  layout->addLayout(removeRow);
  status_->setParent(this);
  layout->addWidget(status_, 1);
  setSerialPorts(availableSerialPorts());
}

QWidget *ConnectionManagerWidget::buildSerialPage() {
  auto *page = new QWidget(this);
  serialTable_ = new QTableWidget(0, SerialColumnCount, page);
  serialTable_->setObjectName(QStringLiteral("serialPorts"));
  serialTable_->setHorizontalHeaderLabels(
      {tr("Port"), tr("Description"), tr("Manufacturer"), tr("Serial number"), tr("VID:PID"), tr("Location")});
  serialTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  serialTable_->setSelectionBehavior(QAbstractItemView::SelectRows);
  serialTable_->setSelectionMode(QAbstractItemView::SingleSelection);
  serialTable_->verticalHeader()->hide();
  serialTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  serialTable_->horizontalHeader()->setStretchLastSection(true);
  baud_ = new QComboBox(page);
  baud_->setObjectName(QStringLiteral("baudRate"));
  baud_->setEditable(true);  // an unusual rate can be typed
  for (qint32 rate : kBaudRates) baud_->addItem(QString::number(rate), rate);
  baud_->setCurrentText(QStringLiteral("57600"));
  auto *refresh = new QPushButton(tr("Refresh"), page);
  refresh->setObjectName(QStringLiteral("refreshPorts"));
  connect(refresh, &QPushButton::clicked, this, [this] {
    setSerialPorts(availableSerialPorts());
    emit serialPortsRefreshRequested();
  });
  auto *row = new QHBoxLayout;
  row->addWidget(new QLabel(tr("Baud rate:"), page));
  row->addWidget(baud_);
  row->addStretch(1);
  row->addWidget(refresh);
  auto *layout = new QVBoxLayout(page);
  layout->addWidget(serialTable_, 1);
  layout->addLayout(row);
  return page;
}

QWidget *ConnectionManagerWidget::buildUdpPage() {
  auto *page = new QWidget(this);
  udpLocal_ = new QSpinBox(page);
  udpLocal_->setObjectName(QStringLiteral("udpLocalPort"));
  udpLocal_->setRange(1, 65535);
  udpLocal_->setValue(5600);
  udpHost_ = new QLineEdit(page);
  udpHost_->setObjectName(QStringLiteral("udpPeerHost"));
  udpHost_->setPlaceholderText(tr("empty: answer whoever sends"));
  udpPeerPort_ = new QSpinBox(page);
  udpPeerPort_->setObjectName(QStringLiteral("udpPeerPort"));
  udpPeerPort_->setRange(0, 65535);
  udpPeerPort_->setSpecialValueText(tr("none"));
  auto *form = new QFormLayout(page);
  form->addRow(tr("Listen on port:"), udpLocal_);
  form->addRow(tr("Peer host:"), udpHost_);
  form->addRow(tr("Peer port:"), udpPeerPort_);
  return page;
}

QWidget *ConnectionManagerWidget::buildTcpPage() {
  auto *page = new QWidget(this);
  tcpHost_ = new QLineEdit(QStringLiteral("127.0.0.1"), page);
  tcpHost_->setObjectName(QStringLiteral("tcpHost"));
  tcpPort_ = new QSpinBox(page);
  tcpPort_->setObjectName(QStringLiteral("tcpPort"));
  tcpPort_->setRange(1, 65535);
  tcpPort_->setValue(5700);
  auto *form = new QFormLayout(page);
  form->addRow(tr("Server host:"), tcpHost_);
  form->addRow(tr("Server port:"), tcpPort_);
  return page;
}

QComboBox *ConnectionManagerWidget::speedCombo(QWidget *parent) {
  auto *combo = new QComboBox(parent);
  for (double s : kSpeeds) combo->addItem(speedText(s), s);
  combo->setCurrentIndex(static_cast<int>(kSpeeds.indexOf(1)));
  return combo;
}

QWidget *ConnectionManagerWidget::buildReplayPage() {
  auto *page = new QWidget(this);
  replayFile_ = new QLineEdit(page);
  replayFile_->setObjectName(QStringLiteral("replayFile"));
  replayFile_->setPlaceholderText(tr("a recorded team database (SQLite file or postgresql://…)"));
  connect(replayFile_, &QLineEdit::editingFinished, this, [this] {
    if (!replayFile_->text().trimmed().isEmpty()) emit replayDatabaseChosen(replayFile_->text().trimmed());
  });
  auto *browse = new QPushButton(tr("Browse…"), page);
  browse->setObjectName(QStringLiteral("browseReplay"));
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getOpenFileName(this, tr("Recorded session database"), replayFile_->text(),
                                                      tr("Cairn databases (*.db *.sqlite *.sqlite3);;All files (*)"));
    if (!file.isEmpty()) chooseReplayDatabase(file);
  });
  auto *fileRow = new QHBoxLayout;
  fileRow->addWidget(replayFile_, 1);
  fileRow->addWidget(browse);
  sessions_ = new QComboBox(page);
  sessions_->setObjectName(QStringLiteral("replaySessions"));
  sessionsNote_ = new QLabel(tr("choose a database to list its recorded sessions"), page);
  sessionsNote_->setWordWrap(true);
  replaySpeed_ = speedCombo(page);
  replaySpeed_->setObjectName(QStringLiteral("replaySpeed"));
  auto *form = new QFormLayout(page);
  form->addRow(tr("Database:"), fileRow);
  form->addRow(tr("Session:"), sessions_);
  form->addRow(QString(), sessionsNote_);
  form->addRow(tr("Speed:"), replaySpeed_);
  return page;
}

QWidget *ConnectionManagerWidget::buildReplayControls() {
  auto *box = new QGroupBox(tr("Replay"), this);
  replayLinks_ = new QComboBox(box);
  replayLinks_->setObjectName(QStringLiteral("replayLinks"));
  connect(replayLinks_, &QComboBox::currentIndexChanged, this, [this] { showSelectedReplay(); });
  pause_ = new QPushButton(tr("Pause"), box);
  pause_->setObjectName(QStringLiteral("pauseReplay"));
  connect(pause_, &QPushButton::clicked, this, [this] {
    const QString link = replayLinks_->currentText();
    if (link.isEmpty()) return;
    emit replayPauseRequested(link, !progress_.value(link).paused);
  });
  seek_ = new QSlider(Qt::Horizontal, box);
  seek_->setObjectName(QStringLiteral("seekReplay"));
  seek_->setRange(0, kSeekSteps);
  connect(seek_, &QSlider::sliderPressed, this, [this] { seeking_ = true; });
  connect(seek_, &QSlider::sliderReleased, this, [this] {
    seeking_ = false;
    const QString link = replayLinks_->currentText();
    if (link.isEmpty()) return;
    const double duration = progress_.value(link).durationS;
    emit replaySeekRequested(link, duration * seek_->value() / kSeekSteps);
  });
  controlSpeed_ = speedCombo(box);
  controlSpeed_->setObjectName(QStringLiteral("controlSpeed"));
  connect(controlSpeed_, &QComboBox::activated, this, [this] {
    const QString link = replayLinks_->currentText();
    if (!link.isEmpty()) emit replaySpeedRequested(link, controlSpeed_->currentData().toDouble());
  });
  replayStatus_ = new QLabel(tr("no replay running"), box);
  replayStatus_->setObjectName(QStringLiteral("replayStatus"));
  replayStatus_->setWordWrap(true);
  auto *form = new QFormLayout(box);
  form->addRow(tr("Link:"), replayLinks_);
  auto *row = new QHBoxLayout;
  row->addWidget(pause_);
  row->addWidget(controlSpeed_);
  form->addRow(QString(), row);
  form->addRow(tr("Position:"), seek_);
  form->addRow(QString(), replayStatus_);
  for (QWidget *w : {static_cast<QWidget *>(pause_), static_cast<QWidget *>(seek_), static_cast<QWidget *>(controlSpeed_)})
    w->setEnabled(false);
  return box;
}

QList<SerialPortDetails> ConnectionManagerWidget::availableSerialPorts() {
  QList<SerialPortDetails> ports;
  for (const QSerialPortInfo &info : QSerialPortInfo::availablePorts()) {
    SerialPortDetails d;
    d.name = info.portName();
    d.systemLocation = info.systemLocation();
    d.description = info.description();
    d.manufacturer = info.manufacturer();
    d.serialNumber = info.serialNumber();
    if (info.hasVendorIdentifier()) d.vendorId = info.vendorIdentifier();
    if (info.hasProductIdentifier()) d.productId = info.productIdentifier();
    ports.append(d);
  }
  return ports;
}

void ConnectionManagerWidget::setSerialPorts(const QList<SerialPortDetails> &ports) {
  const QString selected = serialTable_->currentRow() >= 0 && serialTable_->item(serialTable_->currentRow(), LocationColumn)
                               ? serialTable_->item(serialTable_->currentRow(), LocationColumn)->text()
                               : QString();
  serialTable_->setRowCount(0);
  for (const SerialPortDetails &p : ports) {
    const int row = serialTable_->rowCount();
    serialTable_->insertRow(row);
    const QStringList cells = {p.name, p.description, p.manufacturer, p.serialNumber, p.vidPid(), p.systemLocation};
    for (int c = 0; c < SerialColumnCount; ++c) serialTable_->setItem(row, c, new QTableWidgetItem(cells[c]));
    if (p.systemLocation == selected) serialTable_->selectRow(row);
  }
  if (ports.isEmpty()) {
    serialTable_->insertRow(0);
    auto *none = new QTableWidgetItem(tr("no serial ports found"));
    none->setFlags(Qt::NoItemFlags);
    serialTable_->setItem(0, PortColumn, none);
  }
}

void ConnectionManagerWidget::chooseReplayDatabase(const QString &database) {
  replayFile_->setText(database);
  emit replayDatabaseChosen(database);
}

void ConnectionManagerWidget::setReplaySessions(const QString &database, const std::vector<RecordedSession> &sessions,
                                                const QString &error) {
  if (replayFile_->text().trimmed() != database) replayFile_->setText(database);
  sessions_->clear();
  for (const RecordedSession &s : sessions) {
    const QString started =
        QDateTime::fromMSecsSinceEpoch(static_cast<qint64>(s.startedAtS * 1000)).toString(QStringLiteral("yyyy-MM-dd HH:mm"));
    sessions_->addItem(tr("%1 — %2 (%3, %4): %5 packets, %6 s")
                           .arg(s.id)
                           .arg(s.name, s.source, started)
                           .arg(s.packets)
                           .arg(s.durationS(), 0, 'f', 1),
                       s.id);
  }
  if (!sessions.empty()) sessions_->setCurrentIndex(sessions_->count() - 1);  // the newest
  sessionsNote_->setText(!error.isEmpty()   ? error
                         : sessions.empty() ? tr("this database holds no session with raw packets")
                                            : tr("%n recorded session(s)", nullptr, static_cast<int>(sessions.size())));
  sessionsNote_->setStyleSheet(error.isEmpty() ? QString() : QStringLiteral("color: #c01010;"));
}

std::optional<LinkSettings> ConnectionManagerWidget::settingsFromForm(QString *error) const {
  auto fail = [&](const QString &why) -> std::optional<LinkSettings> {
    if (error) *error = why;
    return std::nullopt;
  };
  LinkSettings s;
  switch (kinds_->currentIndex()) {
    case SerialPage: {
      const int row = serialTable_->currentRow();
      const QTableWidgetItem *location = row >= 0 ? serialTable_->item(row, LocationColumn) : nullptr;
      if (!location || location->text().isEmpty()) return fail(tr("choose a serial port in the list"));
      bool ok = false;
      const int baud = baud_->currentText().toInt(&ok);
      if (!ok || baud <= 0) return fail(tr("'%1' is not a baud rate").arg(baud_->currentText()));
      s.kind = LinkKind::Serial;
      s.serialPort = location->text();
      s.baudRate = baud;
      break;
    }
    case UdpPage:
      s.kind = LinkKind::Udp;
      s.localPort = static_cast<quint16>(udpLocal_->value());
      if (!udpHost_->text().trimmed().isEmpty() || udpPeerPort_->value() > 0) {
        if (udpHost_->text().trimmed().isEmpty() || udpPeerPort_->value() == 0)
          return fail(tr("a UDP peer needs both a host and a port (or neither)"));
        s.host = udpHost_->text().trimmed();
        s.port = static_cast<quint16>(udpPeerPort_->value());
      }
      break;
    case TcpPage:
      if (tcpHost_->text().trimmed().isEmpty()) return fail(tr("give the TCP server's host"));
      s.kind = LinkKind::TcpClient;
      s.host = tcpHost_->text().trimmed();
      s.port = static_cast<quint16>(tcpPort_->value());
      break;
    case ReplayPage:
      if (replayFile_->text().trimmed().isEmpty()) return fail(tr("choose the database of the recorded session"));
      if (sessions_->currentIndex() < 0) return fail(tr("the database lists no session to replay"));
      s.kind = LinkKind::Replay;
      s.replayDatabase = replayFile_->text().trimmed();
      s.replaySession = sessions_->currentData().toLongLong();
      s.replaySpeed = replaySpeed_->currentData().toDouble();
      break;
    default: return fail(tr("choose a kind of link"));
  }
  s.name = name_->text().trimmed().isEmpty() ? s.uri() : name_->text().trimmed();
  return s;
}

void ConnectionManagerWidget::setLinks(const QStringList &names, const QStringList &replays) {
  auto update = [](QComboBox *combo, const QStringList &items) {
    QStringList current;
    for (int i = 0; i < combo->count(); ++i) current << combo->itemText(i);
    if (current == items) return;
    const QString keep = combo->currentText();
    combo->clear();
    combo->addItems(items);
    if (items.contains(keep)) combo->setCurrentText(keep);
  };
  update(openLinks_, names);
  update(replayLinks_, replays);
  remove_->setEnabled(!names.isEmpty());
  for (auto it = progress_.begin(); it != progress_.end();) it = replays.contains(it.key()) ? std::next(it) : progress_.erase(it);
  showSelectedReplay();
}

void ConnectionManagerWidget::showReplayProgress(const QString &link, const ReplayProgress &progress) {
  progress_.insert(link, progress);
  if (link == replayLinks_->currentText()) showSelectedReplay();
}

void ConnectionManagerWidget::showSelectedReplay() {
  const QString link = replayLinks_->currentText();
  const bool any = !link.isEmpty();
  for (QWidget *w : {static_cast<QWidget *>(pause_), static_cast<QWidget *>(seek_), static_cast<QWidget *>(controlSpeed_)})
    w->setEnabled(any);
  if (!any) {
    replayStatus_->setText(tr("no replay running"));
    return;
  }
  const ReplayProgress p = progress_.value(link);
  pause_->setText(p.paused ? tr("Resume") : tr("Pause"));
  if (!seeking_) {
    const int step = p.durationS > 0 ? static_cast<int>(std::lround(p.positionS / p.durationS * kSeekSteps)) : 0;
    if (seek_->value() != step) seek_->setValue(std::clamp(step, 0, kSeekSteps));
  }
  if (const int i = controlSpeed_->findData(p.speed); i >= 0 && i != controlSpeed_->currentIndex())
    controlSpeed_->setCurrentIndex(i);
  const QString state = p.finished ? tr("end of session") : p.paused ? tr("paused") : tr("playing at %1").arg(speedText(p.speed));
  replayStatus_->setText(tr("session %1 '%2': %3 s of %4 s, %5 packets, %6 corrupt rows skipped — %7")
                             .arg(p.sessionId)
                             .arg(p.sessionName)
                             .arg(p.positionS, 0, 'f', 1)
                             .arg(p.durationS, 0, 'f', 1)
                             .arg(p.packetsSent)
                             .arg(p.corruptRows)
                             .arg(state));
}

void ConnectionManagerWidget::showMessage(const QString &text, bool ok) {
  message_->setText(text);
  message_->setStyleSheet(ok ? QString() : QStringLiteral("color: #c01010;"));
}

}  // namespace cairn::widgets
