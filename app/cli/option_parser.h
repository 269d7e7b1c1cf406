#pragma once
// The one argument parser of every subcommand: a table of the options (name, value name,
// description) and positional arguments; `--help` prints the text made from the table, and
// bad usage prints one message, "cairn NAME: … (see cairn NAME --help)", with exit code 2.
// Options are `--name VALUE`, `--name=VALUE` or `-name VALUE`; a flag takes no value.

#include <QHash>
#include <QString>
#include <QStringList>
#include <QTextStream>

#include <optional>
#include <vector>

namespace cairn::cli {

constexpr int kExitOk = 0, kExitFailed = 1, kExitBadUsage = 2;

/// The subcommands' standard output and standard error: one stream each for the process.
QTextStream &out();
QTextStream &err();

struct OptionSpec {
  const char *name;                    ///< without the dashes
  const char *valueName;               ///< nullptr: a flag
  const char *description;             ///< may span lines ('\n')
  const char *defaultValue = nullptr;  ///< value() when not given
};

struct PositionalSpec {
  const char *name;
  const char *description;
};

struct CommandSpec {
  const char *name;         ///< the subcommand, e.g. "run"
  const char *synopsis;     ///< what follows "cairn NAME" in the usage line
  const char *description;  ///< the text between the usage line and the options (may be empty)
  std::vector<OptionSpec> options;
  std::vector<PositionalSpec> positionals = {};  ///< none: positional arguments are bad usage
};

class OptionParser {
 public:
  explicit OptionParser(CommandSpec spec);

  /// Nothing when the subcommand should run; else its exit code: 0 after printing --help,
  /// 2 after printing the usage error.
  std::optional<int> parse(const QStringList &args);

  bool isSet(const char *name) const;
  QString value(const char *name) const;  ///< the last one given, else the default
  const QStringList &positionals() const { return positionals_; }

  /// Prints "cairn NAME: message" and where the help is; returns 2.
  int usageError(const QString &message) const;
  /// Prints "cairn NAME: message"; returns 1.
  int failure(const QString &message) const;
  /// usageError unless every named option was given.
  std::optional<int> require(std::initializer_list<const char *> names) const;
  QString helpText() const;

 private:
  const OptionSpec *find(const QString &name) const;

  CommandSpec spec_;
  QHash<QString, QString> values_;
  QStringList positionals_;
};

}  // namespace cairn::cli
