// Authenticated datagrams: good ones open, forged, corrupted, truncated, replayed,
// misdirected and stale-session ones are refused and counted apart; restarts of either side
// behave as core/center/README.md says; key files are checked.
#include "center/center_messages.h"
#include "center/secure_datagram.h"

#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <sys/stat.h>

using namespace cairn;
using namespace cairn::center;

namespace {

DeploymentKey keyOf(uint8_t fill) {
  DeploymentKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<uint8_t>(fill + i);
  return k;
}

std::vector<uint8_t> framesOf(const CenterMessage &m, uint8_t src, uint8_t dst) {
  return buildFrame(encodeMessage(m, src, dst).packet);
}

// QtTest cannot print the enum (cairn's toString returns a string_view): compare the names.
QString name(DatagramVerdict v) { return QString::fromLatin1(toString(v).data(), static_cast<qsizetype>(toString(v).size())); }
#define QCOMPARE_VERDICT(actual, expected) QCOMPARE(name(actual), name(expected))

constexpr uint8_t kCoordinator = 7;
constexpr uint64_t kNonce = 0x1122334455667788ull;

DatagramOpener centerOpener(const DeploymentKey &key, uint64_t session = kNonce) {
  return DatagramOpener(key, {kCenterId, {kCoordinator, 8}, session, true});
}

void writeFile(const QString &path, const QByteArray &text, mode_t mode) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  f.write(text);
  f.close();
  QCOMPARE(::chmod(QFile::encodeName(path).constData(), mode), 0);
}

}  // namespace

class TestSecureDatagram : public QObject {
  Q_OBJECT
 private slots:
  void goodDatagramOpensToItsFrames() {
    const DeploymentKey key = keyOf(1);
    DatagramSealer sealer(key, kCoordinator, 100);
    DatagramOpener opener = centerOpener(key);
    const auto frames = framesOf(RequestPoses{}, kCenterId, kCoordinator);
    const auto datagram = sealer.seal(frames, kCenterId, kNonce);
    QCOMPARE(datagram.size(), frames.size() + kTrailerBytes);
    const OpenedDatagram o = opener.open(datagram);
    QVERIFY(o.accepted());
    QVERIFY(!o.presession);
    QCOMPARE(std::vector<uint8_t>(o.frames.begin(), o.frames.end()), frames);
    QCOMPARE(o.trailer.sender, kCoordinator);
    QCOMPARE(o.trailer.epoch, 100u);
    QCOMPARE(o.trailer.counter, 0ull);
    QCOMPARE(opener.counters().accepted, 1ull);
    QCOMPARE(opener.counters().refused(), 0ull);
    QCOMPARE(sealer.nextCounter(), 1ull);
  }

  void trailerBytesAreWhereTheReadmeSays() {
    DatagramSealer sealer(keyOf(1), kCoordinator, 0x01020304);
    const uint8_t frame[] = {0xAB};
    sealer.seal(frame, kCenterId, 0);
    const auto d = sealer.seal(frame, kCenterId, 0x0A0B0C0D0E0F1011ull);
    QCOMPARE(d.size(), std::size_t{1 + 39});
    QCOMPARE(d[1], kTrailerVersion);
    QCOMPARE(d[2], kCenterId);
    QCOMPARE(d[3], kCoordinator);
    QCOMPARE(d[4], uint8_t{0x04});  // epoch, little-endian
    QCOMPARE(d[7], uint8_t{0x01});
    QCOMPARE(d[8], uint8_t{1});  // counter 1
    QCOMPARE(d[16], uint8_t{0x11});  // peer session
    QCOMPARE(d[23], uint8_t{0x0A});
  }

