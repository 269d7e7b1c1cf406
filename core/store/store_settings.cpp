#include "store/store_settings.h"

#include <QDir>
#include <QStandardPaths>
#include <QUrl>
#include <QUrlQuery>

namespace cairn {

QString toString(StoreEngine engine) {
  return engine == StoreEngine::Sqlite ? QStringLiteral("sqlite") : QStringLiteral("postgresql");
}

StoreSettings StoreSettings::sqliteFile(const QString &path) {
  StoreSettings s;
  s.engine = StoreEngine::Sqlite;
  s.sqlitePath = path;
  return s;
}

std::optional<StoreSettings> StoreSettings::fromUri(const QString &uri, QString *error) {
  auto fail = [&](const QString &why) -> std::optional<StoreSettings> {
    if (error) *error = QStringLiteral("database '%1': %2").arg(uri, why);
    return std::nullopt;
  };
  if (uri.isEmpty()) return fail(QStringLiteral("no database given"));
  if (uri.startsWith(QLatin1String("postgresql://")) || uri.startsWith(QLatin1String("postgres://"))) {
    const QUrl url(uri);
    if (!url.isValid() || url.host().isEmpty()) return fail(QStringLiteral("expected postgresql://USER@HOST[:PORT]/DATABASE"));
    StoreSettings s;
    s.engine = StoreEngine::Postgres;
    s.host = url.host();
    s.port = url.port(5432);
    s.database = url.path().mid(1);
    if (s.database.isEmpty()) return fail(QStringLiteral("no database name after the host"));
    if (!url.userName().isEmpty()) s.user = url.userName();
    s.password = url.password();
    const QUrlQuery query(url);
    for (const auto &[key, value] : query.queryItems(QUrl::FullyDecoded)) {
      if (key != QLatin1String("coordinator"))
        return fail(QStringLiteral("unknown parameter '%1' (known: coordinator)").arg(key));
      s.coordinator = value;
    }
    return s;
  }
  QString path = uri;
  if (path.startsWith(QLatin1String("sqlite:"))) path = path.mid(7);
  if (path.isEmpty()) return fail(QStringLiteral("no file name after sqlite:"));
  return sqliteFile(path);
}

QString StoreSettings::defaultSqlitePath() {
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  return QDir(dir.isEmpty() ? QDir::homePath() : dir).filePath(QStringLiteral("cairn.db"));
}

QString StoreSettings::describe() const {
  if (engine == StoreEngine::Sqlite) return sqlitePath;
  return QStringLiteral("postgresql://%1@%2:%3/%4").arg(user, host).arg(port).arg(database);
}

}  // namespace cairn
