// The fault relay on real loopback sockets: a client talks through it to an echoing target;
// every datagram sent is accounted for at both ends, and each fault's count is within a
// Hoeffding bound of its rate.
#include "center/fault_relay.h"

#include <QUdpSocket>
#include <QtTest>

#include <cmath>

using namespace cairn::center;

namespace {

/// Hoeffding: for n independent draws of rate p, P(|k/n − p| ≥ t) ≤ 2·exp(−2nt²). With
/// t = sqrt(ln(2/δ) / 2n) a correct relay fails a check with probability at most δ (the
/// seed is fixed, so in practice never; the bound holds for any seed).
double hoeffdingHalfWidth(uint64_t n, double delta = 1e-6) { return std::sqrt(std::log(2.0 / delta) / (2.0 * static_cast<double>(n))); }

void expectRate(const char *what, uint64_t k, uint64_t n, double p) {
  QVERIFY(n > 0);
  const double rate = static_cast<double>(k) / static_cast<double>(n), t = hoeffdingHalfWidth(n);
  QVERIFY2(std::abs(rate - p) < t, qPrintable(QStringLiteral("%1: %2 of %3 = %4, expected %5 ± %6").arg(what).arg(k).arg(n).arg(rate).arg(p).arg(t)));
}

QByteArray payload(quint32 seq) {
  QByteArray b(32, '\0');
  for (int i = 0; i < 4; ++i) b[i] = static_cast<char>(seq >> (8 * i));
  // Every byte of an odd-constant product of the sequence number: a flip in the number shows in the pattern.
  const uint64_t h = static_cast<uint64_t>(seq) * 0x9E3779B97F4A7C15ull;
  for (int i = 4; i < b.size(); ++i) b[i] = static_cast<char>((h >> (8 * (i % 8))) ^ static_cast<uint64_t>(i));
  return b;
}

bool intact(const QByteArray &b, quint32 *seq) {
  if (b.size() != 32) return false;
  quint32 s = 0;
  for (int i = 0; i < 4; ++i) s |= static_cast<quint32>(static_cast<uint8_t>(b[i])) << (8 * i);
  *seq = s;
  return b == payload(s);
}

struct Endpoint {
  QUdpSocket socket;
  uint64_t received = 0, damaged = 0, late = 0;
  qint64 newest = -1;
  void drain(bool echo) {
    while (socket.hasPendingDatagrams()) {
      QHostAddress from;
      quint16 port = 0;
      QByteArray b(static_cast<qsizetype>(socket.pendingDatagramSize()), Qt::Uninitialized);
      b.resize(socket.readDatagram(b.data(), b.size(), &from, &port));
      ++received;
      quint32 seq = 0;
      if (!intact(b, &seq)) {
        ++damaged;
      } else if (static_cast<qint64>(seq) < newest) {
        ++late;
      } else {
        newest = seq;
      }
      if (echo) socket.writeDatagram(b, from, port);
    }
  }
};

}  // namespace

