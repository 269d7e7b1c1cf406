#include "cli/option_parser.h"

#include <QTextStream>

#include <algorithm>

namespace cairn::cli {

QTextStream &out() {
  static QTextStream s(stdout);
  return s;
}

QTextStream &err() {
  static QTextStream s(stderr);
  return s;
}

OptionParser::OptionParser(CommandSpec spec) : spec_(std::move(spec)) {}

const OptionSpec *OptionParser::find(const QString &name) const {
  for (const OptionSpec &o : spec_.options)
    if (name == QLatin1String(o.name)) return &o;
  return nullptr;
}

std::optional<int> OptionParser::parse(const QStringList &args) {
  values_.clear();
  positionals_.clear();
  for (qsizetype i = 0; i < args.size(); ++i) {
    const QString &a = args[i];
    if (a == "--help" || a == "-h") {
      QTextStream(stdout) << helpText();
      return kExitOk;
    }
    if (!a.startsWith('-') || a == "-") {
      if (spec_.positionals.empty()) return usageError("unknown or incomplete argument '" + a + "'");
      positionals_ << a;
      continue;
    }
    const QString word = a.mid(a.startsWith("--") ? 2 : 1);
    const qsizetype eq = word.indexOf('=');
    const OptionSpec *o = find(eq < 0 ? word : word.left(eq));
    if (!o || (!o->valueName && eq >= 0)) return usageError("unknown or incomplete argument '" + a + "'");
    if (!o->valueName) {
      values_.insert(o->name, QString());
    } else if (eq >= 0) {
      values_.insert(o->name, word.mid(eq + 1));
    } else if (i + 1 < args.size()) {
      values_.insert(o->name, args[++i]);
    } else {
      return usageError(QStringLiteral("--%1 needs %2").arg(o->name, o->valueName));
    }
  }
  return std::nullopt;
}

bool OptionParser::isSet(const char *name) const { return values_.contains(QLatin1String(name)); }

QString OptionParser::value(const char *name) const {
  if (const auto it = values_.find(QLatin1String(name)); it != values_.end()) return *it;
  const OptionSpec *o = find(QLatin1String(name));
  return o && o->defaultValue ? QString::fromUtf8(o->defaultValue) : QString();
}

int OptionParser::usageError(const QString &message) const {
  QTextStream err(stderr);
  err << "cairn " << spec_.name << ": " << message << "\n(see cairn " << spec_.name << " --help)\n";
  return kExitBadUsage;
}

int OptionParser::failure(const QString &message) const {
  QTextStream(stderr) << "cairn " << spec_.name << ": " << message << "\n";
  return kExitFailed;
}

std::optional<int> OptionParser::require(std::initializer_list<const char *> names) const {
  for (const char *name : names) {
    const OptionSpec *o = find(QLatin1String(name));
    if (!isSet(name)) return usageError(QStringLiteral("--%1 %2 is required").arg(name, o && o->valueName ? o->valueName : ""));
  }
  return std::nullopt;
}

QString OptionParser::helpText() const {
  QString text;
  QTextStream out(&text);
  out << "usage: cairn " << spec_.name << " " << spec_.synopsis << "\n";
  if (*spec_.description) out << spec_.description << "\n";
  auto label = [](const OptionSpec &o) {
    return QStringLiteral("--%1%2").arg(o.name, o.valueName ? QStringLiteral(" ") + o.valueName : QString());
  };
  qsizetype width = 10;
  for (const OptionSpec &o : spec_.options) width = std::max(width, label(o).size());
  for (const PositionalSpec &p : spec_.positionals) width = std::max(width, qsizetype(qstrlen(p.name)));
  auto row = [&](const QString &name, QString description) {
    out << "  " << name.leftJustified(width) << "  " << description.replace('\n', "\n" + QString(width + 4, ' ')) << "\n";
  };
  if (!spec_.positionals.empty()) out << "arguments:\n";
  for (const PositionalSpec &p : spec_.positionals) row(p.name, p.description);
  out << "options:\n";
  for (const OptionSpec &o : spec_.options) row(label(o), QString::fromUtf8(o.description));
  row("-h, --help", "this text");
  return text;
}

}  // namespace cairn::cli
