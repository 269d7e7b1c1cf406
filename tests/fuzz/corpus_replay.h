#pragma once
// Replays a fuzz target's seed corpus (tests/fuzz/corpus/TARGET) through its entry, as the
// regular tests do in every build: a broken property aborts the test. Small seeds go in
// with every prefix too (files cut short). Returns the number of seeds, -1 when a seed
// could not be read.
#include <QDir>
#include <QFile>

#include <cstddef>
#include <cstdint>

namespace cairn::test {

inline int replayFuzzCorpus(const char *target, int (*entry)(const uint8_t *, size_t), qsizetype prefixesUpTo = 0) {
  const QDir dir(QStringLiteral(CAIRN_TESTS_DIR "/fuzz/corpus/") + QLatin1String(target));
  const QStringList seeds = dir.entryList(QDir::Files, QDir::Name);
  for (const QString &name : seeds) {
    QFile f(dir.filePath(name));
    if (!f.open(QIODevice::ReadOnly)) return -1;
    const QByteArray bytes = f.readAll();
    const auto *data = reinterpret_cast<const uint8_t *>(bytes.constData());
    if (entry(data, static_cast<std::size_t>(bytes.size())) != 0) return -1;
    if (bytes.size() <= prefixesUpTo)
      for (qsizetype n = 0; n < bytes.size(); ++n)
        if (entry(data, static_cast<std::size_t>(n)) != 0) return -1;
  }
  return static_cast<int>(seeds.size());
}

}  // namespace cairn::test
