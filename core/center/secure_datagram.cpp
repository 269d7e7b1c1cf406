#include "center/secure_datagram.h"

#include <QFile>
#include <QFileInfo>

#include <sodium.h>

#include <algorithm>
#include <cstring>
#include <sys/stat.h>

namespace cairn::center {

namespace {

// sodium_init is idempotent and thread-safe; every entry point calls it before using libsodium.
void ensureSodium() {
  static const int ok = sodium_init();
  Q_ASSERT_X(ok >= 0, "ensureSodium", "libsodium failed to initialise");
}

void putLe(std::vector<uint8_t> &out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
uint64_t getLe(const uint8_t *p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

std::array<uint8_t, crypto_auth_hmacsha512256_BYTES> fullTag(const DeploymentKey &key, std::span<const uint8_t> bytes) {
  static_assert(kKeyBytes == crypto_auth_hmacsha512256_KEYBYTES);
  std::array<uint8_t, crypto_auth_hmacsha512256_BYTES> tag{};
  crypto_auth_hmacsha512256(tag.data(), bytes.data(), bytes.size(), key.bytes.data());
  return tag;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

KeyLoadResult loadKeyFile(const QString &path) {
  ensureSodium();
  KeyLoadResult out;
  struct stat st {};
  const QByteArray native = QFile::encodeName(path);
  if (::stat(native.constData(), &st) != 0) {
    out.error = path + QStringLiteral(": no such key file (make one with a fresh random key, see core/center/README.md)");
    return out;
  }
  if (st.st_mode & S_IROTH) {
    out.error = path + QStringLiteral(": the key file is readable by every user; refusing it (chmod 600 it)");
    return out;
  }
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    out.error = path + QStringLiteral(": cannot read the key file: ") + file.errorString();
    return out;
  }
  const QByteArray text = file.read(4096).trimmed();
  if (text.size() != static_cast<qsizetype>(2 * kKeyBytes)) {
    out.error = path + QStringLiteral(": a key is %1 hex digits, the file holds %2 characters").arg(2 * kKeyBytes).arg(text.size());
    return out;
  }
  DeploymentKey key;
  for (std::size_t i = 0; i < kKeyBytes; ++i) {
    const int hi = hexDigit(text[static_cast<qsizetype>(2 * i)]), lo = hexDigit(text[static_cast<qsizetype>(2 * i + 1)]);
    if (hi < 0 || lo < 0) {
      out.error = path + QStringLiteral(": character %1 is not a hex digit").arg(hi < 0 ? 2 * i + 1 : 2 * i + 2);
      return out;
    }
    key.bytes[i] = static_cast<uint8_t>(hi << 4 | lo);
  }
  out.key = key;
  return out;
}

std::string keyToHex(const DeploymentKey &key) {
  std::string hex(2 * kKeyBytes + 1, '\0');
  sodium_bin2hex(hex.data(), hex.size(), key.bytes.data(), key.bytes.size());
  hex.pop_back();
  return hex;
}

QString generateKeyFile(const QString &path) {
  ensureSodium();
  if (QFileInfo::exists(path)) return path + QStringLiteral(": exists; refusing to overwrite a deployment key");
  DeploymentKey key;
  randombytes_buf(key.bytes.data(), key.bytes.size());
  QFile file(path);
  // Permissions before the secret goes in, so it is never readable by others.
  if (!file.open(QIODevice::WriteOnly | QIODevice::NewOnly)) return path + QStringLiteral(": cannot create: ") + file.errorString();
  if (!file.setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner))
    return path + QStringLiteral(": cannot restrict permissions: ") + file.errorString();
  const std::string hex = keyToHex(key) + "\n";
  sodium_memzero(key.bytes.data(), key.bytes.size());
  if (file.write(hex.data(), static_cast<qint64>(hex.size())) != static_cast<qint64>(hex.size()))
    return path + QStringLiteral(": cannot write: ") + file.errorString();
  return {};
}

uint64_t newSessionNonce() {
  ensureSodium();
  uint64_t nonce = 0;
  while (nonce == 0) randombytes_buf(&nonce, sizeof nonce);
  return nonce;
}

BootEpochResult nextBootEpoch(const QString &stateFile, int64_t nowSeconds) {
  BootEpochResult out;
  uint64_t previous = 0;
  QFile file(stateFile);
  if (file.exists()) {
    if (!file.open(QIODevice::ReadOnly)) {
      out.error = stateFile + QStringLiteral(": cannot read the boot epoch: ") + file.errorString();
      return out;
    }
    bool ok = false;
    previous = file.readAll().trimmed().toULongLong(&ok);
    if (!ok) {
      out.error = stateFile + QStringLiteral(": does not hold a boot epoch (a whole number)");
      return out;
    }
    file.close();
  }
  const uint64_t epoch = std::max<uint64_t>(previous + 1, static_cast<uint64_t>(std::max<int64_t>(nowSeconds, 1)));
  if (epoch > UINT32_MAX) {
    out.error = stateFile + QStringLiteral(": the boot epoch would pass 2^32-1");
    return out;
  }
  // Written before it is used: a crash right after start still moves the next one on.
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate) || file.write(QByteArray::number(epoch) + "\n") < 0 || !file.flush()) {
    out.error = stateFile + QStringLiteral(": cannot record the boot epoch: ") + file.errorString();
    return out;
  }
  out.epoch = static_cast<uint32_t>(epoch);
  return out;
}

DatagramSealer::DatagramSealer(const DeploymentKey &key, uint8_t ownId, uint32_t bootEpoch)
    : key_(key), ownId_(ownId), epoch_(bootEpoch) {
  ensureSodium();
}

std::vector<uint8_t> DatagramSealer::seal(std::span<const uint8_t> frames, uint8_t receiver, uint64_t peerSession) {
  std::vector<uint8_t> out(frames.begin(), frames.end());
  out.reserve(frames.size() + kTrailerBytes);
  out.push_back(kTrailerVersion);
  out.push_back(receiver);
  out.push_back(ownId_);
  putLe(out, epoch_, 4);
  putLe(out, counter_++, 8);
  putLe(out, peerSession, 8);
  const auto tag = fullTag(key_, out);
  out.insert(out.end(), tag.begin(), tag.begin() + kTagBytes);
  return out;
}

std::string_view toString(DatagramVerdict verdict) {
  switch (verdict) {
    case DatagramVerdict::Accepted: return "accepted";
    case DatagramVerdict::TooShort: return "too short";
    case DatagramVerdict::BadTag: return "bad tag";
    case DatagramVerdict::UnknownSender: return "unknown sender";
    case DatagramVerdict::Misdirected: return "misdirected";
    case DatagramVerdict::Replayed: return "replayed";
    case DatagramVerdict::StaleSession: return "stale session";
  }
  return "unknown";
}

bool ReplayWindow::wouldAccept(uint32_t epoch, uint64_t counter) const {
  if (!seen_ || epoch > epoch_) return true;
  if (epoch < epoch_) return false;
  if (counter > newest_) return true;
  const uint64_t age = newest_ - counter;
  return age < kWidth && !((bits_ >> age) & 1u);
}

bool ReplayWindow::accept(uint32_t epoch, uint64_t counter) {
  if (!wouldAccept(epoch, counter)) return false;
  if (!seen_ || epoch > epoch_) {
    seen_ = true;
    epoch_ = epoch;
    newest_ = counter;
    bits_ = 1;
  } else if (counter > newest_) {
    const uint64_t shift = counter - newest_;
    bits_ = shift >= kWidth ? 1 : (bits_ << shift) | 1;
    newest_ = counter;
  } else {
    bits_ |= uint64_t{1} << (newest_ - counter);
  }
  return true;
}

DatagramOpener::DatagramOpener(const DeploymentKey &key, Options options) : key_(key), options_(std::move(options)) { ensureSodium(); }

OpenedDatagram DatagramOpener::refuse(DatagramVerdict verdict, OpenedDatagram opened) {
  opened.verdict = verdict;
  opened.frames = {};
  switch (verdict) {
    case DatagramVerdict::Accepted: break;
    case DatagramVerdict::TooShort: ++counters_.tooShort; break;
    case DatagramVerdict::BadTag: ++counters_.badTag; break;
    case DatagramVerdict::UnknownSender: ++counters_.unknownSender; break;
    case DatagramVerdict::Misdirected: ++counters_.misdirected; break;
    case DatagramVerdict::Replayed: ++counters_.replayed; break;
    case DatagramVerdict::StaleSession: ++counters_.staleSession; break;
  }
  return opened;
}

OpenedDatagram DatagramOpener::open(std::span<const uint8_t> datagram) {
  OpenedDatagram opened;
  if (datagram.size() < kTrailerBytes) return refuse(DatagramVerdict::TooShort, opened);
  const std::size_t trailerAt = datagram.size() - kTrailerBytes;
  const uint8_t *t = datagram.data() + trailerAt;
  // An unknown version cannot be parsed; the tag is not checked for it (it would be over other fields).
  if (t[0] != kTrailerVersion) return refuse(DatagramVerdict::TooShort, opened);
  const std::size_t tagAt = datagram.size() - kTagBytes;
  const auto expected = fullTag(key_, datagram.first(tagAt));
  if (sodium_memcmp(expected.data(), datagram.data() + tagAt, kTagBytes) != 0) return refuse(DatagramVerdict::BadTag, opened);

  opened.trailer.receiver = t[1];
  opened.trailer.sender = t[2];
  opened.trailer.epoch = static_cast<uint32_t>(getLe(t + 3, 4));
  opened.trailer.counter = getLe(t + 7, 8);
  opened.trailer.peerSession = getLe(t + 15, 8);
  if (!options_.senders.contains(opened.trailer.sender)) return refuse(DatagramVerdict::UnknownSender, opened);
  if (opened.trailer.receiver != options_.ownId) return refuse(DatagramVerdict::Misdirected, opened);
  ReplayWindow &window = windows_[opened.trailer.sender];
  if (!window.wouldAccept(opened.trailer.epoch, opened.trailer.counter)) return refuse(DatagramVerdict::Replayed, opened);
  opened.presession = opened.trailer.peerSession == 0;
  const bool sessionOk = opened.trailer.peerSession == options_.session || (opened.presession && options_.acceptPresession);
  // A stale datagram is still the sender's own (the tag holds): recording it lets a restarted
  // center's window catch up with the live sender sooner, shrinking what old hellos can replay.
  window.accept(opened.trailer.epoch, opened.trailer.counter);
  if (!sessionOk) return refuse(DatagramVerdict::StaleSession, opened);
  opened.verdict = DatagramVerdict::Accepted;
  opened.frames = datagram.first(trailerAt);
  ++counters_.accepted;
  return opened;
}

}  // namespace cairn::center
