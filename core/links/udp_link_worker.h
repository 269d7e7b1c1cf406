#pragma once
#include "links/link_worker.h"

#include <QHash>
#include <QHostAddress>
#include <QList>

class QUdpSocket;

namespace cairn {

/// Robots on WLAN: listens on a local port. Several robots may share the port: each
/// command goes to the address its destination robot last sent from; broadcasts and
/// commands for robots not heard yet go to every known address (and the configured peer).
class UdpLinkWorker final : public LinkWorker {
  Q_OBJECT
 public:
  explicit UdpLinkWorker(LinkSettings settings) : LinkWorker(std::move(settings)) {}

 protected:
  void openTransport() override;
  void closeTransport() override;
  qint64 writeTransport(const QByteArray &bytes) override;

 private:
  bool accepts(const QHostAddress &sender) const;  ///< settings' acceptedAddresses, if any

  QUdpSocket *socket_ = nullptr;
  struct Endpoint {
    QHostAddress address;
    quint16 port = 0;
    bool operator==(const Endpoint &o) const { return address == o.address && port == o.port; }
  };
  QHash<uint8_t, Endpoint> robotEndpoints_;  ///< source ID → where it sends from
  QList<Endpoint> endpoints_;                ///< every distinct sender, plus the configured peer
};

}  // namespace cairn
