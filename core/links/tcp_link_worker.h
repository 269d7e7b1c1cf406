#pragma once
#include "links/link_worker.h"

class QTcpSocket;

namespace cairn {

/// A robot (or bridge) that serves its byte stream over TCP.
class TcpLinkWorker final : public LinkWorker {
  Q_OBJECT
 public:
  explicit TcpLinkWorker(LinkSettings settings) : LinkWorker(std::move(settings)) {}

 protected:
  void openTransport() override;
  void closeTransport() override;
  qint64 writeTransport(const QByteArray &bytes) override;
  void drainTransport() override;

 private:
  QTcpSocket *socket_ = nullptr;
};

}  // namespace cairn
