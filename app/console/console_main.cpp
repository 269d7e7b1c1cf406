#include "console_main.h"

#include <QApplication>
#include <QLabel>

namespace cairn::console {

QString windowOptionsHelp() { return {}; }

int runConsole(int argc, char **argv) {
  QApplication app(argc, argv);
  QLabel label("Cairn");
  label.show();
  return app.exec();
}

}  // namespace cairn::console
