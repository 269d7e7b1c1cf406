#include "cli/option_parser.h"
#include "cli/subcommands.h"

#include "eval/carmen_runner.h"
#include "eval/mrclam_runner.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTextStream>

namespace {

using cairn::cli::err;
using cairn::cli::out;

const cairn::cli::CommandSpec &slamSpec() {
  static const cairn::cli::CommandSpec spec{"slam",
                                            "--mrclam DIR [--robots 1,2,3] [--association known|unknown|jcbb]\n"
                                            "                  [--alone] [--no-trajectories] --report FILE.json\n"
                                            "   or: cairn slam --carmen FILE.log[.gz] [--odometry-noise SPEC] [--seed N]\n"
                                            "                  [--break-rule dietmayer|lee|abd] [--lines iepf|tracking|sef]\n"
                                            "                  [--max-scans N] [--no-trajectories] --report FILE.json",
                                            "",
                                            {{"mrclam", "DIR", "UTIAS MRCLAM dataset folder (RobotN_Odometry.dat, …)"},
                                             {"robots", "LIST", "robots to run, default 1,2,3,4,5"},
                                             {"association", "MODE",
                                              "known: landmark IDs from the barcodes; unknown: nearest neighbour;\n"
                                              "jcbb: joint compatibility (default known)"},
                                             {"alone", nullptr, "one filter per robot instead of all robots in one filter"},
                                             {"report", "FILE", "JSON report (ATE, RPE, NEES, trajectories, map statistics)"},
                                             {"no-trajectories", nullptr, "leave the trajectories out of the report"},
                                             {"carmen", "FILE",
                                              "CARMEN corrected log: its FLASER poses are the ground truth,\n"
                                              "line features come from its laser scans"},
                                             {"odometry-noise", "SPEC",
                                              "drift added to the true increments, \"s_s,s_t[,k_s,k_t]\":\n"
                                              "random walk sigma_s [m/sqrt(m)] on distance and sigma_t [rad/sqrt(rad)\n"
                                              "and rad/sqrt(m)] on heading, systematic scale error k_s and heading\n"
                                              "drift k_t [rad/m]; default 0.05,0.02,0.01,0.005"},
                                             {"seed", "N", "seed of the synthesised drift (default 1)"},
                                             {"break-rule", "RULE", "scan segmentation: dietmayer, lee or abd"},
                                             {"lines", "ALGORITHM", "line extraction: iepf, tracking or sef"},
                                             {"max-scans", "N", "stop after N scans"}},
                                            {}};
  return spec;
}

int fail(const QString &message, int code) {
  err() << "cairn slam: " << message << "\n" << (code == cairn::cli::kExitBadUsage ? "(see cairn slam --help)\n" : "");
  err().flush();
  return code;
}

int writeReportFile(const cairn::eval::RunReport &report, const QString &reportPath, bool withTrajectories) {
  QString error;
  if (!cairn::eval::writeReport(report, reportPath, withTrajectories, &error)) return fail(error, 1);
  return 0;
}

int runCarmenCommand(const QString &path, cairn::eval::CarmenOptions options, const QString &reportPath, bool withTrajectories) {
  using namespace cairn::slam;
  using namespace cairn::eval;
  if (!QFileInfo(path).isFile()) return fail("log " + path + " not found", 1);
  options.logPath = QFileInfo(path).absoluteFilePath().toStdString();
  const RunReport report = runCarmen(options);
  if (!report.ok) return fail(QString::fromStdString(report.error), 1);
  if (const int rc = writeReportFile(report, reportPath, withTrajectories)) return rc;
  for (const auto &[id, r] : report.robots) {
    out() << QString(
                 "robot %1: ATE %2 m (unaligned %3 m), dead reckoning %4 m (%5x), RPE %6 m, NEES %7 (%8 % above, %9 % below its "
                 "95 % bounds)\n")
                 .arg(id)
                 .arg(r.ateRmse, 0, 'f', 3)
                 .arg(r.ateRmseUnaligned, 0, 'f', 3)
                 .arg(r.deadReckoningAteRmse, 0, 'f', 3)
                 .arg(r.ateRmse > 0 ? r.deadReckoningAteRmse / r.ateRmse : 0.0, 0, 'f', 1)
                 .arg(r.rpe, 0, 'f', 3)
                 .arg(r.neesMean, 0, 'f', 2)
                 .arg(100.0 * r.neesShareAbove, 0, 'f', 1)
                 .arg(100.0 * r.neesShareBelow, 0, 'f', 1);
  }
  out() << QString("map: %1 lines, %2 duplicate pairs; %3 s, %4 us per scan\n%5\n")
               .arg(report.features.lines)
               .arg(report.features.duplicates)
               .arg(report.wallSeconds, 0, 'f', 2)
               .arg(report.updateMicrosMean, 0, 'f', 0)
               .arg(QString::fromStdString(report.mode));
  out().flush();
  return 0;
}

}  // namespace

