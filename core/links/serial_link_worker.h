#pragma once
#include "links/link_worker.h"

class QSerialPort;

namespace cairn {

/// A serial radio (XBee) or any tty, pseudo-terminals included.
class SerialLinkWorker final : public LinkWorker {
  Q_OBJECT
 public:
  explicit SerialLinkWorker(LinkSettings settings) : LinkWorker(std::move(settings)) {}

 protected:
  void openTransport() override;
  void closeTransport() override;
  qint64 writeTransport(const QByteArray &bytes) override;
  void drainTransport() override;

 private:
  QSerialPort *port_ = nullptr;
};

}  // namespace cairn
