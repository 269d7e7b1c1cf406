#include "subcommands.h"

#include "MrclamRunner.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTextStream>

namespace {

QTextStream &err()
{
    static QTextStream s(stderr);
    return s;
}

QTextStream &out()
{
    static QTextStream s(stdout);
    return s;
}

void printUsage()
{
    err() << "usage: cairn slam --mrclam DIR [--robots 1,2,3] [--association known|unknown|jcbb]\n"
             "                  [--alone] [--no-trajectories] --report FILE.json\n"
             "  --mrclam DIR     UTIAS MRCLAM dataset folder (RobotN_Odometry.dat, …)\n"
             "  --robots LIST    robots to run, default 1,2,3,4,5\n"
             "  --association    known: landmark IDs from the barcodes; unknown: nearest neighbour;\n"
             "                   jcbb: joint compatibility (default known)\n"
             "  --alone          one filter per robot instead of all robots in one filter\n"
             "  --report FILE    JSON report (ATE, RPE, NEES, trajectories, map statistics)\n";
    err().flush();
}

int fail(const QString &message, int code)
{
    err() << "cairn slam: " << message << "\n";
    err().flush();
    return code;
}

} // namespace

namespace cairn::cli {

int runSlamCommand(const QStringList &args)
{
    using namespace cairn::slam;
    MrclamOptions options;
    QString mrclamDir;
    QString reportPath;
    bool withTrajectories = true;
    for (int i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        auto value = [&](QString &target) {
            if (i + 1 >= args.size())
                return false;
            target = args[++i];
            return true;
        };
        QString v;
        if (a == "--help" || a == "-h") {
            printUsage();
            return 0;
        } else if (a == "--mrclam") {
            if (!value(mrclamDir))
                return fail("--mrclam needs a folder", 2);
        } else if (a == "--report") {
            if (!value(reportPath))
                return fail("--report needs a file name", 2);
        } else if (a == "--robots") {
            if (!value(v))
                return fail("--robots needs a list such as 1,2,3", 2);
            options.robots.clear();
            for (const QString &part : v.split(',', Qt::SkipEmptyParts)) {
                bool ok = false;
                const int id = part.trimmed().toInt(&ok);
                if (!ok || id < 1 || id > 5)
                    return fail("robot '" + part + "' is not one of 1 to 5", 2);
                if (!options.robots.empty() && std::find(options.robots.begin(), options.robots.end(), id) != options.robots.end())
                    return fail("robot " + part + " listed twice", 2);
                options.robots.push_back(id);
            }
            if (options.robots.empty())
                return fail("--robots is empty", 2);
        } else if (a == "--association") {
            if (!value(v))
                return fail("--association needs known, unknown or jcbb", 2);
            if (v == "known")
                options.association = AssociationMethod::KnownIds;
            else if (v == "unknown" || v == "nn")
                options.association = AssociationMethod::NearestNeighbour;
            else if (v == "jcbb")
                options.association = AssociationMethod::Jcbb;
            else
                return fail("unknown association '" + v + "' (known, unknown or jcbb)", 2);
        } else if (a == "--alone") {
            options.alone = true;
        } else if (a == "--no-trajectories") {
            withTrajectories = false;
        } else if (a == "--carmen") {
            return fail("--carmen is not implemented yet", 2);
        } else {
            printUsage();
            return fail("unknown argument '" + a + "'", 2);
        }
    }
    if (mrclamDir.isEmpty()) {
        printUsage();
        return fail("--mrclam DIR is required", 2);
    }
    if (reportPath.isEmpty())
        return fail("--report FILE.json is required", 2);
    if (!QFileInfo(mrclamDir).isDir())
        return fail("dataset folder " + mrclamDir + " not found", 1);

    options.dataDirectory = QDir(mrclamDir).absolutePath().toStdString();
    const SlamReport report = runMrclam(options);
    if (!report.ok)
        return fail(QString::fromStdString(report.error), 1);

    QFile file(reportPath);
    if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text))
        return fail("cannot write " + reportPath + ": " + file.errorString(), 1);
    const std::string json = toJson(report, withTrajectories);
    file.write(json.data(), static_cast<qint64>(json.size()));
    file.close();

    for (const auto &[id, r] : report.robots) {
        out() << QString("robot %1: ATE %2 m (unaligned %3 m), dead reckoning %4 m, RPE %5 m, NEES %6\n")
                     .arg(id)
                     .arg(r.ateRmse, 0, 'f', 3)
                     .arg(r.ateRmseUnaligned, 0, 'f', 3)
                     .arg(r.deadReckoningAteRmse, 0, 'f', 3)
                     .arg(r.rpe, 0, 'f', 3)
                     .arg(r.neesMean, 0, 'f', 2);
    }
    out() << QString("map: %1 points (%2 beyond one per landmark), landmark RMSE %3 m; %4; %5 s\n")
                 .arg(report.points)
                 .arg(report.duplicates)
                 .arg(report.landmarkRmse, 0, 'f', 3)
                 .arg(QString::fromStdString(report.mode))
                 .arg(report.wallSeconds, 0, 'f', 2);
    out().flush();
    return 0;
}

}  // namespace cairn::cli
