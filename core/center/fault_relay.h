#pragma once
// A UDP relay that injects faults, for tests and `cairn relay`: datagrams from any client to
// the listen port go to the target, the target's replies go back to that client; each way,
// each datagram is lost, corrupted (one byte flipped), duplicated or held back and released
// after the next one (reordered) at seeded rates, and every fault is counted.
// Threads: lives on the thread that creates it (needs its event loop); not thread-safe.

#include <QHostAddress>
#include <QObject>

#include <QByteArray>
#include <QList>
#include <QString>

#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <utility>

class QTimer;
class QUdpSocket;

namespace cairn::center {

struct FaultRates {
  double loss = 0.0;       ///< share of datagrams dropped
  double duplicate = 0.0;  ///< of those kept, share sent twice
  double reorder = 0.0;    ///< of those kept, share held back and sent after the next one
  double corrupt = 0.0;    ///< of those kept, share with one byte flipped
};

struct FaultRelayOptions {
  QHostAddress listenAddress = QHostAddress::LocalHost;
  quint16 listenPort = 0;  ///< 0: any free port (see FaultRelay::port())
  QHostAddress target = QHostAddress::LocalHost;
  quint16 targetPort = 0;
  FaultRates rates;
  uint64_t seed = 1;
  int holdMs = 50;  ///< a held datagram goes out at the latest this long after it came
};

/// Counts of one direction. Every datagram received is lost or forwarded (once, or twice
/// when duplicated); reordered and corrupted ones are among those forwarded.
struct FaultCounters {
  uint64_t received = 0;
  uint64_t lost = 0;
  uint64_t duplicated = 0;
  uint64_t reordered = 0;
  uint64_t corrupted = 0;
  uint64_t sent = 0;         ///< datagrams written, duplicates counted twice
  uint64_t writeFailed = 0;  ///< writes the socket refused (not counted in sent)
};

class FaultRelay final : public QObject {
  Q_OBJECT
 public:
  explicit FaultRelay(FaultRelayOptions options, QObject *parent = nullptr);
  ~FaultRelay() override;

  /// Binds the listen port; false with a reason when it cannot.
  bool start(QString *error = nullptr);
  quint16 port() const;

  const FaultCounters &toTarget() const { return toTarget_; }
  const FaultCounters &toClients() const { return toClients_; }
  const FaultRelayOptions &options() const { return options_; }

 signals:
  void datagramRelayed();  ///< after each datagram received and handled (for tests waiting on traffic)

 private:
  struct Client;
  struct Held {
    QUdpSocket *socket;
    QByteArray bytes;
    QHostAddress to;
    quint16 port;
    int copies;
  };
  void onClientDatagrams();
  void onTargetDatagrams(Client *client);
  /// Applies the faults to one datagram going out through `socket`.
  void relay(QUdpSocket *socket, QByteArray bytes, const QHostAddress &to, quint16 port, FaultCounters &counters,
             QList<Held> &held);
  void write(const Held &datagram, FaultCounters &counters);
  void releaseHeld(QList<Held> &held, FaultCounters &counters);
  bool draw(double rate);

  FaultRelayOptions options_;
  QUdpSocket *listen_ = nullptr;
  std::map<std::pair<QString, quint16>, std::unique_ptr<Client>> clients_;  ///< client (address, port) → its upstream socket
  std::mt19937_64 rng_;
  QList<Held> heldToTarget_, heldToClients_;
  QTimer *holdTimer_ = nullptr;
  FaultCounters toTarget_, toClients_;
};

}  // namespace cairn::center