  void forgedWrongKeyAndEveryBitFlipAreBadTags() {
    const DeploymentKey key = keyOf(1);
    DatagramOpener opener = centerOpener(key);
    DatagramSealer other(keyOf(2), kCoordinator, 1);
    QCOMPARE_VERDICT(opener.open(other.seal(framesOf(RequestPoses{}, 1, 2), kCenterId, kNonce)).verdict, DatagramVerdict::BadTag);

    // A forger without the key: right trailer, made-up tag.
    DatagramSealer honest(key, kCoordinator, 1);
    auto forged = honest.seal(framesOf(Stop{1, 0}, 1, 2), kCenterId, kNonce);
    for (std::size_t i = forged.size() - kTagBytes; i < forged.size(); ++i) forged[i] = 0x5A;
    QCOMPARE_VERDICT(opener.open(forged).verdict, DatagramVerdict::BadTag);

    const auto good = honest.seal(framesOf(Stop{2, 0}, 1, 2), kCenterId, kNonce);
    uint64_t flips = 0;
    for (std::size_t i = 0; i < good.size(); ++i)
      for (int bit = 0; bit < 8; ++bit) {
        auto bad = good;
        bad[i] ^= static_cast<uint8_t>(1u << bit);
        const DatagramVerdict v = opener.open(bad).verdict;
        // The trailer's version byte is checked before the tag.
        const bool versionByte = i == good.size() - kTrailerBytes;
        QVERIFY2(v == (versionByte ? DatagramVerdict::TooShort : DatagramVerdict::BadTag), qPrintable(QString::number(i)));
        ++flips;
      }
    QCOMPARE(opener.counters().badTag, 2 + flips - 8);
    QCOMPARE(opener.counters().accepted, 0ull);
    QVERIFY(opener.open(good).accepted());  // none of that moved the window
  }

  void truncatedDatagramsAreRefused() {
    const DeploymentKey key = keyOf(1);
    DatagramSealer sealer(key, kCoordinator, 1);
    DatagramOpener opener = centerOpener(key);
    const auto good = sealer.seal(framesOf(RequestPoses{}, 1, 2), kCenterId, kNonce);
    uint64_t shortOnes = 0, badTags = 0;
    for (std::size_t n = 0; n < good.size(); ++n) {
      const DatagramVerdict v = opener.open(std::span(good).first(n)).verdict;
      QVERIFY(v == DatagramVerdict::TooShort || v == DatagramVerdict::BadTag);
      (v == DatagramVerdict::TooShort ? shortOnes : badTags)++;
    }
    QVERIFY(shortOnes >= kTrailerBytes);
    QCOMPARE(opener.counters().tooShort, shortOnes);
    QCOMPARE(opener.counters().badTag, badTags);
    QCOMPARE(opener.counters().accepted, 0ull);
  }

  void replaysAreRefusedInsideAndBehindTheWindow() {
    const DeploymentKey key = keyOf(1);
    DatagramSealer sealer(key, kCoordinator, 5);
    DatagramOpener opener = centerOpener(key);
    std::vector<std::vector<uint8_t>> sent;
    for (int i = 0; i < 200; ++i) sent.push_back(sealer.seal(framesOf(RequestPoses{}, 1, 2), kCenterId, kNonce));
    // Out of order inside the window is fine, once.
    QVERIFY(opener.open(sent[10]).accepted());
    QVERIFY(opener.open(sent[3]).accepted());
    QVERIFY(opener.open(sent[70]).accepted());
    QCOMPARE_VERDICT(opener.open(sent[10]).verdict, DatagramVerdict::Replayed);  // inside the window, seen
    QVERIFY(opener.open(sent[7]).accepted());                           // 63 below 70: still in the window
    QCOMPARE_VERDICT(opener.open(sent[6]).verdict, DatagramVerdict::Replayed);  // 64 below: too old
    QCOMPARE_VERDICT(opener.open(sent[70]).verdict, DatagramVerdict::Replayed);
    QVERIFY(opener.open(sent[199]).accepted());
    QCOMPARE_VERDICT(opener.open(sent[135]).verdict, DatagramVerdict::Replayed);
    QVERIFY(opener.open(sent[136]).accepted());
    QCOMPARE(opener.counters().replayed, 4ull);
    QCOMPARE(opener.counters().accepted, 6ull);
  }

