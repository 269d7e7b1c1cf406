#pragma once
// Authenticated UDP datagrams between the center and its coordinators: frames followed by
// a trailer (receiver, sender, boot epoch, counter, peer session) and a truncated
// HMAC-SHA-512/256 tag over everything before it, keyed by the deployment's shared secret.
// Byte layout and the replay design: core/center/README.md.
// Not thread-safe: a sealer and an opener each belong to one thread (the link's).

#include <QString>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace cairn::center {

constexpr std::size_t kKeyBytes = 32;
constexpr std::size_t kTagBytes = 16;
constexpr uint8_t kTrailerVersion = 1;
/// version(1) receiver(1) sender(1) epoch(4) counter(8) peer session(8) tag(16)
constexpr std::size_t kTrailerBytes = 1 + 1 + 1 + 4 + 8 + 8 + kTagBytes;
/// Largest datagram the link sends: several frames of at most 260 bytes each fit.
constexpr std::size_t kMaxDatagramBytes = 1400;

struct DeploymentKey {
  std::array<uint8_t, kKeyBytes> bytes{};
};

struct KeyLoadResult {
  std::optional<DeploymentKey> key;
  QString error;  ///< names the file and what is wrong with it
  bool ok() const { return key.has_value(); }
};

/// Reads a key file: 64 hex digits (surrounding white space allowed). Refuses a file that
/// is missing, not 32 bytes of hex, or readable by every user (mode o+r).
KeyLoadResult loadKeyFile(const QString &path);
/// Writes a fresh random key (libsodium randombytes_buf) with mode 0600; never overwrites.
/// Returns an empty string on success, else why it failed.
QString generateKeyFile(const QString &path);
/// Hex text of a key, as the key file holds it.
std::string keyToHex(const DeploymentKey &key);

/// The authenticated part of the trailer.
struct DatagramTrailer {
  uint8_t receiver = 0;
  uint8_t sender = 0;
  uint32_t epoch = 0;         ///< sender's boot epoch, ≥ 1, grows with every start of the sender
  uint64_t counter = 0;       ///< per (sender, epoch), strictly increasing
  uint64_t peerSession = 0;   ///< the receiver's session as the sender knows it; 0 = none yet (hello)
};

/// Seals outgoing datagrams of one sender. The counter starts at 0 for every epoch.
class DatagramSealer {
 public:
  DatagramSealer(const DeploymentKey &key, uint8_t ownId, uint32_t bootEpoch);

  /// frames ‖ trailer ‖ tag. `frames` may be empty only in tests; the receiver then finds no frame.
  std::vector<uint8_t> seal(std::span<const uint8_t> frames, uint8_t receiver, uint64_t peerSession);

  uint8_t ownId() const { return ownId_; }
  uint32_t epoch() const { return epoch_; }
  uint64_t nextCounter() const { return counter_; }

 private:
  DeploymentKey key_;
  uint8_t ownId_;
  uint32_t epoch_;
  uint64_t counter_ = 0;
};

enum class DatagramVerdict : uint8_t {
  Accepted,
  TooShort,       ///< no room for a trailer, or an unknown trailer version
  BadTag,         ///< forged, corrupted or sealed with another key
  UnknownSender,  ///< authentic but the sender is not in the deployment
  Misdirected,    ///< authentic but for another receiver
  Replayed,       ///< (epoch, counter) seen before, too old for the window, or an older epoch
  StaleSession,   ///< carries a session of the receiver that is not the current one: a replay across a restart
};
std::string_view toString(DatagramVerdict verdict);

struct OpenedDatagram {
  DatagramVerdict verdict = DatagramVerdict::TooShort;
  DatagramTrailer trailer;        ///< filled once the tag verified
  std::span<const uint8_t> frames;  ///< into the opened buffer; empty unless accepted
  bool presession = false;        ///< accepted with peer session 0: only a hello may be taken from it
  bool accepted() const { return verdict == DatagramVerdict::Accepted; }
};

struct DatagramCounters {
  uint64_t accepted = 0;
  uint64_t tooShort = 0;
  uint64_t badTag = 0;
  uint64_t unknownSender = 0;
  uint64_t misdirected = 0;
  uint64_t replayed = 0;
  uint64_t staleSession = 0;
  uint64_t refused() const { return tooShort + badTag + unknownSender + misdirected + replayed + staleSession; }
};

/// Sliding replay window of one sender over (epoch, counter): the newest pair and a bitmap
/// of the 64 counters below it. A newer epoch restarts the window; an older one is refused.
class ReplayWindow {
 public:
  static constexpr uint64_t kWidth = 64;
  /// True when (epoch, counter) is new; records it. Call only for authentic datagrams.
  bool accept(uint32_t epoch, uint64_t counter);
  /// True when accept() would take it, without recording.
  bool wouldAccept(uint32_t epoch, uint64_t counter) const;
  uint32_t epoch() const { return epoch_; }

 private:
  bool seen_ = false;
  uint32_t epoch_ = 0;
  uint64_t newest_ = 0;
  uint64_t bits_ = 0;  ///< bit i: counter newest_ - i seen
};

/// Opens datagrams for one receiver; refuses and counts everything not authentic, fresh and
/// meant for it.
class DatagramOpener {
 public:
  struct Options {
    uint8_t ownId = 0;
    std::set<uint8_t> senders;      ///< the deployment's members that may send here
    uint64_t session = 0;           ///< this receiver's session: the center's nonce, a coordinator's epoch
    bool acceptPresession = false;  ///< the center takes hellos (peer session 0); a coordinator does not
  };
  DatagramOpener(const DeploymentKey &key, Options options);

  /// Verifies, then checks sender, receiver, freshness and session, in that order.
  OpenedDatagram open(std::span<const uint8_t> datagram);

  void setSession(uint64_t session) { options_.session = session; }
  void addSender(uint8_t id) { options_.senders.insert(id); }
  const Options &options() const { return options_; }
  const DatagramCounters &counters() const { return counters_; }

 private:
  OpenedDatagram refuse(DatagramVerdict verdict, OpenedDatagram opened);

  DeploymentKey key_;
  Options options_;
  DatagramCounters counters_;
  std::map<uint8_t, ReplayWindow> windows_;
};

/// A fresh random 64-bit session nonce, never 0.
uint64_t newSessionNonce();

struct BootEpochResult {
  uint32_t epoch = 0;  ///< 0 on failure
  QString error;
  bool ok() const { return epoch != 0; }
};
/// The boot epoch of a process starting now: the wall clock's seconds, but always above
/// the epoch recorded in `stateFile` by the previous start (so a clock stepping back cannot
/// make a restart look older); records the new one there.
BootEpochResult nextBootEpoch(const QString &stateFile, int64_t nowSeconds);

}  // namespace cairn::center
