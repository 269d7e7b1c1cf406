// Entry point: `cairn` opens the console window; `cairn SUBCOMMAND …` runs a tool
// without a display (see cli/subcommands.cpp).
#include "cli/subcommands.h"
#include "console/console_main.h"

#include <QCoreApplication>
#include <QTextStream>

int main(int argc, char **argv) {
  if (argc > 1 && argv[1][0] != '-') {
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName("cairn");
    QStringList args = QCoreApplication::arguments().mid(2);
    const auto *command = cairn::cli::findSubcommand(QString::fromLocal8Bit(argv[1]));
    if (!command) {
      QTextStream(stderr) << "cairn: unknown subcommand '" << argv[1] << "'\n\n" << cairn::cli::usage();
      return 2;
    }
    return command->run(args);
  }
  if (argc > 1 && (QByteArray(argv[1]) == "--help" || QByteArray(argv[1]) == "-h")) {
    QTextStream(stdout) << cairn::cli::usage() << cairn::console::windowOptionsHelp();
    return 0;
  }
  return cairn::console::runConsole(argc, argv);
}