  void senderRestartWithANewEpochIsAcceptedAndItsOldDatagramsAreNot() {
    const DeploymentKey key = keyOf(1);
    DatagramOpener opener = centerOpener(key);
    DatagramSealer before(key, kCoordinator, 10);
    std::vector<std::vector<uint8_t>> old;
    for (int i = 0; i < 5; ++i) old.push_back(before.seal(framesOf(RequestPoses{}, 1, 2), kCenterId, kNonce));
    QVERIFY(opener.open(old[4]).accepted());
    DatagramSealer after(key, kCoordinator, 11);  // restarted: counter from 0 again
    QVERIFY(opener.open(after.seal(framesOf(Hello{kCoordinator, 1, 11, {}}, 1, 2), kCenterId, 0)).accepted());
    QVERIFY(opener.open(after.seal(framesOf(RequestPoses{}, 1, 2), kCenterId, kNonce)).accepted());
    for (const auto &d : old) QCOMPARE_VERDICT(opener.open(d).verdict, DatagramVerdict::Replayed);  // an older epoch
  }

  void staleSessionIsRefusedAndTheCoordinatorReHellos() {
    // The center restarts: a new opener (no memory) with a new nonce.
    const DeploymentKey key = keyOf(1);
    DatagramSealer coordinator(key, kCoordinator, 20);
    DatagramOpener first = centerOpener(key, kNonce);
    const auto captured = coordinator.seal(framesOf(RequestPoses{}, 1, 2), kCenterId, kNonce);
    QVERIFY(first.open(captured).accepted());

    DatagramOpener restarted = centerOpener(key, kNonce + 1);
    const OpenedDatagram replayed = restarted.open(captured);
    QCOMPARE_VERDICT(replayed.verdict, DatagramVerdict::StaleSession);
    QCOMPARE(replayed.trailer.sender, kCoordinator);  // authentic: the center may answer it with a HelloAck
    // The live coordinator's next datagram still has the old nonce: refused the same way …
    QCOMPARE_VERDICT(restarted.open(coordinator.seal(framesOf(RequestPoses{}, 1, 2), kCenterId, kNonce)).verdict,
             DatagramVerdict::StaleSession);
    // … so it says hello again (peer session 0), which a center takes, marked presession …
    const OpenedDatagram hello = restarted.open(coordinator.seal(framesOf(Hello{kCoordinator, 1, 20, {}}, 1, 2), kCenterId, 0));
    QVERIFY(hello.accepted());
    QVERIFY(hello.presession);
    // … and talks on with the new nonce.
    QVERIFY(restarted.open(coordinator.seal(framesOf(RequestPoses{}, 1, 2), kCenterId, kNonce + 1)).accepted());
    // Stale datagrams move the window too (they are authentic): the same one again is a replay.
    QCOMPARE_VERDICT(restarted.open(captured).verdict, DatagramVerdict::Replayed);
    QCOMPARE(restarted.counters().staleSession, 2ull);
  }

  void coordinatorRefusesCenterDatagramsOfItsPreviousLife() {
    // Center → coordinator datagrams carry the coordinator's boot epoch as the peer session.
    const DeploymentKey key = keyOf(1);
    DatagramSealer center(key, kCenterId, 500);
    const auto toOldLife = center.seal(framesOf(Stop{1, 0}, kCenterId, kCoordinator), kCoordinator, 30);
    DatagramOpener coordinator(key, {kCoordinator, {kCenterId}, 31, false});  // restarted with epoch 31
    QCOMPARE_VERDICT(coordinator.open(toOldLife).verdict, DatagramVerdict::StaleSession);
    QCOMPARE_VERDICT(coordinator.open(center.seal(framesOf(Stop{2, 0}, kCenterId, kCoordinator), kCoordinator, 0)).verdict,
             DatagramVerdict::StaleSession);  // a coordinator takes no presession datagrams
    QVERIFY(coordinator.open(center.seal(framesOf(Stop{3, 0}, kCenterId, kCoordinator), kCoordinator, 31)).accepted());
  }

