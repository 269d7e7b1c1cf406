#pragma once
// The Gamebots text protocol that USARSim speaks over TCP (SPEC §10, thesis App. D):
// one message per line, `TYPE {Key Value} {Key Value …}\r\n`. A segment holds one or
// more key/value pairs (`{Name F1 Range 1.25}`); values that are lists are comma
// separated (`{Location 1.0,2.0,0.0}`). Plain C++: the built-in server (core/sim) and
// the USARSim client link (core/links) share it. Parsing never throws; a malformed line
// gives an error naming the problem and the column.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cairn::gamebots {

/// One `{…}` segment: its words in order. words[0] is the key, the rest its value;
/// sensor lists repeat key/value pairs (`Name F1 Range 1.2`), read with field().
struct Segment {
  std::vector<std::string> words;

  const std::string &key() const;
  /// All words after the key, joined by one space ("1.0,2.0,0.0" or "1.0, 2.0, 0.0").
  std::string value() const;
  /// The word after the first word (at an even position) equal to `name`; nullopt if none.
  std::optional<std::string> field(std::string_view name) const;
};

struct Message {
  std::string type;  ///< INIT, DRIVE, STA, SEN, …
  std::vector<Segment> segments;

  /// The first segment whose key is `key` (keys are case-sensitive, as in USARSim).
  const Segment *find(std::string_view key) const;
  std::optional<std::string> value(std::string_view key) const;
  /// Every segment with this key, in order (`{Name F1 Range …} {Name F2 Range …}`).
  std::vector<const Segment *> all(std::string_view key) const;

  Message &add(std::string key, std::string value);   ///< appends `{key value}`
  Message &addWords(std::vector<std::string> words);  ///< appends `{w0 w1 …}`
};

struct ParseResult {
  Message message;
  std::string error;  ///< empty when the line parsed
  bool ok() const { return error.empty(); }
};

/// Parses one line (without or with its trailing \r\n).
ParseResult parseMessage(std::string_view line);
/// `TYPE {k v} …` followed by \r\n.
std::string formatMessage(const Message &message);

/// No Gamebots quantity (metres, radians, seconds, encoder ticks) comes near it, and below
/// it every whole number is exact in a double and fits an int64.
constexpr double kMaxNumber = 1e12;

/// "1.0,2.0,3.0" (or with spaces) → numbers; nullopt when one is not a number or the count
/// differs from `expected` (0: any count ≥ 1).
std::optional<std::vector<double>> parseNumbers(std::string_view text, std::size_t expected = 0);
/// A finite number no larger than kMaxNumber in size; nullopt otherwise (nan, inf, 1e300).
std::optional<double> parseNumber(std::string_view text);
/// True/False, case-insensitive (USARSim: values are case-insensitive); also 1/0.
std::optional<bool> parseBool(std::string_view text);
/// Fixed decimals, no trailing noise: formatNumber(1.5, 3) = "1.500".
std::string formatNumber(double value, int decimals = 4);
std::string formatNumbers(const std::vector<double> &values, int decimals = 4);
inline const char *formatBool(bool b) { return b ? "True" : "False"; }

/// Splits a byte stream into lines at \n (dropping \r). A line longer than maxLine is
/// dropped whole and counted, so a client that never sends a newline cannot grow memory.
class LineSplitter {
 public:
  explicit LineSplitter(std::size_t maxLine = 256 * 1024) : maxLine_(maxLine) {}
  std::vector<std::string> feed(std::string_view bytes);
  std::size_t overlongLines() const { return overlong_; }
  void reset() { partial_.clear(), skipping_ = false; }

 private:
  std::size_t maxLine_;
  std::string partial_;
  bool skipping_ = false;
  std::size_t overlong_ = 0;
};

}  // namespace cairn::gamebots
