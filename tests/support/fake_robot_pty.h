#pragma once
// A pseudo-terminal standing in for a robot's radio: the console opens slavePath() as a
// serial port, the test writes report frames into the master and reads the commands
// (raw with readAvailable(), or framed with pollCommands()). The one fake robot of the
// tests; tests/support/README.md.

#include "protocol/packet.h"
#include "protocol/packet_framer.h"

#include <QByteArray>
#include <QString>

#include <vector>

namespace cairn::testing {

class FakeRobotPty {
 public:
  FakeRobotPty();
  ~FakeRobotPty();
  FakeRobotPty(const FakeRobotPty &) = delete;
  FakeRobotPty &operator=(const FakeRobotPty &) = delete;

  bool isOpen() const { return master_ >= 0; }
  QString error() const { return error_; }
  QString slavePath() const { return slavePath_; }
  /// Hangs up the robot's side: the console sees the terminal go away.
  void closeMaster();

  bool write(const std::vector<uint8_t> &frame);
  /// Whatever the console sent since the last call (never blocks).
  QByteArray readAvailable();
  /// Frames what the console sent since the last call and returns how many packets arrived
  /// in all. Idempotent enough for QTRY_VERIFY, which evaluates its expression more than once.
  std::size_t pollCommands();
  const std::vector<Packet> &commands() const { return commands_; }

 private:
  int master_ = -1;
  int slave_ = -1;  ///< kept open so the terminal stays alive between the console's opens
  QString slavePath_;
  QString error_;
  PacketFramer framer_;
  std::vector<Packet> commands_;
};

}  // namespace cairn::testing