  void unknownSenderAndMisdirectedAreRefused() {
    const DeploymentKey key = keyOf(1);
    DatagramOpener opener = centerOpener(key);
    DatagramSealer stranger(key, 99, 1);  // has the key but is not in the deployment's list
    QCOMPARE_VERDICT(opener.open(stranger.seal(framesOf(Hello{99, 1, 1, {}}, 99, kCenterId), kCenterId, 0)).verdict,
             DatagramVerdict::UnknownSender);
    DatagramSealer member(key, 8, 1);
    QCOMPARE_VERDICT(opener.open(member.seal(framesOf(RequestPoses{}, 1, 2), 9, kNonce)).verdict, DatagramVerdict::Misdirected);
    QCOMPARE(opener.counters().unknownSender, 1ull);
    QCOMPARE(opener.counters().misdirected, 1ull);
    opener.addSender(99);
    QVERIFY(opener.open(stranger.seal(framesOf(Hello{99, 1, 1, {}}, 99, kCenterId), kCenterId, 0)).accepted());
  }

  void bootEpochsGrowEvenWhenTheClockStepsBack() {
    QTemporaryDir dir;
    const QString state = dir.filePath("epoch");
    const BootEpochResult first = nextBootEpoch(state, 1000);
    QVERIFY2(first.ok(), qPrintable(first.error));
    QCOMPARE(first.epoch, 1000u);
    QCOMPARE(nextBootEpoch(state, 1000).epoch, 1001u);  // restarted within the same second
    QCOMPARE(nextBootEpoch(state, 500).epoch, 1002u);   // the clock stepped back
    QCOMPARE(nextBootEpoch(state, 5000).epoch, 5000u);
    writeFile(state, "garbage", 0600);
    const BootEpochResult bad = nextBootEpoch(state, 6000);
    QVERIFY(!bad.ok());
    QVERIFY2(bad.error.contains("does not hold a boot epoch"), qPrintable(bad.error));
  }

  void keyFilesAreCheckedAndGenerated() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString path = dir.filePath("deployment.key");
    KeyLoadResult r = loadKeyFile(path);
    QVERIFY(!r.ok());
    QVERIFY2(r.error.contains("no such key file"), qPrintable(r.error));

    QCOMPARE(generateKeyFile(path), QString());
    struct stat st {};
    QCOMPARE(::stat(QFile::encodeName(path).constData(), &st), 0);
    QCOMPARE(st.st_mode & 0777, mode_t{0600});
    r = loadKeyFile(path);
    QVERIFY2(r.ok(), qPrintable(r.error));
    QVERIFY(generateKeyFile(path).contains("exists"));
    const QString second = dir.filePath("second.key");
    QCOMPARE(generateKeyFile(second), QString());
    QVERIFY(loadKeyFile(second).key->bytes != r.key->bytes);  // random, not fixed

    const QByteArray hex = QByteArray::fromStdString(keyToHex(keyOf(3)));
    writeFile(path, "  " + hex + "\n", 0600);
    r = loadKeyFile(path);
    QVERIFY(r.ok());
    QVERIFY(r.key->bytes == keyOf(3).bytes);

    writeFile(path, hex, 0644);
    r = loadKeyFile(path);
    QVERIFY(!r.ok());
    QVERIFY2(r.error.contains("readable by every user"), qPrintable(r.error));

    writeFile(path, hex.left(40), 0600);
    QVERIFY(loadKeyFile(path).error.contains("64 hex digits"));
    QByteArray notHex = hex;
    notHex[10] = 'g';
    writeFile(path, notHex, 0600);
    QVERIFY2(loadKeyFile(path).error.contains("character 11"), qPrintable(loadKeyFile(path).error));
  }
};

QTEST_APPLESS_MAIN(TestSecureDatagram)
#include "test_secure_datagram.moc"
