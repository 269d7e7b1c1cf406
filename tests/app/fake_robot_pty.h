#pragma once
// A pseudo-terminal standing in for a robot's radio: the console opens slavePath() as a
// serial port, the test writes report frames into the master and reads the commands.

#include "protocol/packet.h"

#include <QByteArray>
#include <QString>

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

  bool write(const std::vector<uint8_t> &frame);
  /// Whatever the console sent since the last call (never blocks).
  QByteArray readAvailable();

 private:
  int master_ = -1;
  int slave_ = -1;  ///< kept open so the terminal stays alive between the console's opens
  QString slavePath_;
  QString error_;
};

}  // namespace cairn::testing
