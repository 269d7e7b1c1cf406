#include "links/tcp_link_worker.h"

#include <QTcpSocket>

namespace cairn {

void TcpLinkWorker::openTransport() {
  closeTransport();
  socket_ = new QTcpSocket(this);
  socket_->setSocketOption(QAbstractSocket::LowDelayOption, 1);
  connect(socket_, &QTcpSocket::connected, this, [this] { setUp(); });
  connect(socket_, &QTcpSocket::readyRead, this, [this] {
    const QByteArray bytes = socket_->readAll();
    deliver(bytes.constData(), bytes.size());
  });
  connect(socket_, &QTcpSocket::errorOccurred, this, [this](QAbstractSocket::SocketError) {
    const QString why = socket_->errorString();
    QMetaObject::invokeMethod(
        this, [this, why] { failed(QStringLiteral("tcp %1:%2: %3").arg(settings_.host).arg(settings_.port).arg(why)); },
        Qt::QueuedConnection);
  });
  socket_->connectToHost(settings_.host, settings_.port);
}

void TcpLinkWorker::closeTransport() {
  if (!socket_) return;
  socket_->disconnect(this);
  socket_->abort();
  socket_->deleteLater();
  socket_ = nullptr;
}

qint64 TcpLinkWorker::writeTransport(const QByteArray &bytes) { return socket_ ? socket_->write(bytes) : -1; }

void TcpLinkWorker::drainTransport() {
  if (!socket_) return;
  socket_->waitForReadyRead(0);  // pulls what the kernel holds into the device's buffer
  const QByteArray bytes = socket_->readAll();
  deliver(bytes.constData(), bytes.size());
}

}  // namespace cairn
