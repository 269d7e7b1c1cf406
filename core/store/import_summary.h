#pragma once
// What a dataset import did: the session it made and the rows per table.

#include <QList>
#include <QMap>
#include <QPair>
#include <QString>
#include <QStringList>
#include <QTextStream>

namespace cairn {

struct ImportSummary {
  QString error;  ///< the import was rolled back: nothing of it is stored
  qint64 sessionId = 0;
  QMap<QString, qint64> rows;     ///< table → rows stored
  QMap<QString, qint64> skipped;  ///< record kind → records not stored (unknown kinds)
  QString sessionName;            ///< as stored: "NAME (2)" when NAME was taken
  QStringList warnings;           ///< stored anyway, but worth saying (a renamed session)

  bool ok() const { return error.isEmpty(); }
  QString toText() const {
    QString text;
    QTextStream out(&text);
    if (!ok()) {
      out << "error: " << error << "\n";
      return text;
    }
    for (const QString &w : warnings) out << "warning: " << w << "\n";
    out << "session " << sessionId << (sessionName.isEmpty() ? QString() : QStringLiteral(" '%1'").arg(sessionName)) << "\n";
    for (auto it = rows.cbegin(); it != rows.cend(); ++it) out << "  " << it.key().leftJustified(20) << " " << it.value() << "\n";
    for (auto it = skipped.cbegin(); it != skipped.cend(); ++it) out << "  skipped " << it.key() << ": " << it.value() << "\n";
    return text;
  }
};

}  // namespace cairn
