#include "support/fake_robot_pty.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

namespace cairn::testing {

FakeRobotPty::FakeRobotPty() {
  char name[256] = {};
  if (openpty(&master_, &slave_, name, nullptr, nullptr) != 0) {
    error_ = QStringLiteral("openpty: %1").arg(QString::fromLocal8Bit(std::strerror(errno)));
    master_ = slave_ = -1;
    return;
  }
  termios raw{};
  tcgetattr(master_, &raw);
  cfmakeraw(&raw);
  tcsetattr(master_, TCSANOW, &raw);
  tcgetattr(slave_, &raw);
  cfmakeraw(&raw);
  tcsetattr(slave_, TCSANOW, &raw);
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  slavePath_ = QString::fromLocal8Bit(name);
}

FakeRobotPty::~FakeRobotPty() {
  if (slave_ >= 0) ::close(slave_);
  closeMaster();
}

void FakeRobotPty::closeMaster() {
  if (master_ >= 0) ::close(master_);
  master_ = -1;
}

bool FakeRobotPty::write(const std::vector<uint8_t> &frame) {
  if (master_ < 0) return false;
  std::size_t done = 0;
  while (done < frame.size()) {
    const ssize_t n = ::write(master_, frame.data() + done, frame.size() - done);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::size_t FakeRobotPty::pollCommands() {
  const QByteArray bytes = readAvailable();
  CallbackSink sink([this](const Packet &p, uint64_t) { commands_.push_back(p); });
  framer_.feed(std::span(reinterpret_cast<const uint8_t *>(bytes.constData()), std::size_t(bytes.size())), sink);
  return commands_.size();
}

QByteArray FakeRobotPty::readAvailable() {
  QByteArray bytes;
  if (master_ < 0) return bytes;
  char buffer[512];
  for (;;) {
    const ssize_t n = ::read(master_, buffer, sizeof buffer);
    if (n <= 0) break;
    bytes.append(buffer, n);
  }
  return bytes;
}

}  // namespace cairn::testing
