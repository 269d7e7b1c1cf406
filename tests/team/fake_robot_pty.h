#pragma once
// A pseudo-terminal whose master side the test drives as if it were a robot's radio.
#include "protocol/packet_framer.h"

#include <QString>

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <vector>

class FakeRobotPty {
 public:
  FakeRobotPty() {
    char name[128] = {};
    if (openpty(&master_, &slave_, name, nullptr, nullptr) == 0) {
      termios t{};
      tcgetattr(master_, &t);
      cfmakeraw(&t);
      tcsetattr(master_, TCSANOW, &t);
      fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
      path_ = QString::fromLocal8Bit(name);
    }
  }
  ~FakeRobotPty() { closeMaster(); if (slave_ >= 0) ::close(slave_); }
  bool ok() const { return !path_.isEmpty(); }
  QString path() const { return path_; }
  void closeMaster() { if (master_ >= 0) ::close(master_); master_ = -1; }

  void write(const std::vector<uint8_t> &bytes) {
    if (master_ >= 0) (void)!::write(master_, bytes.data(), bytes.size());
  }
  /// Reads what the console sent and returns how many packets arrived in all. Idempotent
  /// enough for QTRY_VERIFY, which evaluates its expression more than once.
  std::size_t pollCommands() {
    uint8_t buf[4096];
    cairn::CallbackSink sink([&](const cairn::Packet &p, uint64_t) { commands_.push_back(p); });
    ssize_t n = 0;
    while (master_ >= 0 && (n = ::read(master_, buf, sizeof buf)) > 0) framer_.feed(std::span(buf, static_cast<std::size_t>(n)), sink);
    return commands_.size();
  }
  const std::vector<cairn::Packet> &commands() const { return commands_; }

 private:
  int master_ = -1;
  int slave_ = -1;  // kept open so the device stays valid while the console reopens it
  QString path_;
  cairn::PacketFramer framer_;
  std::vector<cairn::Packet> commands_;
};