class TestFaultRelay : public QObject {
  Q_OBJECT
 private slots:
  void countsEveryFaultAtItsRate() {
    Endpoint target, client;
    QVERIFY(target.socket.bind(QHostAddress::LocalHost, 0));
    QVERIFY(client.socket.bind(QHostAddress::LocalHost, 0));
    connect(&target.socket, &QUdpSocket::readyRead, this, [&] { target.drain(true); });
    connect(&client.socket, &QUdpSocket::readyRead, this, [&] { client.drain(false); });

    FaultRelayOptions o;
    o.targetPort = target.socket.localPort();
    o.rates = {0.2, 0.2, 0.2, 0.05};
    o.seed = 42;
    o.holdMs = 20;
    FaultRelay relay(o);
    QString error;
    QVERIFY2(relay.start(&error), qPrintable(error));
    QVERIFY(relay.port() != 0);

    constexpr quint32 kDatagrams = 3000;
    for (quint32 seq = 0; seq < kDatagrams; ++seq) {
      client.socket.writeDatagram(payload(seq), QHostAddress::LocalHost, relay.port());
      if (seq % 20 == 19) QTest::qWait(2);  // paced, so no socket buffer overflows and every loss is the relay's
    }
    QTRY_COMPARE_WITH_TIMEOUT(relay.toTarget().received, uint64_t{kDatagrams}, 10000);
    QTRY_COMPARE_WITH_TIMEOUT(target.received, relay.toTarget().sent, 10000);
    QTRY_COMPARE_WITH_TIMEOUT(relay.toClients().received, target.received, 10000);
    QTRY_COMPARE_WITH_TIMEOUT(client.received, relay.toClients().sent, 10000);

    for (const FaultCounters *c : {&relay.toTarget(), &relay.toClients()}) {
      const uint64_t kept = c->received - c->lost;
      QCOMPARE(c->writeFailed, uint64_t{0});
      QCOMPARE(c->sent, kept + c->duplicated);  // every datagram kept goes out, a duplicate twice
      expectRate("loss", c->lost, c->received, o.rates.loss);
      expectRate("duplicate", c->duplicated, kept, o.rates.duplicate);
      expectRate("reorder", c->reordered, kept, o.rates.reorder);
      expectRate("corrupt", c->corrupted, kept, o.rates.corrupt);
    }
    // What the ends saw agrees: a corrupted datagram arrives damaged (twice when also
    // duplicated), and held ones arrive behind newer ones.
    const FaultCounters &up = relay.toTarget();
    QVERIFY(target.damaged >= up.corrupted && target.damaged <= 2 * up.corrupted);
    QVERIFY(target.late > 0);
    QVERIFY2(target.late <= 2 * up.reordered,
             qPrintable(QStringLiteral("%1 late, %2 reordered").arg(target.late).arg(up.reordered)));
    QVERIFY(client.damaged > target.damaged);  // both ways corrupt
  }

  void aCleanRelayChangesNothingAndServesSeveralClients() {
    Endpoint target, a, b;
    QVERIFY(target.socket.bind(QHostAddress::LocalHost, 0));
    QVERIFY(a.socket.bind(QHostAddress::LocalHost, 0));
    QVERIFY(b.socket.bind(QHostAddress::LocalHost, 0));
    connect(&target.socket, &QUdpSocket::readyRead, this, [&] { target.drain(true); });
    connect(&a.socket, &QUdpSocket::readyRead, this, [&] { a.drain(false); });
    connect(&b.socket, &QUdpSocket::readyRead, this, [&] { b.drain(false); });
    FaultRelayOptions o;
    o.targetPort = target.socket.localPort();
    FaultRelay relay(o);
    QVERIFY(relay.start());
    for (quint32 seq = 0; seq < 100; ++seq) {
      a.socket.writeDatagram(payload(seq), QHostAddress::LocalHost, relay.port());
      if (seq < 50) b.socket.writeDatagram(payload(seq), QHostAddress::LocalHost, relay.port());
      if (seq % 10 == 9) QTest::qWait(2);
    }
    QTRY_COMPARE_WITH_TIMEOUT(a.received, uint64_t{100}, 5000);
    QTRY_COMPARE_WITH_TIMEOUT(b.received, uint64_t{50}, 5000);  // replies go back to the client that sent
    QCOMPARE(a.damaged + b.damaged + a.late + b.late, uint64_t{0});
    QCOMPARE(relay.toTarget().lost + relay.toTarget().duplicated + relay.toTarget().reordered + relay.toTarget().corrupted,
             uint64_t{0});
  }

  void aTakenPortIsAnError() {
    QUdpSocket taken;
    QVERIFY(taken.bind(QHostAddress::LocalHost, 0));
    FaultRelayOptions o;
    o.listenPort = taken.localPort();
    o.targetPort = 9;
    FaultRelay relay(o);
    QString error;
    QVERIFY(!relay.start(&error));
    QVERIFY2(error.contains("cannot listen"), qPrintable(error));
  }
};

QTEST_GUILESS_MAIN(TestFaultRelay)
#include "test_fault_relay.moc"
