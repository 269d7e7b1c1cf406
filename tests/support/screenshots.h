#pragma once
// CAIRN_TEST_SCREENSHOTS=DIR: the window tests save what the user sees there as
// DIR/screenshot-VIEW.png (the docs/ pictures come from these). Header-only; the test
// links Qt Widgets itself.

#include <QDir>
#include <QPixmap>
#include <QTest>
#include <QWidget>

#include <functional>

namespace cairn::testing {

/// Saves `widget` as screenshot-`view`.png after `settleMs` (a failed save fails the
/// test); does nothing without CAIRN_TEST_SCREENSHOTS. `grab` replaces QWidget::grab()
/// (the 3D view is a native window and needs a grab of its own).
inline void saveLook(QWidget &widget, const QString &view, int settleMs = 250,
                     const std::function<QPixmap(QWidget *)> &grab = {}) {
  const QString dir = qEnvironmentVariable("CAIRN_TEST_SCREENSHOTS");
  if (dir.isEmpty()) return;
  QDir().mkpath(dir);
  QTest::qWait(settleMs);
  const QString path = dir + QStringLiteral("/screenshot-%1.png").arg(view);
  QVERIFY2((grab ? grab(&widget) : widget.grab()).save(path), qPrintable(path));
}

}  // namespace cairn::testing
