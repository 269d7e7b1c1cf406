#pragma once
// The "Links" tab as a connection manager (issue 6): a form to add a serial link (the
// ports found, with their description, manufacturer, serial number and VID:PID, and a
// baud rate), a UDP or TCP endpoint, or the replay of a recorded session (database file,
// its sessions, speed); controls for the running replays (pause, seek, speed); and the
// per-link statistics table with Remove. It only shows what it is handed and emits what
// the user asked for: app/console opens the links and lists the sessions.
// Thread affinity: the GUI thread.

#include "links/link.h"
#include "store/replay_reader.h"

#include <QHash>
#include <QList>
#include <QWidget>

#include <optional>
#include <vector>

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;
class QSpinBox;
class QTabWidget;
class QTableWidget;

namespace cairn::widgets {

class LinkStatusWidget;

/// One serial port as QSerialPortInfo describes it.
struct SerialPortDetails {
  QString name;            ///< ttyUSB0
  QString systemLocation;  ///< /dev/ttyUSB0: what the link opens
  QString description;
  QString manufacturer;
  QString serialNumber;
  std::optional<quint16> vendorId;
  std::optional<quint16> productId;
  /// "0403:6001", or "" when the port reports neither.
  QString vidPid() const;
};

class ConnectionManagerWidget : public QWidget {
  Q_OBJECT
 public:
  enum KindPage { SerialPage, UdpPage, TcpPage, ReplayPage };
  enum SerialColumn {
    PortColumn,
    DescriptionColumn,
    ManufacturerColumn,
    SerialNumberColumn,
    VidPidColumn,
    LocationColumn,
    SerialColumnCount
  };

  /// Takes `status` (the statistics table) into its layout.
  explicit ConnectionManagerWidget(LinkStatusWidget *status, QWidget *parent = nullptr);

  LinkStatusWidget *status() const { return status_; }

  /// The ports of this machine now (QSerialPortInfo::availablePorts).
  static QList<SerialPortDetails> availableSerialPorts();
  void setSerialPorts(const QList<SerialPortDetails> &ports);
  /// The sessions of the chosen replay database, or why there are none.
  void setReplaySessions(const QString &database, const std::vector<RecordedSession> &sessions, const QString &error = {});
  /// The open links (for Remove) and, among them, the replays (for the replay controls).
  void setLinks(const QStringList &names, const QStringList &replays);
  void showReplayProgress(const QString &link, const ReplayProgress &progress);
  /// A line under the form: what the last Add or Remove did.
  void showMessage(const QString &text, bool ok);

  /// The link the form describes, or nullopt with `*error` naming what is missing.
  std::optional<LinkSettings> settingsFromForm(QString *error) const;

  // For tests and the wiring.
  QTabWidget *kindTabs() const { return kinds_; }
  QTableWidget *serialTable() const { return serialTable_; }
  QComboBox *baudCombo() const { return baud_; }
  QSpinBox *udpLocalPort() const { return udpLocal_; }
  QLineEdit *udpPeerHost() const { return udpHost_; }
  QSpinBox *udpPeerPort() const { return udpPeerPort_; }
  QLineEdit *tcpHost() const { return tcpHost_; }
  QSpinBox *tcpPort() const { return tcpPort_; }
  QLineEdit *replayFile() const { return replayFile_; }
  QComboBox *replaySessions() const { return sessions_; }
  QComboBox *replaySpeed() const { return replaySpeed_; }
  QLineEdit *linkName() const { return name_; }
  QPushButton *addButton() const { return add_; }
  QComboBox *openLinks() const { return openLinks_; }
  QPushButton *removeButton() const { return remove_; }
  QComboBox *replayLinks() const { return replayLinks_; }
  QPushButton *pauseButton() const { return pause_; }
  QSlider *seekSlider() const { return seek_; }
  QComboBox *controlSpeed() const { return controlSpeed_; }
  QLabel *replayStatus() const { return replayStatus_; }
  QLabel *message() const { return message_; }
  /// Chooses the replay database as if typed and confirmed (emits replayDatabaseChosen).
  void chooseReplayDatabase(const QString &database);

  static QString speedText(double speed);  ///< "4×", "as fast as possible"

 signals:
  void addLinkRequested(const cairn::LinkSettings &settings);
  void removeLinkRequested(const QString &name);
  void serialPortsRefreshRequested();
  void replayDatabaseChosen(const QString &database);
  void replayPauseRequested(const QString &link, bool paused);
  void replaySeekRequested(const QString &link, double positionS);
  void replaySpeedRequested(const QString &link, double speed);

 private:
  QWidget *buildSerialPage();
  QWidget *buildUdpPage();
  QWidget *buildTcpPage();
  QWidget *buildReplayPage();
  QWidget *buildReplayControls();
  static QComboBox *speedCombo(QWidget *parent);
  void showSelectedReplay();

  LinkStatusWidget *status_;
  QTabWidget *kinds_ = nullptr;
  QTableWidget *serialTable_ = nullptr;
  QComboBox *baud_ = nullptr;
  QSpinBox *udpLocal_ = nullptr;
  QLineEdit *udpHost_ = nullptr;
  QSpinBox *udpPeerPort_ = nullptr;
  QLineEdit *tcpHost_ = nullptr;
  QSpinBox *tcpPort_ = nullptr;
  QLineEdit *replayFile_ = nullptr;
  QComboBox *sessions_ = nullptr;
  QLabel *sessionsNote_ = nullptr;
  QComboBox *replaySpeed_ = nullptr;
  QLineEdit *name_ = nullptr;
  QPushButton *add_ = nullptr;
  QComboBox *openLinks_ = nullptr;
  QPushButton *remove_ = nullptr;
  QComboBox *replayLinks_ = nullptr;
  QPushButton *pause_ = nullptr;
  QSlider *seek_ = nullptr;
  QComboBox *controlSpeed_ = nullptr;
  QLabel *replayStatus_ = nullptr;
  QLabel *message_ = nullptr;
  QHash<QString, ReplayProgress> progress_;  ///< by link name
  bool seeking_ = false;                     ///< the user holds the slider
};

}  // namespace cairn::widgets
