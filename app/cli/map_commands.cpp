// The map subcommands: thin wrappers that parse arguments, call cairn_maps and report.
#include "cli/map_commands.h"
#include "cli/option_parser.h"

#include "maps/automatic_grid.h"
#include "maps/grid_image.h"
#include "maps/line_extractor.h"
#include "maps/line_map_format.h"
#include "maps/map_server_format.h"
#include "maps/mapinfo_format.h"
#include "maps/plan_image.h"
#include "maps/world_path_planner.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTextStream>

#include <cmath>
#include <optional>

namespace cairn::cli {

namespace {

using namespace cairn::maps;

constexpr int kOk = kExitOk, kFailed = kExitFailed;

int failure(const char *command, const std::string &message) {
  err() << "cairn " << command << ": " << QString::fromStdString(message) << "\n";
  err().flush();
  return kFailed;
}

std::optional<double> number(const QString &text) {
  bool ok = false;
  const double v = text.trimmed().toDouble(&ok);
  return ok && std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

std::optional<WorldPoint> point(const QString &text) {
  const QStringList parts = text.split(',');
  if (parts.size() != 2) return std::nullopt;
  const auto x = number(parts[0]), y = number(parts[1]);
  if (!x || !y) return std::nullopt;
  return WorldPoint{*x, *y};
}

QString extensionOf(const QString &path) { return path.section('.', -1).toLower(); }

}  // namespace

int runGridFromPlanCommand(const QStringList &args) {
  const char *cmd = "grid-from-plan";
  OptionParser parser({cmd,
                       "PLAN --cell WxH --free P --unknown P [--cm-per-px S] --out FILE.xml|FILE.yaml|FILE.png",
                       "Automatic occupancy grid from a floor plan (SPEC §6): per cell the percentage p of white pixels;\n"
                       "p >= free: free, unknown <= p < free: unknown, p < unknown: occupied. The output format follows\n"
                       "the extension: .xml MAPINFO, .yaml ROS map_server (+ .pgm beside it), .png image.",
                       {{"cell", "WxH", "cell width x height in cm, e.g. 50x50 (or 50)"},
                        {"free", "P", "free threshold, percent of white pixels"},
                        {"unknown", "P", "unknown threshold, percent of white pixels"},
                        {"cm-per-px", "S", "plan scale (default 1 cm per pixel)", "1"},
                        {"out", "FILE", "output file: .xml, .yaml or .png"}},
                       {{"PLAN", "floor plan image (PNG, JPEG, BMP, TIFF, PGM)"}}});
  if (const auto exit = parser.parse(args)) return *exit;
  if (parser.positionals().size() != 1) return parser.usageError("expected one PLAN image");
  for (const char *required : {"cell", "free", "unknown", "out"})
    if (!parser.isSet(required)) return parser.usageError(QString("--%1 is required").arg(required));

  AutomaticGridOptions options;
  const QStringList cell = parser.value("cell").toLower().split('x');
  const auto cw = number(cell.value(0)), ch = cell.size() == 2 ? number(cell[1]) : cw;
  if (cell.size() > 2 || !cw || !ch || *cw <= 0 || *ch <= 0)
    return parser.usageError("--cell: expected WxH in cm, e.g. 50x50, got \"" + parser.value("cell") + "\"");
  options.cellWidthCm = *cw;
  options.cellHeightCm = *ch;
  const auto freeP = number(parser.value("free")), unknownP = number(parser.value("unknown")),
             scale = number(parser.value("cm-per-px"));
  if (!freeP || *freeP < 0 || *freeP > 100)
    return parser.usageError("--free: expected a percentage 0–100, got \"" + parser.value("free") + "\"");
  if (!unknownP || *unknownP < 0 || *unknownP > 100)
    return parser.usageError("--unknown: expected a percentage 0–100, got \"" + parser.value("unknown") + "\"");
  if (*unknownP > *freeP) return parser.usageError("--unknown must not be above --free");
  if (!scale || *scale <= 0)
    return parser.usageError("--cm-per-px: expected a positive number, got \"" + parser.value("cm-per-px") + "\"");
  options.freePercent = *freeP;
  options.unknownPercent = *unknownP;
  options.cmPerPixel = *scale;
  const QString outPath = parser.value("out");
  const QString ext = extensionOf(outPath);
  if (ext != "xml" && ext != "yaml" && ext != "yml" && ext != "png")
    return parser.usageError("--out: the file must end in .xml, .yaml or .png");

  const auto plan = loadPlanImage(parser.positionals().front().toStdString());
  if (!plan) return failure(cmd, plan.error());
  const auto grid = automaticGridFromPlan(plan.value(), options);
  if (!grid) return failure(cmd, grid.error());
  const MapStatus written = ext == "xml"   ? writeMapInfoFile(grid.value(), outPath.toStdString())
                            : ext == "png" ? writeGridImage(grid.value(), outPath.toStdString())
                                           : writeMapServerYaml(grid.value(), outPath.toStdString());
  if (!written) return failure(cmd, written.error);
  out() << "grid " << grid->cols() << " x " << grid->rows() << " cells of " << options.cellWidthCm << " x "
        << options.cellHeightCm << " cm: " << grid->count(CellState::Free) << " free, " << grid->count(CellState::Occupied)
        << " occupied, " << grid->count(CellState::Unknown) << " unknown -> " << outPath << "\n";
  out().flush();
  return kOk;
}

int runLinesFromPlanCommand(const QStringList &args) {
  const char *cmd = "lines-from-plan";
  OptionParser parser(
      {cmd,
       "PLAN [--cm-per-px S] [--canny LOW,HIGH] [--votes N] [--min-length PX] [--max-gap PX] [--keep-faces] --out FILE.xml",
       "Line map from a floor plan (SPEC §6): Gaussian blur, Canny, probabilistic Hough, then collinear\n"
       "overlapping segments and the two faces of each wall merged into one line. Written as line-map XML:\n"
       "(rho, theta) in Hessian normal form and both end points, metres, frame at the image centre, y up.",
       {{"cm-per-px", "S", "plan scale (default 1 cm per pixel)", "1"},
        {"out", "FILE", "output line-map XML"},
        {"canny", "LOW,HIGH", "Canny thresholds low,high (default 50,150)"},
        {"votes", "N", "Hough vote threshold (default 30)"},
        {"min-length", "PX", "shortest segment kept, pixels (default 25)"},
        {"max-gap", "PX", "largest gap bridged along a line, pixels (default 5)"},
        {"keep-faces", nullptr, "keep both faces of a wall instead of its centre line"}},
       {{"PLAN", "floor plan image (PNG, JPEG, BMP, TIFF, PGM)"}}});
  if (const auto exit = parser.parse(args)) return *exit;
  if (parser.positionals().size() != 1) return parser.usageError("expected one PLAN image");
  if (!parser.isSet("out")) return parser.usageError("--out is required");
  if (extensionOf(parser.value("out")) != "xml")
    return parser.usageError("--out: the line map is XML; the file must end in .xml");

  LineExtractionOptions options;
  const auto scale = number(parser.value("cm-per-px"));
  if (!scale || *scale <= 0)
    return parser.usageError("--cm-per-px: expected a positive number, got \"" + parser.value("cm-per-px") + "\"");
  options.cmPerPixel = *scale;
  if (parser.isSet("canny")) {
    const QStringList t = parser.value("canny").split(',');
    const auto lo = number(t.value(0)), hi = number(t.value(1));
    if (t.size() != 2 || !lo || !hi || *lo < 0 || *hi <= *lo)
      return parser.usageError("--canny: expected LOW,HIGH with HIGH > LOW, got \"" + parser.value("canny") + "\"");
    options.cannyLowThreshold = *lo;
    options.cannyHighThreshold = *hi;
  }
  if (parser.isSet("votes")) {
    bool ok = false;
    options.houghVotes = parser.value("votes").toInt(&ok);
    if (!ok || options.houghVotes < 1) return parser.usageError("--votes: expected a whole number ≥ 1");
  }
  for (auto [name, target] : {std::pair{"min-length", &options.houghMinLengthPx}, std::pair{"max-gap", &options.houghMaxGapPx}}) {
    if (!parser.isSet(name)) continue;
    const auto v = number(parser.value(name));
    if (!v || *v < 0) return parser.usageError(QString("--%1: expected a number of pixels ≥ 0").arg(name));
    *target = *v;
  }
  options.merge.minLengthPx = options.houghMinLengthPx;
  if (parser.isSet("keep-faces")) options.merge.wallFaces = WallFaces::KeepBoth;

  const auto plan = loadPlanImage(parser.positionals().front().toStdString());
  if (!plan) return failure(cmd, plan.error());
  const auto map = extractLineMap(plan.value(), options);
  if (!map) return failure(cmd, map.error());
  if (const MapStatus s = writeLineMapFile(map.value(), parser.value("out").toStdString()); !s) return failure(cmd, s.error);
  out() << map->segments().size() << " line segments from a " << plan->cols << " x " << plan->rows << " px plan -> "
        << parser.value("out") << "\n";
  out().flush();
  return kOk;
}

int runPlanPathCommand(const QStringList &args) {
  const char *cmd = "plan-path";
  OptionParser parser(
      {cmd,
       "MAP --from X,Y --to X,Y[;X,Y…] [--algorithm NAME] [--heuristic NAME] [--tie-break RULE] [--robot-radius M] "
       "[--unknown-free] --out FILE.json",
       "Path on an occupancy grid (SPEC §9), in metres. Jump point search or A* (8 neighbours, the same\n"
       "optimal paths), Dijkstra or greedy best-first;\n"
       "with several goals the nearest by path is taken. Chebyshev and Euclidean are admissible for\n"
       "A*, Manhattan is not (faster, may be longer). Writes the path and its cost as JSON.",
       {{"from", "X,Y", "start X,Y in metres"},
        {"to", "X,Y", "goal(s) X,Y[;X,Y…] in metres"},
        {"algorithm", "NAME", "jps (jump point search, default: A*'s paths, faster), astar, dijkstra or greedy", "jps"},
        {"heuristic", "NAME", "euclidean (default), chebyshev or manhattan", "euclidean"},
        {"tie-break", "RULE", "lowest-h (default) or cross-product", "lowest-h"},
        {"robot-radius", "M", "robot radius inflated into the obstacles, metres (default 0)", "0"},
        {"unknown-free", nullptr, "let the path cross unknown cells"},
        {"out", "FILE", "output JSON"}},
       {{"MAP", "occupancy grid: MAPINFO .xml or map_server .yaml"}}});
  if (const auto exit = parser.parse(args)) return *exit;
  if (parser.positionals().size() != 1) return parser.usageError("expected one MAP file");
  for (const char *required : {"from", "to", "out"})
    if (!parser.isSet(required)) return parser.usageError(QString("--%1 is required").arg(required));

  const auto start = point(parser.value("from"));
  if (!start) return parser.usageError("--from: expected X,Y in metres, got \"" + parser.value("from") + "\"");
  std::vector<WorldPoint> goals;
  for (const QString &g : parser.value("to").split(';', Qt::SkipEmptyParts)) {
    const auto p = point(g);
    if (!p) return parser.usageError("--to: expected X,Y[;X,Y…] in metres, got \"" + g + "\"");
    goals.push_back(*p);
  }
  if (goals.empty()) return parser.usageError("--to: no goal given");

  GridPlannerOptions options;
  const QString algorithm = parser.value("algorithm").toLower(), heuristic = parser.value("heuristic").toLower(),
                tie = parser.value("tie-break").toLower();
  if (algorithm == "jps")
    options.algorithm = SearchAlgorithm::JumpPointSearch;
  else if (algorithm == "astar" || algorithm == "a*")
    options.algorithm = SearchAlgorithm::AStar;
  else if (algorithm == "dijkstra")
    options.algorithm = SearchAlgorithm::Dijkstra;
  else if (algorithm == "greedy")
    options.algorithm = SearchAlgorithm::GreedyBestFirst;
  else
    return parser.usageError("--algorithm: expected jps, astar, dijkstra or greedy, got \"" + algorithm + "\"");
  if (heuristic == "manhattan")
    options.heuristic = Heuristic::Manhattan;
  else if (heuristic == "chebyshev")
    options.heuristic = Heuristic::Chebyshev;
  else if (heuristic == "euclidean")
    options.heuristic = Heuristic::Euclidean;
  else
    return parser.usageError("--heuristic: expected manhattan, chebyshev or euclidean, got \"" + heuristic + "\"");
  if (tie == "lowest-h")
    options.tieBreak = TieBreak::LowestH;
  else if (tie == "cross-product")
    options.tieBreak = TieBreak::CrossProduct;
  else
    return parser.usageError("--tie-break: expected lowest-h or cross-product, got \"" + tie + "\"");
  options.keepCostField = false;
  PlanningGridOptions gridOptions;
  const auto radius = number(parser.value("robot-radius"));
  if (!radius || *radius < 0)
    return parser.usageError("--robot-radius: expected metres ≥ 0, got \"" + parser.value("robot-radius") + "\"");
  gridOptions.robotRadiusMetres = *radius;
  gridOptions.unknownIsTraversable = parser.isSet("unknown-free");

  const QString mapPath = parser.positionals().front();
  const QString ext = extensionOf(mapPath);
  if (ext != "xml" && ext != "yaml" && ext != "yml")
    return parser.usageError("MAP: expected a MAPINFO .xml or map_server .yaml file");
  std::optional<OccupancyGrid> grid;
  if (ext == "xml") {
    auto r = readMapInfoFile(mapPath.toStdString());
    if (!r) return failure(cmd, r.error());
    grid = std::move(r).value();
  } else {
    auto r = readMapServerYaml(mapPath.toStdString());
    if (!r) return failure(cmd, r.error());
    grid = std::move(r.value().grid);
  }

  WorldPathPlanner planner(*grid, gridOptions);
  const auto path = planner.plan(*start, goals, options);
  if (!path) return failure(cmd, path.error());

  auto pair = [](WorldPoint p) { return QJsonArray{p.x, p.y}; };
  QJsonArray points, goalArray;
  for (const WorldPoint &p : path->points) points.append(pair(p));
  for (const WorldPoint &g : goals) goalArray.append(pair(g));
  const QJsonObject doc{
      {"map", mapPath},
      {"algorithm", toString(options.algorithm)},
      {"heuristic", toString(options.heuristic)},
      {"tie_break", toString(options.tieBreak)},
      {"robot_radius_m", *radius},
      {"start", pair(*start)},
      {"goals", goalArray},
      {"goal_index", static_cast<int>(path->plan.goalIndex)},
      {"path", points},
      {"length_m", path->lengthMetres},
      {"cost_cells", path->plan.cost},
      {"expanded_cells", static_cast<double>(path->plan.expandedCells)},
      {"planning_ms", path->plan.planningMs},
  };
  QFile file(parser.value("out"));
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate))
    return failure(cmd, parser.value("out").toStdString() + ": cannot open for writing");
  file.write(QJsonDocument(doc).toJson(QJsonDocument::Indented));
  if (!file.flush()) return failure(cmd, parser.value("out").toStdString() + ": write failed");
  out() << "path of " << path->points.size() << " cells, " << path->lengthMetres << " m to goal " << path->plan.goalIndex + 1
        << ", " << path->plan.expandedCells << " cells expanded in " << path->plan.planningMs << " ms -> " << parser.value("out")
        << "\n";
  out().flush();
  return kOk;
}

}  // namespace cairn::cli
