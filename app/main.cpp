// Entry point: `cairn` opens the console window; `cairn SUBCOMMAND …` runs a tool without a
// display (see cli/subcommands.cpp). Built with -DCAIRN_GUI=OFF, `cairn` has the
// subcommands only and links no display library.
#include "cli/subcommands.h"
#ifdef CAIRN_WITH_GUI
#include "console/console_main.h"
#endif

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
#ifdef CAIRN_WITH_GUI
  if (argc > 1 && (QByteArray(argv[1]) == "--help" || QByteArray(argv[1]) == "-h")) {
    QTextStream(stdout) << cairn::cli::usage() << cairn::console::windowOptionsHelp();
    return 0;
  }
  return cairn::console::runConsole(argc, argv, cairn::cli::usage());
#else
  const bool help = argc > 1 && (QByteArray(argv[1]) == "--help" || QByteArray(argv[1]) == "-h");
  QTextStream(help ? stdout : stderr) << cairn::cli::usage() << "\nThis cairn was built without the window (CAIRN_GUI=OFF).\n";
  return help ? 0 : 2;
#endif
}
