#include "console/console_main.h"

#include "center/coordinator_uplink.h"
#include "console/center_window.h"
#include "console/console_options.h"
#include "console/main_window.h"
#include "runtime/scenario.h"

#include "widgets/view3d/vtk_view_host.h"
#include "widgets/view3d/vtk_view_widget.h"

#include <QApplication>
#include <QPushButton>
#include <QPixmap>
#include <QTextStream>
#include <QTimer>

#include <memory>
#include <optional>

namespace cairn::console {

QString windowOptionsHelp() { return consoleOptionsHelp(); }

int runConsole(int argc, char **argv, const QString &commandLineHelp) {
  // Parsed before QApplication exists, so --help and a mistyped option need no display.
  QStringList arguments;
  for (int i = 1; i < argc; ++i) arguments << QString::fromLocal8Bit(argv[i]);
  const ConsoleOptionsParse parsed = parseConsoleOptions(arguments);
  if (parsed.helpRequested) {
    QTextStream(stdout) << commandLineHelp << windowOptionsHelp();
    return 0;
  }
  if (!parsed.ok()) {
    QTextStream(stderr) << "cairn: " << parsed.error << "\n" << windowOptionsHelp();
    return 2;
  }
  const ConsoleOptions options = parsed.options;
  // The center's deployment and key are read before the window too: a wrong one is a
  // command-line error, not a window that cannot work.
  std::optional<center::ControlCenterOptions> centerOptions;
  if (options.isCenter()) {
    QString error;
    centerOptions = centerOptionsFor(options, &error);
    if (!centerOptions) {
      QTextStream(stderr) << "cairn: --center: " << error << "\n";
      return 2;
    }
  }

  // VTK's OpenGL 3.2 core context for the 3D Map tab: the default format must be set before
  // the QApplication exists. Harmless where GL is unusable (the tab then says why).
  QSurfaceFormat::setDefaultFormat(view3d::VtkViewWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("cairn"));
  QApplication::setApplicationDisplayName(QStringLiteral("Cairn"));

  std::unique_ptr<QMainWindow> shown;
  if (centerOptions) {
    auto center = std::make_unique<CenterWindow>(*centerOptions);
    center->resize(1400, 900);
    center->show();
    if (const QString error = center->start(); !error.isEmpty()) {
      QTextStream(stderr) << "cairn: --center: " << error << "\n";
      return 1;
    }
    if (options.exploreAt >= 0) {
      QPushButton *explore = center->exploreButton();
      QTimer::singleShot(int(options.exploreAt * 1000), explore, [explore] { explore->setChecked(true); });
    }
    shown = std::move(center);
  } else {
    auto console = std::make_unique<MainWindow>(options);
    console->resize(1400, 900);
    console->show();
    console->start();
    if (!options.reportTo.isEmpty()) {
      // The coordinator's frame is its first robot's start pose, as for `cairn run --center`.
      std::optional<runtime::Scenario> scenario;
      if (!options.scenario.isEmpty()) scenario = runtime::loadScenario(runtime::resolveScenarioPath(options.scenario), nullptr);
      QString error;
      const auto uplink = center::uplinkOptions(options.reportTo, options.coordinatorId, options.centerKey,
                                                scenario ? &*scenario : nullptr, &error);
      if (!uplink || !console->teamRuntime()) {
        QTextStream(stderr) << "cairn: --center: " << (uplink ? QStringLiteral("no team runtime to report from") : error) << "\n";
        return 2;
      }
      auto *link = new center::CoordinatorUplink(*console->teamRuntime(), *uplink, console.get());
      if (const QString why = link->start(); !why.isEmpty()) QTextStream(stderr) << "cairn: --center: " << why << "\n";
    }
    shown = std::move(console);
  }
  QMainWindow &window = *shown;

  int exitCode = 0;
  if (options.quitAfterSeconds > 0) {
    QTimer::singleShot(static_cast<int>(options.quitAfterSeconds * 1000), &window, [&window, &exitCode, options] {
      if (!options.screenshotPath.isEmpty() && !view3d::VtkViewHost::grabWithViews(&window).save(options.screenshotPath)) {
        QTextStream(stderr) << "cairn: cannot write the screenshot " << options.screenshotPath << "\n";
        exitCode = 1;
      }
      window.close();
    });
  }
  const int appCode = app.exec();
  return exitCode ? exitCode : appCode;
}

}  // namespace cairn::console