namespace cairn::cli {

int runSlamCommand(const QStringList &args) {
  using namespace cairn::slam;
  using namespace cairn::eval;
  MrclamOptions options;
  QString mrclamDir;
  QString carmenPath;
  CarmenOptions carmen;
  carmen.noise = {0.05, 0.02, 0.01, 0.005};
  QString reportPath;
  bool withTrajectories = true;
  cli::OptionParser parser(slamSpec());
  if (const auto exit = parser.parse(args)) return *exit;
  for (const cli::OptionSpec &spec : slamSpec().options) {
    if (!parser.isSet(spec.name)) continue;
    const QString a = QStringLiteral("--") + spec.name;
    auto value = [&](QString &target) {
      target = parser.value(spec.name);
      return true;
    };
    QString v;
    if (a == "--mrclam") {
      if (!value(mrclamDir)) return fail("--mrclam needs a folder", 2);
    } else if (a == "--report") {
      if (!value(reportPath)) return fail("--report needs a file name", 2);
    } else if (a == "--robots") {
      if (!value(v)) return fail("--robots needs a list such as 1,2,3", 2);
      options.robots.clear();
      for (const QString &part : v.split(',', Qt::SkipEmptyParts)) {
        bool ok = false;
        const int id = part.trimmed().toInt(&ok);
        if (!ok || id < 1 || id > 5) return fail("robot '" + part + "' is not one of 1 to 5", 2);
        if (!options.robots.empty() && std::find(options.robots.begin(), options.robots.end(), id) != options.robots.end())
          return fail("robot " + part + " listed twice", 2);
        options.robots.push_back(id);
      }
      if (options.robots.empty()) return fail("--robots is empty", 2);
    } else if (a == "--association") {
      if (!value(v)) return fail("--association needs known, unknown or jcbb", 2);
      if (v == "known")
        options.association = AssociationMethod::KnownIds;
      else if (v == "unknown" || v == "nn")
        options.association = AssociationMethod::NearestNeighbour;
      else if (v == "jcbb")
        options.association = AssociationMethod::Jcbb;
      else
        return fail("unknown association '" + v + "' (known, unknown or jcbb)", 2);
      carmen.filter.association.method =
          options.association == AssociationMethod::KnownIds ? AssociationMethod::NearestNeighbour : options.association;
    } else if (a == "--alone") {
      options.alone = true;
    } else if (a == "--no-trajectories") {
      withTrajectories = false;
    } else if (a == "--carmen") {
      if (!value(carmenPath)) return fail("--carmen needs a log file", 2);
    } else if (a == "--odometry-noise") {
      if (!value(v)) return fail("--odometry-noise needs s_s,s_t[,k_s,k_t]", 2);
      std::string why;
      const auto spec = OdometryNoiseSpec::parse(v.toStdString(), &why);
      if (!spec) return fail(QString::fromStdString(why), 2);
      carmen.noise = *spec;
    } else if (a == "--seed") {
      if (!value(v)) return fail("--seed needs a number", 2);
      bool ok = false;
      carmen.seed = v.toUInt(&ok);
      if (!ok) return fail("--seed '" + v + "' is not a non-negative integer", 2);
    } else if (a == "--max-scans") {
      if (!value(v)) return fail("--max-scans needs a number", 2);
      bool ok = false;
      carmen.maxScans = v.toInt(&ok);
      if (!ok || carmen.maxScans < 1) return fail("--max-scans '" + v + "' is not a positive integer", 2);
    } else if (a == "--break-rule") {
      if (!value(v)) return fail("--break-rule needs dietmayer, lee or abd", 2);
      if (v == "dietmayer")
        carmen.lines.breakRule = BreakRule::Dietmayer;
      else if (v == "lee")
        carmen.lines.breakRule = BreakRule::Lee;
      else if (v == "abd" || v == "adaptive-breakpoint")
        carmen.lines.breakRule = BreakRule::AdaptiveBreakpoint;
      else
        return fail("unknown break rule '" + v + "' (dietmayer, lee or abd)", 2);
    } else if (a == "--lines") {
      if (!value(v)) return fail("--lines needs iepf, tracking or sef", 2);
      if (v == "iepf" || v == "split-and-merge")
        carmen.lines.algorithm = LineAlgorithm::SplitAndMerge;
      else if (v == "tracking" || v == "line-tracking")
        carmen.lines.algorithm = LineAlgorithm::LineTracking;
      else if (v == "sef" || v == "successive-edge-following")
        carmen.lines.algorithm = LineAlgorithm::SuccessiveEdgeFollowing;
      else
        return fail("unknown line algorithm '" + v + "' (iepf, tracking or sef)", 2);
    }
  }
  if (!carmenPath.isEmpty() && !mrclamDir.isEmpty()) return fail("give either --mrclam or --carmen, not both", 2);
  if (mrclamDir.isEmpty() && carmenPath.isEmpty()) return fail("--mrclam DIR or --carmen FILE is required", 2);
  if (reportPath.isEmpty()) return fail("--report FILE.json is required", 2);
  if (!carmenPath.isEmpty()) return runCarmenCommand(carmenPath, carmen, reportPath, withTrajectories);
  if (!QFileInfo(mrclamDir).isDir()) return fail("dataset folder " + mrclamDir + " not found", 1);

  options.dataDirectory = QDir(mrclamDir).absolutePath().toStdString();
  const RunReport report = runMrclam(options);
  if (!report.ok) return fail(QString::fromStdString(report.error), 1);

  if (const int rc = writeReportFile(report, reportPath, withTrajectories)) return rc;

  for (const auto &[id, r] : report.robots) {
    out() << QString(
                 "robot %1: ATE %2 m (unaligned %3 m), dead reckoning %4 m, RPE %5 m, NEES %6 (%7 % above, %8 % below its 95 % "
                 "bounds)\n")
                 .arg(id)
                 .arg(r.ateRmse, 0, 'f', 3)
                 .arg(r.ateRmseUnaligned, 0, 'f', 3)
                 .arg(r.deadReckoningAteRmse, 0, 'f', 3)
                 .arg(r.rpe, 0, 'f', 3)
                 .arg(r.neesMean, 0, 'f', 2)
                 .arg(100.0 * r.neesShareAbove, 0, 'f', 1)
                 .arg(100.0 * r.neesShareBelow, 0, 'f', 1);
  }
  out() << QString("map: %1 points (%2 beyond one per landmark), landmark RMSE %3 m; %4; %5 s\n")
               .arg(report.features.points)
               .arg(report.features.duplicates)
               .arg(report.landmarks.rmse, 0, 'f', 3)
               .arg(QString::fromStdString(report.mode))
               .arg(report.wallSeconds, 0, 'f', 2);
  out().flush();
  return 0;
}

}  // namespace cairn::cli
