#include "store/float_blob.h"

#include <QtEndian>

#include <cmath>
#include <cstring>

namespace cairn {

QByteArray encodeFloatBlob(const std::vector<float> &values) {
  QByteArray blob(static_cast<qsizetype>(values.size() * 4), Qt::Uninitialized);
  char *out = blob.data();
  for (float v : values) {
    qToLittleEndian(v, out);
    out += 4;
  }
  return blob;
}

bool decodeFloatBlob(const QByteArray &blob, std::vector<float> *values) {
  values->clear();
  if (blob.size() % 4 != 0) return false;
  values->resize(static_cast<std::size_t>(blob.size() / 4));
  const char *in = blob.constData();
  for (float &v : *values) {
    v = qFromLittleEndian<float>(in);
    in += 4;
  }
  return true;
}

QString floatBlobToText(const QByteArray &blob) {
  std::vector<float> values;
  if (!decodeFloatBlob(blob, &values)) return QStringLiteral("<%1 bytes, not float32>").arg(blob.size());
  QString text;
  text.reserve(static_cast<qsizetype>(values.size() * 7));
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) text += QLatin1Char(' ');
    text += std::isnan(values[i]) ? QStringLiteral("nan") : QString::number(values[i], 'g', 7);
  }
  return text;
}

}  // namespace cairn
