#include "console/console_main.h"

#include "console/console_options.h"
#include "console/main_window.h"

#include "widgets/view3d/vtk_view_host.h"
#include "widgets/view3d/vtk_view_widget.h"

#include <QApplication>
#include <QPixmap>
#include <QTextStream>
#include <QTimer>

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

  // VTK's OpenGL 3.2 core context for the 3D Map tab: the default format must be set before
  // the QApplication exists. Harmless where GL is unusable (the tab then says why).
  QSurfaceFormat::setDefaultFormat(view3d::VtkViewWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("cairn"));
  QApplication::setApplicationDisplayName(QStringLiteral("Cairn"));

  MainWindow window(options);
  window.resize(1400, 900);
  window.show();
  window.start();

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
