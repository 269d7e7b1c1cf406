#include "links/serial_link_worker.h"

#include <QCoreApplication>
#include <QSerialPort>

#ifdef Q_OS_UNIX
#include <sys/ioctl.h>
#endif

namespace cairn {

void SerialLinkWorker::openTransport() {
  closeTransport();
  port_ = new QSerialPort(settings_.serialPort, this);
  port_->setBaudRate(settings_.baudRate);
  port_->setDataBits(QSerialPort::Data8);
  port_->setParity(QSerialPort::NoParity);
  port_->setStopBits(QSerialPort::OneStop);
  port_->setFlowControl(QSerialPort::NoFlowControl);
  if (!port_->open(QIODevice::ReadWrite)) {
    failed(QStringLiteral("cannot open %1: %2").arg(settings_.serialPort, port_->errorString()));
    return;
  }
  connect(port_, &QSerialPort::readyRead, this, [this] {
    const QByteArray bytes = port_->readAll();
    deliver(bytes.constData(), bytes.size());
  });
  // An unplugged adapter or a closed pseudo-terminal master shows up as a resource error.
  connect(port_, &QSerialPort::errorOccurred, this, [this](QSerialPort::SerialPortError e) {
    if (e == QSerialPort::NoError || e == QSerialPort::TimeoutError) return;
    const QString why = port_->errorString();
    QMetaObject::invokeMethod(
        this, [this, why] { failed(QStringLiteral("%1 lost: %2").arg(settings_.serialPort, why)); }, Qt::QueuedConnection);
  });
  setUp();
}

void SerialLinkWorker::closeTransport() {
  if (!port_) return;
  port_->disconnect(this);
  port_->close();
  port_->deleteLater();
  port_ = nullptr;
}

qint64 SerialLinkWorker::writeTransport(const QByteArray &bytes) { return port_ ? port_->write(bytes) : -1; }

void SerialLinkWorker::drainTransport() {
  if (!port_) return;
#ifdef Q_OS_UNIX
  // The port's own read notifier takes what the kernel holds (its readyRead delivers it):
  // reading the descriptor here instead would leave the notifier a read that finds nothing,
  // which QSerialPort reports as a device error, and waitForReadyRead(0) does the same on
  // a pseudo-terminal with nothing to read.
  for (int round = 0; port_ && round < 64; ++round) {
    int queued = 0;
    if (::ioctl(int(port_->handle()), FIONREAD, &queued) != 0 || queued <= 0) break;
    QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents);
  }
#else
  port_->waitForReadyRead(0);  // pulls what the kernel holds into the device's buffer
#endif
  if (!port_) return;  // the events handled above may have closed it
  const QByteArray bytes = port_->readAll();
  deliver(bytes.constData(), bytes.size());
}

}  // namespace cairn
