#include "cli/subcommands.h"
#include "cli/map_commands.h"
#include "cli/store_commands.h"

#include <QTextStream>

namespace cairn::cli {

const std::vector<Subcommand> &subcommands() {
  static const std::vector<Subcommand> table{
      {"decode", "[--id N] [--layout FILE] [--show-garbage]",
       "read a raw byte stream on stdin and print every accepted and rejected frame as JSON lines", &runDecodeCommand},
      {"slam", "--mrclam DIR [--robots 1,2,3] [--association known|unknown|jcbb] [--alone] --report FILE.json",
       "run the cooperative EKF-SLAM core offline on a dataset and write accuracy and timing as JSON", &runSlamCommand},
      {"run", "--scenario FILE|NAME [--duration SECONDS] --report FILE.json [--db URI] [--center udp:HOST:PORT] | --deployment FILE|NAME …",
       "run a scenario's simulated team without a window (links, decoder, database, SLAM) and write "
       "ATE against the ground truth and the line-map error as JSON; or a whole deployment (center and "
       "coordinators as separate processes) and the global map's figures",
       &runRunCommand},
      {"center", "--deployment FILE|NAME [--key FILE] [--port PORT] [--duration S] [--report FILE.json]",
       "the control center without a window: takes a deployment's coordinators in over authenticated UDP "
       "and fuses their local maps into one global map",
       &runCenterCommand},
      {"key", "FILE", "make a new shared secret for a deployment (mode 0600)", &runKeyCommand},
      {"import", "mrclam DIR --db DB [--session NAME] | carmen FILE.log[.gz] --db DB [--session NAME]",
       "import a dataset into the team database as one session", &runImportCommand},
      {"export", "DB --table NAME --csv FILE|-", "write one database table as CSV", &runExportCommand},
      {"grid-from-plan", "PLAN --cell WxH --free P --unknown P [--cm-per-px S] --out FILE.xml|FILE.yaml",
       "turn a floor-plan image into an occupancy grid (MAPINFO XML or map_server YAML+PGM)", &runGridFromPlanCommand},
      {"lines-from-plan", "PLAN [--cm-per-px S] --out FILE.xml",
       "extract wall line segments from a floor-plan image (Canny + probabilistic Hough)", &runLinesFromPlanCommand},
      {"plan-path",
       "MAP --from X,Y --to X,Y[;X,Y…] --algorithm astar|dijkstra|greedy --heuristic manhattan|chebyshev|euclidean --out "
       "FILE.json",
       "plan a path on an occupancy grid (metres in, path and cost out)", &runPlanPathCommand},
      {"db", "check DB", "schema version, integrity and rows per table of a team database", &runDbCommand},
      {"sim", "--gamebots PORT --world FILE [--robots FILE] [--speed X] [--seed N] [--duration S]",
       "serve the built-in simulator over TCP in USARSim's Gamebots protocol (INIT, DRIVE, STA, SEN)", &runSimCommand},
      {"relay", "--listen PORT --to HOST:PORT [--loss P] [--duplicate P] [--reorder P] [--corrupt P] [--seed N] [--duration S]",
       "relay UDP datagrams (coordinators <-> center) with seeded loss, duplication, reordering and corruption", &runRelayCommand},
  };
  return table;
}

const Subcommand *findSubcommand(const QString &name) {
  for (const auto &s : subcommands())
    if (name == QLatin1String(s.name)) return &s;
  return nullptr;
}

QString usage() {
  QString text;
  QTextStream out(&text);
  out << "Cairn — operator console for teams of mapping robots\n\n"
      << "usage: cairn                 open the console window\n"
      << "       cairn SUBCOMMAND …    run a tool without a display\n\n"
      << "subcommands:\n";
  for (const auto &s : subcommands()) out << "  " << s.name << " " << s.synopsis << "\n      " << s.summary << "\n";
  out << "\n`cairn SUBCOMMAND --help` describes one subcommand.\n";
  return text;
}

}  // namespace cairn::cli
