#include "links/usarsim_settings.h"

#include <QStringList>

#include <cmath>

namespace cairn {

std::optional<UsarsimSettings> UsarsimSettings::fromQuery(const QString &query, QString *error) {
  auto fail = [&](const QString &why) -> std::optional<UsarsimSettings> {
    if (error) *error = why;
    return std::nullopt;
  };
  UsarsimSettings s;
  for (const QString &item : query.split('&', Qt::SkipEmptyParts)) {
    const qsizetype eq = item.indexOf('=');
    const QString key = item.left(eq).toLower(), value = eq < 0 ? QString() : item.mid(eq + 1);
    bool ok = false;
    auto positive = [&](double *out) {
      const double v = value.toDouble(&ok);
      if (!ok || !(v > 0) || !std::isfinite(v)) return false;
      *out = v;
      return true;
    };
    if (key == "robots") {
      for (const QString &r : value.split(';', Qt::SkipEmptyParts)) {
        const qsizetype at = r.indexOf('@');
        UsarsimRobot robot;
        const uint id = r.left(at).toUInt(&ok);
        if (!ok || id < 1 || id > 253) return fail(QStringLiteral("robot '%1': the ID must be 1 to 253").arg(r.left(at)));
        robot.id = static_cast<quint8>(id);
        if (at >= 0) {
          const QStringList pose = r.mid(at + 1).split(',');
          if (pose.size() < 2 || pose.size() > 3)
            return fail(QStringLiteral("robot %1: pose '%2' must be x,y[,yaw]").arg(id).arg(r.mid(at + 1)));
          double v[3] = {0, 0, 0};
          for (int i = 0; i < pose.size(); ++i) {
            v[i] = pose[i].toDouble(&ok);
            if (!ok || !std::isfinite(v[i])) return fail(QStringLiteral("robot %1: '%2' is not a number").arg(id).arg(pose[i]));
          }
          robot.x = v[0], robot.y = v[1], robot.yaw = v[2];
        }
        for (const UsarsimRobot &other : s.robots)
          if (other.id == robot.id) return fail(QStringLiteral("robot %1 given twice").arg(id));
        s.robots.append(robot);
      }
    } else if (key == "class") {
      if (value.isEmpty() || value.contains(' ') || value.contains('{') || value.contains('}'))
        return fail(QStringLiteral("class '%1' must be one word, e.g. USARBot.P2AT").arg(value));
      s.robotClass = value;
    } else if (key == "wheelbase") {
      if (!positive(&s.wheelBase)) return fail(QStringLiteral("wheelbase '%1' must be a length above 0 in metres").arg(value));
    } else if (key == "wheelradius") {
      if (!positive(&s.wheelRadius))
        return fail(QStringLiteral("wheelradius '%1' must be a length above 0 in metres").arg(value));
    } else if (key == "maxrange") {
      if (!positive(&s.laserMaxRange)) return fail(QStringLiteral("maxrange '%1' must be a range above 0 in metres").arg(value));
    } else if (key == "irrange") {
      if (!positive(&s.infraredMaxRange))
        return fail(QStringLiteral("irrange '%1' must be a range above 0 in metres").arg(value));
    } else {
      return fail(QStringLiteral("unknown option '%1' (robots, class, wheelbase, wheelradius, maxrange, irrange)").arg(key));
    }
  }
  if (s.robots.isEmpty()) return fail(QStringLiteral("no robots: add ?robots=ID@X,Y,YAW[;ID@X,Y,YAW…]"));
  return s;
}

QString UsarsimSettings::query() const {
  QStringList robotsText;
  for (const UsarsimRobot &r : robots) robotsText << QStringLiteral("%1@%2,%3,%4").arg(r.id).arg(r.x).arg(r.y).arg(r.yaw);
  return QStringLiteral("robots=%1&class=%2&wheelbase=%3&wheelradius=%4&maxrange=%5&irrange=%6")
      .arg(robotsText.join(';'), robotClass)
      .arg(wheelBase)
      .arg(wheelRadius)
      .arg(laserMaxRange)
      .arg(infraredMaxRange);
}

}  // namespace cairn
